// JSON case I/O: strict parsing with JSON-path error messages, and the all-models report.
#include "uap_risk/risk_case.hpp"

#include "uap_risk/harm.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace uap::risk {

using nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument(path + ": " + what);
}

const json& member(const json& obj, const std::string& path, const char* key) {
  if (!obj.is_object()) fail(path, "must be an object");
  const auto it = obj.find(key);
  if (it == obj.end()) fail(path.empty() ? key : path + "." + key, "missing");
  return *it;
}

const json* optional_member(const json& obj, const char* key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

std::string child(const std::string& path, const char* key) { return path.empty() ? key : path + "." + key; }
std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

double number(const json& v, const std::string& path) {
  if (!v.is_number()) fail(path, "must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(path, "not a finite number");
  return d;
}

double number_or(const json& obj, const std::string& path, const char* key, double fallback) {
  const json* v = optional_member(obj, key);
  return v ? number(*v, child(path, key)) : fallback;
}

const json& array(const json& v, const std::string& path) {
  if (!v.is_array()) fail(path, "must be an array");
  return v;
}

core::Vec2 vec2(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 2) fail(path, "must be [x, y]");
  return {number(v[0], index(path, 0)), number(v[1], index(path, 1))};
}

core::Mat2 covariance(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 2 || !v[0].is_array() || v[0].size() != 2 || !v[1].is_array() ||
      v[1].size() != 2) {
    fail(path, "must be [[xx, xy], [yx, yy]]");
  }
  core::Mat2 c;
  for (std::size_t i = 0; i < 2; ++i) {
    for (std::size_t j = 0; j < 2; ++j) {
      c(static_cast<int>(i), static_cast<int>(j)) = number(v[i][j], index(index(path, i), j));
    }
  }
  // The test of core::ObstaclePrediction::validate(): symmetric, strictly positive definite.
  if (const char* problem = core::covariance_problem(c)) fail(path, std::string(problem).substr(3));  // "is not ..."
  return c;
}

core::State state(const json& v, const std::string& path, double default_t) {
  core::State s;
  s.t_s = number_or(v, path, "t_s", default_t);
  s.x = number(member(v, path, "x"), child(path, "x"));
  s.y = number(member(v, path, "y"), child(path, "y"));
  s.yaw = number_or(v, path, "yaw", 0.0);
  s.v = number_or(v, path, "v", 0.0);
  s.a = number_or(v, path, "a", 0.0);
  s.curvature = number_or(v, path, "curvature", 0.0);
  return s;
}

}  // namespace

