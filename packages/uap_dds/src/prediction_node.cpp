// uap_prediction_node: the method's predictor (built through uap_sim's method registry) on every
// observation; publishes the PredictionSet of the cycle.
#include "node_common.hpp"

#include "uap_scenario/io.hpp"

#include <chrono>
#include <csignal>

namespace uap::dds {
namespace {
constexpr const char* kMe = "uap_prediction_node";
}  // namespace

int run_prediction_node(const NodeOptions& o) {
  scenario::Scenario sc;
  sim::MethodInstance inst;
  try {
    sim::MethodSpec spec = detail::load_method(o);
    sc = scenario::read_scenario(o.scenario);
    // Only the predictor is used here: a cheap planner and no risk model.
    spec.planner = "sampling";
    spec.planner_fixed = true;
    spec.risk = "none";
    const int pp = sc.planning_problems.empty() ? -1 : sc.planning_problems.front().id;
    inst = sim::instantiate(spec, sim::MethodContext{&sc, o.scenario, pp});
  } catch (const std::exception& e) {
    std::cerr << kMe << ": " << e.what() << "\n";
    return kNodeBadInput;
  }
  try {
    const int domain = o.domain_id >= 0 ? o.domain_id : domain_id_from_environment();
    Session session(domain, static_cast<int>(NodeRole::prediction), kMe);
    detail::PredictionWriter pred(session, kPredictionTopic);
    if (const WaitResult w = pred.wait_matched(1, o.timeouts.startup_s); w != WaitResult::received) {
      detail::report_startup(kMe, std::string("uap_planner_node subscribed to ") + kPredictionTopic, domain, o.timeouts.startup_s, w);
      return kNodeFailed;
    }
    // Subscribing to the observations only now tells the simulator that predictions can flow.
    detail::ObservationReader obs(session, kObservationTopic);
    if (const WaitResult w = obs.wait_matched(1, o.timeouts.startup_s); w != WaitResult::received) {
      detail::report_startup(kMe, std::string("uap_sim_node publishing ") + kObservationTopic, domain, o.timeouts.startup_s, w);
      return kNodeFailed;
    }
    int last_cycle = -1;
    for (;;) {
      uap_msgs::Observation msg;
      bool finished = false;
      const int rc = detail::next_observation(obs, o, kMe, last_cycle, msg, finished);
      if (rc >= 0) return rc;
      if (o.fault_kill_at_cycle >= 0 && msg.cycle() >= o.fault_kill_at_cycle) {
        std::cerr << kMe << ": fault injection: SIGKILL at cycle " << msg.cycle() << "\n";
        std::raise(SIGKILL);
      }
      const CycleInput in = from_msg(msg);
      const auto t0 = std::chrono::steady_clock::now();
      core::PredictionSet p;
      if (inst.predictor) {
        p = inst.predictor->predict(in.obstacles, in.t0_s, in.horizon_steps, in.dt_s);
      } else {
        p.t0_s = in.t0_s;
        p.dt_s = in.dt_s;
      }
      uap_msgs::PredictionSet out = to_msg(p, in.cycle, in.step);
      out.predict_ms(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      out.predictor(inst.predictor ? std::string(inst.predictor->name()) : "none");
      pred.write(out);
      last_cycle = in.cycle;
      if (o.verbose) std::cerr << kMe << ": cycle " << in.cycle << ": " << p.obstacles.size() << " obstacles predicted\n";
    }
  } catch (const std::exception& e) {
    std::cerr << kMe << ": " << e.what() << "\n";
    return kNodeFailed;
  }
}

}  // namespace uap::dds
