// The `uap` Python module (pybind11): CommonRoad scenarios as dicts and numpy arrays, risk cases,
// closed-loop runs and single planning cycles with the methods of the registry. Errors raise
// ValueError (bad input: the messages the CLI prints) or RuntimeError.
#include "uap_core/planner.hpp"
#include "uap_experiments/evaluation.hpp"
#include "uap_experiments/run_log.hpp"
#include "uap_risk/risk_case.hpp"
#include "uap_scenario/io.hpp"
#include "uap_scenario/model.hpp"
#include "uap_sim/methods.hpp"
#include "uap_sim/perception.hpp"
#include "uap_sim/simulator.hpp"

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace py = pybind11;
namespace fs = std::filesystem;

namespace uap::python {
namespace {

using Vec2 = core::Vec2;

/// An n x cols float64 array filled row by row by `row(i, out)`.
template <typename Row>
py::array_t<double> table(std::size_t n, std::size_t cols, Row row) {
  py::array_t<double> a({n, cols});
  auto m = a.mutable_unchecked<2>();
  std::vector<double> values(cols);
  for (std::size_t i = 0; i < n; ++i) {
    row(i, values.data());
    for (std::size_t j = 0; j < cols; ++j) m(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = values[j];
  }
  return a;
}

py::array_t<double> points(const std::vector<Vec2>& p) {
  return table(p.size(), 2, [&](std::size_t i, double* r) {
    r[0] = p[i].x();
    r[1] = p[i].y();
  });
}

/// Columns of trajectory arrays.
constexpr const char* kStateColumns = "t_s, x, y, yaw, v, a, curvature";

py::array_t<double> states(const std::vector<core::State>& s) {
  return table(s.size(), 7, [&](std::size_t i, double* r) {
    const core::State& x = s[i];
    r[0] = x.t_s, r[1] = x.x, r[2] = x.y, r[3] = x.yaw, r[4] = x.v, r[5] = x.a, r[6] = x.curvature;
  });
}

py::object optional_number(const std::optional<double>& v) { return v ? py::cast(*v) : py::none(); }

py::dict shape_dict(const scenario::Shape& shape) {
  py::dict d;
  if (const auto* r = std::get_if<scenario::Rectangle>(&shape)) {
    d["kind"] = "rectangle";
    d["length"] = r->length;
    d["width"] = r->width;
    d["orientation"] = r->orientation;
    d["center"] = py::make_tuple(r->center.x(), r->center.y());
  } else if (const auto* c = std::get_if<scenario::Circle>(&shape)) {
    d["kind"] = "circle";
    d["radius"] = c->radius;
    d["center"] = py::make_tuple(c->center.x(), c->center.y());
  } else {
    d["kind"] = "polygon";
    d["points"] = points(std::get<scenario::Polygon>(shape).points);
  }
  return d;
}

py::dict state_dict(const scenario::ObstacleState& s) {
  py::dict d;
  d["time_step"] = s.time_step;
  d["x"] = s.position.x();
  d["y"] = s.position.y();
  d["orientation"] = s.orientation;
  d["velocity"] = s.velocity;
  d["acceleration"] = optional_number(s.acceleration);
  d["yaw_rate"] = optional_number(s.yaw_rate);
  d["slip_angle"] = optional_number(s.slip_angle);
  return d;
}

py::object interval(const std::optional<scenario::RealInterval>& i) {
  return i ? py::object(py::make_tuple(i->lo, i->hi)) : py::object(py::none());
}

const char* role_name(scenario::ObstacleRole r) {
  switch (r) {
    case scenario::ObstacleRole::dynamic_obstacle: return "dynamic";
    case scenario::ObstacleRole::static_obstacle: return "static";
    case scenario::ObstacleRole::environment_obstacle: return "environment";
    case scenario::ObstacleRole::phantom_obstacle: return "phantom";
  }
  return "unknown";
}

/// A scenario as read, with the file it came from (methods that load models need it).
struct Scenario {
  std::shared_ptr<const scenario::Scenario> sc;
  std::string path;
};

Scenario read_scenario_file(const std::string& path) {
  if (!fs::exists(path)) throw std::invalid_argument(path + ": no such file");
  return {std::make_shared<const scenario::Scenario>(scenario::read_scenario(path)), path};
}

py::list lanelets(const Scenario& s) {
  py::list out;
  for (const auto& [id, l] : s.sc->lanelets) {
    py::dict d;
    d["id"] = id;
    d["left_bound"] = points(l.left_bound);
    d["right_bound"] = points(l.right_bound);
    d["center_line"] = points(l.center_line());
    d["predecessors"] = l.predecessors;
    d["successors"] = l.successors;
    for (const auto& [key, adj] : {std::pair{"adjacent_left", &l.adjacent_left}, std::pair{"adjacent_right", &l.adjacent_right}}) {
      if (*adj) {
        py::dict a;
        a["ref"] = (*adj)->ref;
        a["same_direction"] = (*adj)->direction == scenario::DrivingDirection::same;
        d[key] = a;
      } else {
        d[key] = py::none();
      }
    }
    d["types"] = l.types;
    d["left_marking"] = l.left_marking;
    d["right_marking"] = l.right_marking;
    d["speed_limit_mps"] = optional_number(l.speed_limit_mps);
    out.append(d);
  }
  return out;
}

py::list obstacles(const Scenario& s) {
  py::list out;
  for (const auto& o : s.sc->obstacles) {
    py::dict d;
    d["id"] = o.id;
    d["role"] = role_name(o.role);
    d["type"] = std::string(core::to_string(o.type));
    d["shape"] = shape_dict(o.shape);
    d["length"] = o.length();
    d["width"] = o.width();
    std::vector<const scenario::ObstacleState*> all;
    if (o.initial_state) all.push_back(&*o.initial_state);
    for (const auto& st : o.trajectory) all.push_back(&st);
    d["states"] = table(all.size(), 6, [&](std::size_t i, double* r) {
      const scenario::ObstacleState& x = *all[i];
      r[0] = x.time_step, r[1] = x.position.x(), r[2] = x.position.y(), r[3] = x.orientation, r[4] = x.velocity;
      r[5] = x.acceleration ? *x.acceleration : std::numeric_limits<double>::quiet_NaN();
    });
    d["state_columns"] = "time_step, x, y, orientation, velocity, acceleration (NaN where the file has none)";
    out.append(d);
  }
  return out;
}

py::list planning_problems(const Scenario& s) {
  py::list out;
  for (const auto& p : s.sc->planning_problems) {
    py::dict d;
    d["id"] = p.id;
    d["initial_state"] = state_dict(p.initial_state);
    py::list goals;
    for (const auto& g : p.goals) {
      py::dict gd;
      gd["time_step"] = py::make_tuple(g.time_step.lo, g.time_step.hi);
      gd["velocity"] = interval(g.velocity);
      gd["orientation"] = interval(g.orientation);
      if (g.position) {
        py::dict pos;
        py::list shapes;
        for (const auto& sh : g.position->shapes) shapes.append(shape_dict(sh));
        pos["shapes"] = shapes;
        pos["lanelets"] = g.position->lanelets;
        gd["position"] = pos;
      } else {
        gd["position"] = py::none();
      }
      goals.append(gd);
    }
    d["goals"] = goals;
    out.append(d);
  }
  return out;
}

py::object from_json(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

std::string evaluate_case_json(const std::string& text) {
  nlohmann::json input;
  try {
    input = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("not valid JSON: ") + e.what());
  }
  nlohmann::json report;
  {
    py::gil_scoped_release free;
    report = risk::evaluate_case(input);
  }
  return report.dump();
}

sim::MethodSpec method_spec(const std::string& method, const std::string& methods_file) {
  const auto reg = sim::MethodRegistry::load(methods_file.empty() ? sim::MethodRegistry::default_file() : fs::path(methods_file));
  return reg.spec(method);
}

void check_planner(const std::string& planner) {
  if (planner.empty()) return;
  const std::vector<std::string> types = sim::planner_types();
  for (const auto& t : types) {
    if (t == planner) return;
  }
  std::string known;
  for (const auto& t : types) known += (known.empty() ? "" : ", ") + t;
  throw std::invalid_argument("planner '" + planner + "' is not a registered planner type (" + known + ")");
}

py::dict run(const std::string& path, const std::string& method, const std::string& planner, const std::string& perception,
             std::optional<int> planning_problem, const std::string& methods_file) {
  check_planner(planner);
  const sim::MethodSpec spec = method_spec(method, methods_file);
  const sim::PerceptionConfig pc = sim::perception_preset(perception);
  if (!fs::exists(path)) throw std::invalid_argument(path + ": no such file");
  sim::SimulationResult full;
  experiments::ScenarioResult r;
  {
    py::gil_scoped_release free;
    r = experiments::evaluate_one(path, spec, planner, pc, nullptr, &full, {}, 0, nullptr, planning_problem.value_or(-1));
  }
  if (r.outcome == "error" || r.outcome == "skipped") throw std::invalid_argument(r.error);
  py::dict d;
  d["outcome"] = from_json(experiments::outcome_json(path, r));
  d["trajectory"] = states(full.driven.states);
  d["trajectory_columns"] = kStateColumns;
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : full.steps) steps.push_back(experiments::step_json(s));
  d["steps"] = from_json(steps);
  return d;
}

/// One planning cycle of a method on a scenario.
class Planner {
 public:
  Planner(const std::string& method, const std::string& planner, const std::string& methods_file)
      : spec_(method_spec(method, methods_file)), planner_(planner) {
    check_planner(planner);
  }