RiskCase parse_risk_case(const json& j) {
  RiskCase rc;
  if (!j.is_object()) fail("<root>", "must be an object");
  if (const json* p = optional_member(j, "parameters")) {
    if (!p->is_object()) fail("parameters", "must be an object");
    // JSON is YAML: the parameters block takes the keys of config/risk.yaml.
    rc.parameters = parse_risk_parameters(p->dump(), "parameters");
  }

  const json& ego = member(j, "", "ego");
  if (const json* veh = optional_member(ego, "vehicle")) {
    if (const json* t = optional_member(*veh, "commonroad_type")) {
      if (!t->is_number_integer()) fail("ego.vehicle.commonroad_type", "must be 1, 2 or 3");
      try {
        rc.vehicle = core::commonroad_vehicle(t->get<int>());
      } catch (const std::exception& e) {
        fail("ego.vehicle.commonroad_type", e.what());
      }
    }
    rc.vehicle.length_m = number_or(*veh, "ego.vehicle", "length_m", rc.vehicle.length_m);
    rc.vehicle.width_m = number_or(*veh, "ego.vehicle", "width_m", rc.vehicle.width_m);
    rc.vehicle.mass_kg = number_or(*veh, "ego.vehicle", "mass_kg", rc.vehicle.mass_kg);
    if (!(rc.vehicle.length_m > 0.0) || !(rc.vehicle.width_m > 0.0) || !(rc.vehicle.mass_kg > 0.0)) {
      fail("ego.vehicle", "length_m, width_m and mass_kg must be > 0");
    }
  }
  rc.ego.dt_s = number_or(ego, "ego", "dt_s", 0.1);
  if (!(rc.ego.dt_s > 0.0)) fail("ego.dt_s", "must be > 0");
  const json& es = array(member(ego, "ego", "states"), "ego.states");
  if (es.empty()) fail("ego.states", "must not be empty");
  for (std::size_t i = 0; i < es.size(); ++i) {
    rc.ego.states.push_back(state(es[i], index("ego.states", i), static_cast<double>(i) * rc.ego.dt_s));
  }
  for (std::size_t i = 1; i < rc.ego.states.size(); ++i) {
    const double step = rc.ego.states[i].t_s - rc.ego.states[i - 1].t_s;
    if (std::abs(step - rc.ego.dt_s) > 1e-6) fail(index("ego.states", i) + ".t_s", "states must be dt_s apart");
  }

  const json* pred = optional_member(j, "prediction");
  rc.predictions.t0_s = pred ? number_or(*pred, "prediction", "t0_s", rc.ego.states.front().t_s) : rc.ego.states.front().t_s;
  rc.predictions.dt_s = pred ? number_or(*pred, "prediction", "dt_s", rc.ego.dt_s) : rc.ego.dt_s;
  if (!(rc.predictions.dt_s > 0.0)) fail("prediction.dt_s", "must be > 0");

  const json& obs = array(member(j, "", "obstacles"), "obstacles");
  rc.has_ground_truth = !obs.empty();
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const std::string op = index("obstacles", i);
    const json& o = obs[i];
    const json& idj = member(o, op, "id");
    if (!idj.is_number_integer()) fail(child(op, "id"), "must be an integer");
    const int id = idj.get<int>();
    for (const auto& other : rc.predictions.obstacles) {
      if (other.obstacle_id() == id) fail(child(op, "id"), "duplicate obstacle id " + std::to_string(id));
    }
    core::ObstacleType type = core::ObstacleType::car;
    if (const json* t = optional_member(o, "type")) {
      if (!t->is_string()) fail(child(op, "type"), "must be a string");
      const auto parsed = core::parse_obstacle_type(t->get<std::string>());
      if (!parsed) fail(child(op, "type"), "'" + t->get<std::string>() + "' is not a CommonRoad obstacle type");
      type = *parsed;
    }
    const double length = number(member(o, op, "length_m"), child(op, "length_m"));
    const double width = number(member(o, op, "width_m"), child(op, "width_m"));
    if (!(length > 0.0) || !(width > 0.0)) fail(op, "length_m and width_m must be > 0");

    const std::string pp = child(op, "prediction");
    const json& pj = member(o, op, "prediction");
    const json& members = array(member(pj, pp, "members"), child(pp, "members"));
    if (members.empty()) fail(child(pp, "members"), "must not be empty");
    int K = -1;
    int T = -1;
    for (std::size_t m = 0; m < members.size(); ++m) {
      const std::string mp = index(child(pp, "members"), m);
      const json& modes = array(member(members[m], mp, "modes"), child(mp, "modes"));
      if (modes.empty()) fail(child(mp, "modes"), "must not be empty");
      if (K < 0) K = static_cast<int>(modes.size());
      if (static_cast<int>(modes.size()) != K) fail(child(mp, "modes"), "every member needs the same number of modes");
      for (std::size_t k = 0; k < modes.size(); ++k) {
        const std::string kp = index(child(mp, "modes"), k);
        const json& steps = array(member(modes[k], kp, "steps"), child(kp, "steps"));
        if (T < 0) T = static_cast<int>(steps.size());
        if (static_cast<int>(steps.size()) != T) fail(child(kp, "steps"), "every mode needs the same number of steps");
      }
    }
    core::ObstaclePrediction pr(id, type, length, width, static_cast<int>(members.size()), K, T);
    if (const json* y = optional_member(o, "initial_yaw")) pr.set_initial_heading(number(*y, child(op, "initial_yaw")));
    if (const json* v = optional_member(o, "initial_v")) pr.set_initial_speed(number(*v, child(op, "initial_v")));
    for (std::size_t m = 0; m < members.size(); ++m) {
      const std::string mp = index(child(pp, "members"), m);
      const json& modes = members[m]["modes"];
      double sum = 0.0;
      for (std::size_t k = 0; k < modes.size(); ++k) {
        const std::string kp = index(child(mp, "modes"), k);
        const double w = modes.size() == 1 && !modes[k].contains("weight")
                             ? 1.0
                             : number(member(modes[k], kp, "weight"), child(kp, "weight"));
        if (w < 0.0 || w > 1.0) fail(child(kp, "weight"), "must be in [0, 1]");
        pr.set_weight(static_cast<int>(m), static_cast<int>(k), w);
        sum += w;
        const json& steps = modes[k]["steps"];
        for (std::size_t t = 0; t < steps.size(); ++t) {
          const std::string tp = index(child(kp, "steps"), t);
          core::Gaussian2& g = pr.at(static_cast<int>(m), static_cast<int>(k), static_cast<int>(t));
          g.mean = vec2(member(steps[t], tp, "mean"), child(tp, "mean"));
          g.cov = covariance(member(steps[t], tp, "cov"), child(tp, "cov"));
        }
      }
      if (std::abs(sum - 1.0) > 1e-6) {
        std::ostringstream os;
        os << "mode weights sum to " << sum << ", not 1";
        fail(mp, os.str());
      }
    }
    if (const json* st = optional_member(o, "states")) {
      const std::string sp = child(op, "states");
      array(*st, sp);
      ObstacleMotion mo{id, {}};
      for (std::size_t t = 0; t < st->size(); ++t) {
        mo.states.push_back(state((*st)[t], index(sp, t), rc.predictions.t0_s + static_cast<double>(t + 1) * rc.predictions.dt_s));
      }
      if (static_cast<int>(mo.states.size()) < T) rc.has_ground_truth = false;
      rc.futures.push_back({id, type, length, width, mo.states});
      rc.motion.push_back(std::move(mo));
    } else {
      rc.has_ground_truth = false;
    }
    try {
      pr.validate();
    } catch (const std::exception& e) {
      fail(op, e.what());
    }
    rc.predictions.obstacles.push_back(std::move(pr));
  }
  return rc;
}

