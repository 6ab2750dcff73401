// uap_prediction_node: the method's predictor (built through uap_sim's method registry) on every
// observation; publishes the PredictionSet of the cycle.
#include "node_common.hpp"

#include <chrono>

namespace uap::dds {
namespace {
constexpr const char* kMe = "uap_prediction_node";
}  // namespace

int run_prediction_node(const NodeOptions& o) {
  detail::MethodPart part;
  const auto load = [&] {
    // Only the predictor is used here: a cheap planner and no risk model.
    detail::build_part(part, o, [](sim::MethodSpec& spec) {
      spec.planner = "sampling";
      spec.planner_fixed = true;
      spec.risk = "none";
    });
  };
  const auto run = [&]() -> int {
    Session session = detail::open_session(o, NodeRole::prediction);
    detail::PredictionWriter pred(session, kPredictionTopic);
    if (!detail::wait_for_peer(pred, session, o, kMe, std::string("uap_planner_node subscribed to ") + kPredictionTopic)) {
      return kNodeFailed;
    }
    return detail::follow_cycles(session, o, kMe, [&](const CycleInput& in) {
      const auto t0 = std::chrono::steady_clock::now();
      core::PredictionSet p;
      if (part.inst.predictor) {
        p = part.inst.predictor->predict(in.obstacles, in.t0_s, in.horizon_steps, in.dt_s);
      } else {
        p.t0_s = in.t0_s;
        p.dt_s = in.dt_s;
      }
      uap_msgs::PredictionSet out = to_msg(p, in.cycle, in.step);
      out.predict_ms(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      out.predictor(part.inst.predictor ? std::string(part.inst.predictor->name()) : "none");
      pred.write(out);
      if (o.verbose) std::cerr << kMe << ": cycle " << in.cycle << ": " << p.obstacles.size() << " obstacles predicted\n";
    });
  };
  return detail::run_node(kMe, load, run);
}

}  // namespace uap::dds
