// uap_sim_node: uap_sim's closed loop (evaluate_one, unchanged) with the predictor and planner
// replaced by stand-ins that talk DDS: the predictor stand-in records the cycle's perceived
// obstacles, the planner stand-in publishes them with the ego state and waits for the trajectory
// (emergency braking when none comes in time), and the risk stand-in hands the closed loop the
// risk the planner node computed for the plan it sent.
#include "node_common.hpp"

#include "uap_core/atomic_file.hpp"
#include "uap_experiments/evaluation.hpp"
#include "uap_sim/perception.hpp"
#include "uap_experiments/run_log.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <memory>

namespace uap::dds {
namespace {

using detail::seconds;
constexpr const char* kMe = "uap_sim_node";

/// What the stand-ins share during one run.
struct Link {
  detail::ObservationWriter* obs = nullptr;
  detail::TrajectoryReader* traj = nullptr;
  const NodeOptions* options = nullptr;
  CycleInput pending;
  bool has_pending = false;
  int cycle = 0;
  double last_risk = -1.0;
  // Statistics reported with the result.
  int aged_prediction_steps = 0;
  int trajectory_timeouts = 0;
  int planner_gone_at_cycle = -1;
  double max_prediction_age_s = 0.0;
  double roundtrip_ms_sum = 0.0;
};

/// A stand-in for one of the closed loop's parts (`Part`: predictor, planner, risk model); all of
/// them share the run's Link.
template <class Part>
class StandIn : public Part {
 public:
  explicit StandIn(Link& link) : link_(link) {}