namespace {

/// The JSON array of to_json(x) for every x of items, in order.
template <class Items, class ToJson>
json json_array(const Items& items, ToJson to_json) {
  json out = json::array();
  for (const auto& x : items) out.push_back(to_json(x));
  return out;
}

json check_json(const CheckDetail& c, CheckVariant v) {
  json out = {{"variant", std::string(to_string(v))},
              {"pass", c.result.pass},
              {"collision_rate", c.result.collision_rate},
              {"obstacle_id", c.result.obstacle_id}};
  out["obstacles"] = json_array(c.obstacles, [](const CheckDetail::Obstacle& o) {
    return json{{"id", o.obstacle_id},
                {"collides", o.collides},
                {"member_rate", o.member_rate},
                {"rate", o.rate},
                {"pass", o.pass}};
  });
  return out;
}

}  // namespace

json evaluate_case(const RiskCase& rc) {
  json out;
  out["ego"] = {{"length_m", rc.vehicle.length_m}, {"width_m", rc.vehicle.width_m}, {"mass_kg", rc.vehicle.mass_kg},
                {"states", rc.ego.states.size()}};

  // Raw breakdown: every member x mode of every obstacle, per step.
  {
    RiskModelSpec raw = risk_model_spec("comprehensive_wR_avgR", rc.parameters);
    raw.check = CheckVariant::none;
    UncertaintyRiskModel model(raw, rc.parameters);
    model.prepare(rc.predictions, rc.vehicle, rc.motion);
    const RiskDetail d = model.detail(rc.ego);
    json obstacles = json::array();
    for (std::size_t i = 0; i < d.obstacles.size(); ++i) {
      const ObstacleDetail& od = d.obstacles[i];
      const core::ObstaclePrediction& op = rc.predictions.obstacles[i];
      json members = json::array();
      for (int m = 0; m < od.members; ++m) {
        json modes = json::array();
        for (int k = 0; k < od.modes; ++k) {
          const ComponentTrace& ct = od.components[static_cast<std::size_t>(m * od.modes + k)];
          modes.push_back({{"weight", ct.weight},
                           {"p_collision", ct.p_collision},
                           {"harm", ct.harm},
                           {"risk", ct.risk},
                           {"max_risk", ct.max_risk}});
        }
        members.push_back({{"modes", std::move(modes)}});
      }
      obstacles.push_back({{"id", od.obstacle_id},
                           {"type", std::string(core::to_string(op.type()))},
                           {"mass_kg", obstacle_mass_kg(op.type(), op.length_m(), op.width_m(), rc.parameters.harm)},
                           {"members", std::move(members)}});
    }
    out["obstacles"] = std::move(obstacles);
  }

  json models = json::object();
  json totals = json::object();
  json comprehensive = json::object();
  for (const std::string& name : risk_model_names()) {
    auto model = make_risk_model(name, rc.parameters);
    if (name == "ground_truth") {
      if (!rc.has_ground_truth) {
        totals["ground_truth"] = nullptr;
        continue;
      }
      model->prepare(ground_truth_predictions(rc.predictions.t0_s, rc.predictions.dt_s, rc.futures,
                                              rc.parameters.ground_truth_covariance),
                     rc.vehicle, rc.motion);
    } else {
      model->prepare(rc.predictions, rc.vehicle, rc.motion);
    }
    const RiskDetail d = model->detail(rc.ego);
    const CheckDetail c = model->check(rc.ego);
    json per = json_array(d.obstacles, [](const ObstacleDetail& o) {
      return json{{"id", o.obstacle_id},
                  {"risk", o.risk},
                  {"per_step", o.per_step},
                  {"per_member", o.per_member},
                  {"per_mode", o.per_mode}};
    });
    models[name] = {{"components", std::string(to_string(model->spec().components))},
                    {"g_ale", std::string(to_string(model->spec().aleatoric))},
                    {"g_epi", std::string(to_string(model->spec().epistemic))},
                    {"total", d.total},
                    {"per_obstacle", std::move(per)},
                    {"check", check_json(c, model->spec().check)}};
    const std::string prefix = "comprehensive_";
    if (name.rfind(prefix, 0) == 0) {
      comprehensive[name.substr(prefix.size())] = d.total;
    } else {
      totals[name] = d.total;
    }
  }
  totals["comprehensive"] = std::move(comprehensive);
  out["totals"] = std::move(totals);
  out["models"] = std::move(models);

  json checks = json::object();
  for (const CheckVariant v : {CheckVariant::sau, CheckVariant::lau, CheckVariant::ic, CheckVariant::mc,
                               CheckVariant::layered}) {
    RiskModelSpec spec = risk_model_spec("sau", rc.parameters);
    spec.name = "check";
    spec.check = v;
    UncertaintyRiskModel model(spec, rc.parameters);
    model.prepare(rc.predictions, rc.vehicle, rc.motion);
    checks[std::string(to_string(v))] = check_json(model.check(rc.ego), v);
  }
  out["checks"] = std::move(checks);
  out["parameters"] = {{"cutoff_m", rc.parameters.cutoff_m},
                       {"cc_th1", rc.parameters.cc_th1},
                       {"cc_th2", rc.parameters.cc_th2},
                       {"harm_model", std::string(to_string(rc.parameters.harm.model))},
                       {"harm_combination", std::string(to_string(rc.parameters.harm.combination))}};
  return out;
}

json evaluate_case(const json& case_json) { return evaluate_case(parse_risk_case(case_json)); }

}  // namespace uap::risk
