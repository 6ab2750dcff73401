// uap_planner_node: the method's planner and risk model (built through uap_sim's method
// registry) on the scenario's own fixtures (reference path, drivable area, goal); per cycle it
// pairs the observation (ego state) with the prediction of the same cycle, or, past the deadline,
// with the last prediction it has (aged), and publishes the plan.
#include "node_common.hpp"

#include "uap_sim/simulator.hpp"

#include <chrono>
#include <memory>

namespace uap::dds {
namespace {
constexpr const char* kMe = "uap_planner_node";
}  // namespace

int run_planner_node(const NodeOptions& o) {
  detail::MethodPart part;
  std::unique_ptr<sim::ClosedLoop> fixtures;
  core::PlanningGoal goal;
  const sim::SimulationConfig config;  // the ego vehicle of the simulator's loop
  const auto load = [&] {
    // The prediction node predicts.
    detail::build_part(part, o, [](sim::MethodSpec& spec) { spec.predictor = "none"; }, o.planner);
    if (part.context.planning_problem_id >= 0) {
      fixtures = std::make_unique<sim::ClosedLoop>(part.sc, part.context.planning_problem_id, config);
      goal = sim::planning_goal(part.sc, fixtures->problem(), fixtures->reference());
    }
  };
  const auto run = [&]() -> int {
    Session session = detail::open_session(o, NodeRole::planner);
    detail::PredictionReader preds(session, kPredictionTopic);
    detail::TrajectoryWriter traj(session, kTrajectoryTopic);
    if (!detail::wait_for_peer(traj, session, o, kMe, std::string("uap_sim_node subscribed to ") + kTrajectoryTopic)) {
      return kNodeFailed;
    }
    int aged = 0;
    const int rc = detail::follow_cycles(session, o, kMe, [&](const CycleInput& in) {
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
        ctx.risk = part.inst.risk.get();
        ctx.goal = &goal;
        ctx.keep_candidates = false;  // the message carries the selection only
        core::PlanResult plan = part.inst.planner->plan(ctx);
        if (part.inst.risk != nullptr && !plan.trajectory.empty()) {
          out.has_risk = true;
          out.risk_prediction = part.inst.risk->evaluate(plan.trajectory, config.vehicle, p).total;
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
    });
    if (rc == kNodeOk && aged > 0) std::cerr << kMe << ": planned " << aged << " cycles with an aged prediction\n";
    return rc;
  };
  return detail::run_node(kMe, load, run);
}

}  // namespace uap::dds