 protected:
  Link& link_;
};

class ObservationCapture final : public StandIn<core::Predictor> {
 public:
  using StandIn::StandIn;
  [[nodiscard]] std::string_view name() const override { return "dds_observer"; }
  [[nodiscard]] core::PredictionSet predict(const std::vector<core::ObservedObstacle>& observed, double t0_s,
                                            int horizon_steps, double dt_s) override {
    link_.pending.obstacles = observed;
    link_.pending.t0_s = t0_s;
    link_.pending.horizon_steps = horizon_steps;
    link_.pending.dt_s = dt_s;
    link_.has_pending = true;
    core::PredictionSet empty;  // what the in-process loop hands a planner without a predictor
    empty.t0_s = t0_s;
    empty.dt_s = dt_s;
    return empty;
  }
};

class RemotePlanner final : public StandIn<core::TrajectoryPlanner> {
 public:
  using StandIn::StandIn;
  [[nodiscard]] std::string_view name() const override { return "dds_remote"; }
  [[nodiscard]] core::PlanResult plan(const core::PlanningContext& ctx) override {
    if (!link_.has_pending) throw std::logic_error("uap_sim_node: the closed loop planned without observing first");
    CycleInput in = std::move(link_.pending);
    link_.has_pending = false;
    in.cycle = link_.cycle++;
    if (link_.options->fault_kill_at_cycle >= 0 && in.cycle >= link_.options->fault_kill_at_cycle) {
      std::cerr << kMe << ": fault injection: SIGKILL at cycle " << in.cycle << "\n";
      std::raise(SIGKILL);
    }
    in.step = static_cast<int>(std::lround(in.t0_s / in.dt_s));
    in.ego = ctx.ego;
    uap_msgs::Observation msg = to_msg(in);
    const auto t0 = std::chrono::steady_clock::now();
    link_.obs->write(msg);
    uap_msgs::PlannedTrajectory reply;
    const NodeOptions& o = *link_.options;
    const bool planner_gone = link_.planner_gone_at_cycle >= 0;
    const WaitResult w = planner_gone ? WaitResult::peer_gone
                                      : link_.traj->wait([&](const uap_msgs::PlannedTrajectory& m) { return m.cycle() == in.cycle; },
                                                         o.timeouts.trajectory_deadline_s, reply);
    link_.roundtrip_ms_sum += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (w == WaitResult::stopped) throw std::runtime_error("uap_sim_node: stopped by a signal at cycle " + std::to_string(in.cycle));
    if (w != WaitResult::received) {
      ++link_.trajectory_timeouts;
      if (w == WaitResult::peer_gone && link_.planner_gone_at_cycle < 0) {
        link_.planner_gone_at_cycle = in.cycle;
        std::cerr << kMe << ": uap_planner_node left the domain (killed?) at cycle " << in.cycle
                  << "; emergency braking from now on\n";
      } else if (w == WaitResult::timeout) {
        std::cerr << kMe << ": no trajectory for cycle " << in.cycle << " (step " << in.step << ") within "
                  << seconds(o.timeouts.trajectory_deadline_s) << "; emergency braking\n";
      }
      core::PlanResult r;
      r.trajectory = core::emergency_braking(ctx.ego, ctx.vehicle, in.horizon_steps, in.dt_s);
      r.status = core::PlanStatus::emergency;
      r.reason = "dds_no_trajectory";
      link_.last_risk = -1.0;
      return r;
    }
    CycleOutput out = from_msg(reply);
    if (!out.error.empty()) throw std::runtime_error("uap_planner_node failed at cycle " + std::to_string(in.cycle) + ": " + out.error);
    if (out.prediction_aged) {
      ++link_.aged_prediction_steps;
      link_.max_prediction_age_s = std::max(link_.max_prediction_age_s, out.prediction_age_s);
    }
    link_.last_risk = out.has_risk ? out.risk_prediction : -1.0;
    core::PlanResult r;
    r.trajectory = std::move(out.trajectory);
    r.status = out.status;
    r.reason = std::move(out.reason);
    r.timings = out.timings;
    return r;
  }
};

/// The closed loop's risk (prediction) per step is the planner node's: it holds the risk model
/// and the prediction the plan was made with.
class RelayedRisk final : public StandIn<core::RiskModel> {
 public:
  using StandIn::StandIn;
  [[nodiscard]] std::string_view name() const override { return "dds_relayed"; }
  void prepare(const core::PredictionSet&, const core::VehicleParameters&) override {}
  [[nodiscard]] double total(const core::Trajectory&) const override { return link_.last_risk; }
  [[nodiscard]] core::PreliminaryCheckResult preliminary_check(const core::Trajectory&) const override { return {}; }
  [[nodiscard]] core::RiskResult evaluate(const core::Trajectory&, const core::VehicleParameters&,
                                          const core::PredictionSet&) const override {
    core::RiskResult r;
    r.total = link_.last_risk;
    return r;
  }
  [[nodiscard]] core::PreliminaryCheckResult preliminary_check(const core::Trajectory&, const core::VehicleParameters&,
                                                               const core::PredictionSet&) const override {
    return {};
  }
};

void emit(const NodeOptions& o, const nlohmann::json& j) {
  if (o.result_file.empty()) {
    std::cout << j.dump() << "\n";
  } else {
    core::write_file_atomically(o.result_file, j.dump() + "\n");
  }
}

}  // namespace

int run_sim_node(const NodeOptions& o) {
  sim::MethodSpec method;
  sim::PerceptionConfig perception;
  const auto load = [&] {
    method = detail::load_method(o);
    perception = sim::perception_preset(o.perception);
    if (!std::filesystem::exists(o.scenario)) throw std::runtime_error(o.scenario.string() + ": no such file");
  };
  const auto run = [&]() -> int {
    Session session = detail::open_session(o, NodeRole::sim);
    const int domain = session.domain_id();
    detail::TrajectoryReader traj(session, kTrajectoryTopic);
    detail::ObservationWriter obs(session, kObservationTopic);
    // Prediction and planner nodes subscribe to the observations only once their own writers are
    // matched downstream, so two matched readers here mean the whole chain is connected.
    const auto t_start = std::chrono::steady_clock::now();
    WaitResult w = obs.wait_matched(2, o.timeouts.startup_s);
    if (w == WaitResult::received) {
      const double left = o.timeouts.startup_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      w = traj.wait_matched(1, std::max(left, 0.0));
    }
    if (w != WaitResult::received) {
      const std::string msg = "the prediction and planner nodes did not connect on domain " + std::to_string(domain) + " within " +
                              seconds(o.timeouts.startup_s) + " (observation readers matched: " + std::to_string(obs.matched()) +
                              " of 2): are uap_prediction_node and uap_planner_node running with the same domain id?";
      std::cerr << kMe << ": " << msg << "\n";
      emit(o, {{"error", msg}, {"exit", "failed"}});
      return kNodeFailed;
    }
    if (o.verbose) std::cerr << kMe << ": connected on domain " << domain << "\n";

    auto link = std::make_shared<Link>();
    link->obs = &obs;
    link->traj = &traj;
    link->options = &o;
    sim::register_predictor("dds_observer", [link](const sim::MethodSpec&, const sim::MethodContext&) -> std::unique_ptr<core::Predictor> {
      return std::make_unique<ObservationCapture>(*link);
    });
    sim::register_planner("dds_remote", [link](const sim::MethodSpec&, const sim::MethodContext&) -> std::unique_ptr<core::TrajectoryPlanner> {
      return std::make_unique<RemotePlanner>(*link);
    });
    sim::register_risk_model("dds_relayed", [link](const sim::MethodSpec&, const sim::MethodContext&) -> std::unique_ptr<core::RiskModel> {
      return std::make_unique<RelayedRisk>(*link);
    });
    sim::MethodSpec remote = method;
    remote.predictor = "dds_observer";
    remote.planner = "dds_remote";
    remote.planner_fixed = true;
    if (method.risk != "none") remote.risk = "dds_relayed";

    sim::SimulationResult full;
    experiments::ScenarioResult r = experiments::evaluate_one(o.scenario, remote, "", perception, nullptr, &full);
    r.planner = (!o.planner.empty() && !method.planner_fixed) ? o.planner : method.planner;

    // Tell the others the run is over and wait until they have it (reliable, but only while we live).
    uap_msgs::Observation fin;
    fin.finished(true);
    fin.cycle(link->cycle);
    fin.message(r.outcome);
    obs.write(fin);
    obs.flush(2.0);

    nlohmann::json dds = {{"domain", domain},
                          {"cycles", link->cycle},
                          {"aged_prediction_steps", link->aged_prediction_steps},
                          {"max_prediction_age_s", link->max_prediction_age_s},
                          {"trajectory_timeouts", link->trajectory_timeouts},
                          {"emergency_braking_steps", link->trajectory_timeouts},
                          {"planner_gone_at_cycle", link->planner_gone_at_cycle >= 0 ? nlohmann::json(link->planner_gone_at_cycle) : nlohmann::json(nullptr)},
                          {"roundtrip_ms_mean", link->cycle > 0 ? link->roundtrip_ms_sum / link->cycle : 0.0}};
    if (r.outcome == "error" || r.outcome == "skipped") {
      std::cerr << kMe << ": " << r.error << "\n";
      emit(o, {{"error", r.error}, {"exit", r.outcome}, {"dds", dds}});
      // A signal or a failing planner node is not bad input.
      const bool broke = stop_requested() || r.error.find("uap_planner_node failed") != std::string::npos;
      return broke ? kNodeFailed : kNodeBadInput;
    }
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& s : full.steps) steps.push_back(experiments::step_json(s));
    nlohmann::json driven = nlohmann::json::array();
    for (const auto& s : full.driven.states) driven.push_back({s.t_s, s.x, s.y, s.yaw, s.v, s.a, s.curvature});
    emit(o, {{"outcome", experiments::outcome_json(o.scenario.string(), r)}, {"steps", steps}, {"driven", driven}, {"dds", dds}});
    if (o.verbose) std::cerr << kMe << ": " << r.scenario << ": " << r.outcome << " after " << link->cycle << " cycles\n";
    return kNodeOk;
  };
  // The result says why there is none.
  const auto failed = [&](const char* what, int status) {
    emit(o, {{"error", what}, {"exit", status == kNodeBadInput ? "bad_input" : "failed"}});
  };
  return detail::run_node(kMe, load, run, failed);
}

}  // namespace uap::dds