  py::dict plan(const Scenario& s, std::optional<int> step, std::optional<int> planning_problem,
                std::optional<std::vector<double>> ego_state, const std::string& perception) const {
    const scenario::Scenario& sc = *s.sc;
    if (sc.planning_problems.empty()) throw std::invalid_argument(s.path + ": no planning problem");
    const scenario::PlanningProblem* pp = &sc.planning_problems.front();
    if (planning_problem) {
      pp = nullptr;
      for (const auto& p : sc.planning_problems) {
        if (p.id == *planning_problem) pp = &p;
      }
      if (pp == nullptr) throw std::invalid_argument(s.path + ": no planning problem " + std::to_string(*planning_problem));
    }
    const sim::PerceptionConfig pc = sim::perception_preset(perception);
    sim::MethodInstance inst = sim::instantiate(spec_, sim::MethodContext{&sc, s.path, pp->id}, planner_);
    const sim::SimulationConfig config;
    const sim::ClosedLoop loop(sc, pp->id, config);
    if (!loop.setup_error().empty()) {
      throw std::invalid_argument(s.path + ": planning problem " + std::to_string(pp->id) + ": " + loop.setup_error());
    }
    const int k = step.value_or(loop.first_step());
    if (k < loop.first_step() || k > loop.limit_step()) {
      throw std::invalid_argument("step " + std::to_string(k) + " outside the planning problem's steps [" +
                                  std::to_string(loop.first_step()) + ", " + std::to_string(loop.limit_step()) + "]");
    }
    core::State ego = sim::initial_ego_state(sc, *pp);
    if (ego_state) {
      const auto& e = *ego_state;
      if (e.size() < 4 || e.size() > 5) throw std::invalid_argument("ego: give [x, y, yaw, v] or [x, y, yaw, v, a]");
      for (const double v : e) {
        if (!std::isfinite(v)) throw std::invalid_argument("ego: every value must be finite");
      }
      ego.x = e[0], ego.y = e[1], ego.yaw = e[2], ego.v = e[3], ego.a = e.size() > 4 ? e[4] : 0.0;
    }
    ego.t_s = k * sc.dt;
    core::PlanResult plan;
    {
      py::gil_scoped_release free;
      sim::Perception sensors(pc);
      const auto observed = sensors.observe(k, ego, loop.world_at(k));
      core::PredictionSet predictions;
      predictions.t0_s = ego.t_s;
      predictions.dt_s = sc.dt;
      if (inst.predictor != nullptr) predictions = inst.predictor->predict(observed, ego.t_s, config.horizon_steps, sc.dt);
      core::PlanningContext ctx;
      ctx.ego = ego;
      ctx.vehicle = config.vehicle;
      ctx.reference = loop.reference();
      ctx.drivable = &loop.drivable();
      ctx.predictions = &predictions;
      ctx.risk = inst.risk.get();
      ctx.goal = &loop.goal();
      ctx.keep_candidates = true;
      plan = inst.planner->plan(ctx);
    }
    py::dict d;
    d["status"] = std::string(core::to_string(plan.status));
    d["reason"] = plan.reason;
    d["trajectory"] = states(plan.trajectory.states);
    d["trajectory_columns"] = kStateColumns;
    py::list candidates;
    for (const auto& c : plan.candidates) {
      py::dict cd;
      cd["tier"] = std::string(core::to_string(c.tier));
      cd["emergency"] = c.emergency;
      py::dict cost;
      cost["risk"] = c.cost.risk;
      cost["boundary"] = c.cost.boundary;
      cost["target"] = c.cost.target;
      cost["global_path"] = c.cost.global_path;
      cost["goal"] = c.cost.goal;
      cost["total"] = c.cost.total;
      cd["cost"] = cost;
      cd["trajectory"] = states(c.trajectory.states);
      candidates.append(cd);
    }
    d["candidates"] = candidates;
    d["plan_ms"] = plan.timings.total_ms;
    return d;
  }

