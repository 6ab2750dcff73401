// uap_planner_node: the method's planner and risk model (built through uap_sim's method
// registry) on the scenario's own fixtures (reference path, drivable area, goal); per cycle it
// pairs the observation (ego state) with the prediction of the same cycle, or, past the deadline,
// with the last prediction it has (aged), and publishes the plan.
#include "node_common.hpp"

#include "uap_scenario/io.hpp"
#include "uap_sim/simulator.hpp"

#include <chrono>
#include <csignal>
#include <memory>

namespace uap::dds {
namespace {
constexpr const char* kMe = "uap_planner_node";
}  // namespace

int run_planner_node(const NodeOptions& o) {
  scenario::Scenario sc;
  sim::MethodInstance inst;
  std::unique_ptr<sim::ClosedLoop> fixtures;
  core::PlanningGoal goal;
  const sim::SimulationConfig config;  // the ego vehicle of the simulator's loop
  try {
    sim::MethodSpec spec = detail::load_method(o);
    sc = scenario::read_scenario(o.scenario);
    spec.predictor = "none";  // the prediction node predicts
    const int pp = sc.planning_problems.empty() ? -1 : sc.planning_problems.front().id;
    inst = sim::instantiate(spec, sim::MethodContext{&sc, o.scenario, pp}, o.planner);
    if (pp >= 0) {
      fixtures = std::make_unique<sim::ClosedLoop>(sc, pp, config);
      goal = sim::planning_goal(sc, fixtures->problem(), fixtures->reference());
    }
  } catch (const std::exception& e) {
    std::cerr << kMe << ": " << e.what() << "\n";
    return kNodeBadInput;
  }
  try {
    const int domain = o.domain_id >= 0 ? o.domain_id : domain_id_from_environment();
    Session session(domain, static_cast<int>(NodeRole::planner), kMe);
    detail::PredictionReader preds(session, kPredictionTopic);
    detail::TrajectoryWriter traj(session, kTrajectoryTopic);
    if (const WaitResult w = traj.wait_matched(1, o.timeouts.startup_s); w != WaitResult::received) {
      detail::report_startup(kMe, std::string("uap_sim_node subscribed to ") + kTrajectoryTopic, domain, o.timeouts.startup_s, w);
      return kNodeFailed;
    }
    detail::ObservationReader obs(session, kObservationTopic);
    if (const WaitResult w = obs.wait_matched(1, o.timeouts.startup_s); w != WaitResult::received) {
      detail::report_startup(kMe, std::string("uap_sim_node publishing ") + kObservationTopic, domain, o.timeouts.startup_s, w);
      return kNodeFailed;
    }
    int last_cycle = -1;
    int aged = 0;
    for (;;) {
      uap_msgs::Observation msg;
      bool finished = false;
      const int rc = detail::next_observation(obs, o, kMe, last_cycle, msg, finished);
      if (rc >= 0) {
        if (finished && aged > 0) std::cerr << kMe << ": planned " << aged << " cycles with an aged prediction\n";
        return rc;
      }
      if (o.fault_kill_at_cycle >= 0 && msg.cycle() >= o.fault_kill_at_cycle) {
        std::cerr << kMe << ": fault injection: SIGKILL at cycle " << msg.cycle() << "\n";
        std::raise(SIGKILL);
      }
      const CycleInput in = from_msg(msg);
      last_cycle = in.cycle;
      CycleOutput out;
      out.cycle = in.cycle;
      out.step = in.step;
      try {
        if (fixtures == nullptr || fixtures->reference() == nullptr) {
          throw std::runtime_error(o.scenario.string() + ": no planning problem with a route to plan on");
        }
        // This cycle's prediction, or the last one there is, aged.
        uap_msgs::PredictionSet pm;
        const WaitResult w = preds.wait([&](const uap_msgs::PredictionSet& m) { return m.cycle() == in.cycle; },
                                        o.timeouts.prediction_deadline_s, pm);
        if (w == WaitResult::stopped) throw std::runtime_error("stopped by a signal");
        core::PredictionSet p;
        if (w == WaitResult::received) {
          p = from_msg(pm);
        } else {
          const auto last = preds.latest();
          if (last) {
            p = from_msg(*last);
            p.age_s = in.t0_s - p.t0_s;
          } else {
            p.t0_s = in.t0_s;
            p.dt_s = in.dt_s;
            p.age_s = in.t0_s;  // nothing ever came: as old as the run
          }
          out.prediction_aged = true;
          out.prediction_age_s = p.age_s;
          if (aged++ == 0 || o.verbose) {
            std::cerr << kMe << ": no prediction for cycle " << in.cycle << " within " << detail::seconds(o.timeouts.prediction_deadline_s)
                      << " (" << detail::why(w) << "); planning with "
                      << (last ? "the prediction of cycle " + std::to_string(last->cycle()) + ", aged " + detail::seconds(p.age_s)
                               : std::string("no prediction"))
                      << "\n";
          }
        }
        core::PlanningContext ctx;
        ctx.ego = in.ego;
        ctx.vehicle = config.vehicle;
        ctx.reference = fixtures->reference();
        ctx.drivable = &fixtures->drivable();
        ctx.predictions = &p;
        ctx.risk = inst.risk.get();
        ctx.goal = &goal;
        ctx.keep_candidates = false;  // the message carries the selection only
        core::PlanResult plan = inst.planner->plan(ctx);
        if (inst.risk != nullptr && !plan.trajectory.empty()) {
          out.has_risk = true;
          out.risk_prediction = inst.risk->evaluate(plan.trajectory, config.vehicle, p).total;
        }
        out.status = plan.status;
        out.reason = std::move(plan.reason);
        out.trajectory = std::move(plan.trajectory);
        out.timings = plan.timings;
      } catch (const std::exception& e) {
        out.error = e.what();
        std::cerr << kMe << ": cycle " << in.cycle << ": " << e.what() << "\n";
      }
      uap_msgs::PlannedTrajectory m = to_msg(out);
      traj.write(m);
      if (o.verbose) std::cerr << kMe << ": cycle " << in.cycle << ": " << core::to_string(out.status) << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << kMe << ": " << e.what() << "\n";
    return kNodeFailed;
  }
}

}  // namespace uap::dds