  [[nodiscard]] const std::string& method() const { return spec_.name; }
  [[nodiscard]] std::string planner() const { return planner_.empty() || spec_.planner_fixed ? spec_.planner : planner_; }

 private:
  sim::MethodSpec spec_;
  std::string planner_;
};

}  // namespace
}  // namespace uap::python

PYBIND11_MODULE(_uap, m) {
  using namespace uap::python;
  m.doc() = "UAP: uncertainty-aware prediction and planning on CommonRoad scenarios (C++ core)";
  // A file that cannot be read is bad input, as std::invalid_argument is.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const uap::scenario::ScenarioError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Scenario>(m, "Scenario", "A CommonRoad scenario as read (read_scenario)")
      .def_property_readonly("path", [](const Scenario& s) { return s.path; })
      .def_property_readonly("benchmark_id", [](const Scenario& s) { return s.sc->benchmark_id; })
      .def_property_readonly("version", [](const Scenario& s) { return s.sc->version; })
      .def_property_readonly("dt", [](const Scenario& s) { return s.sc->dt; })
      .def_property_readonly("tags", [](const Scenario& s) { return s.sc->tags; })
      .def_property_readonly("author", [](const Scenario& s) { return s.sc->author; })
      .def_property_readonly("affiliation", [](const Scenario& s) { return s.sc->affiliation; })
      .def_property_readonly("source", [](const Scenario& s) { return s.sc->source; })
      .def_property_readonly("lanelets", &lanelets, "lanelets: bounds and centre line as (n, 2) arrays, neighbours")
      .def_property_readonly("obstacles", &obstacles, "obstacles: shape, type, role, states as an (n, 6) array")
      .def_property_readonly("planning_problems", &planning_problems,
                             "planning problems: initial state and every goal state with every field")
      .def("__repr__", [](const Scenario& s) {
        return "<uap.Scenario " + s.sc->benchmark_id + " (" + s.sc->version + "): " + std::to_string(s.sc->lanelets.size()) +
               " lanelets, " + std::to_string(s.sc->obstacles.size()) + " obstacles, " +
               std::to_string(s.sc->planning_problems.size()) + " planning problems>";
      });

  m.def("read_scenario", &read_scenario_file, py::arg("path"), "Read a CommonRoad file (2017a-2020a)");
  m.def("_evaluate_case_json", &evaluate_case_json, py::arg("text"));
  m.def("run", &run, py::arg("path"), py::arg("method"), py::arg("planner") = "", py::arg("perception") = "ideal",
        py::arg("planning_problem") = py::none(), py::arg("methods") = "",
        "Run a scenario in closed loop (as `uap run --json`): outcome, driven trajectory, per-step log");
  m.def("planner_types", &uap::sim::planner_types);

  py::class_<Planner>(m, "Planner", "A method of the registry, for single planning cycles")
      .def(py::init<const std::string&, const std::string&, const std::string&>(), py::arg("method"),
           py::arg("planner") = "", py::arg("methods") = "")
      .def_property_readonly("method", &Planner::method)
      .def_property_readonly("planner", &Planner::planner)
      .def("plan", &Planner::plan, py::arg("scenario"), py::arg("step") = py::none(), py::arg("planning_problem") = py::none(),
           py::arg("ego") = py::none(), py::arg("perception") = "ideal",
           "Plan one cycle at a time step (default: the planning problem's first) from the ego state "
           "(default: its initial state): status, reason, trajectory, every candidate's tier and cost terms");
}
