// Writes seed inputs for fuzz_dds_convert: real messages of each kind (as the nodes send them,
// through to_msg) framed as dds_cdr.hpp says. Usage: dds_seeds OUT_DIR
#include "dds_cdr.hpp"
#include "uap_dds/convert.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

void write(const std::filesystem::path& file, const std::vector<char>& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

uap::core::ObservedObstacle obstacle(int id, uap::core::ObstacleType type, int samples) {
  uap::core::ObservedObstacle o{.id = id, .type = type, .length_m = 4.5, .width_m = 1.8, .history = {}};
  for (int k = 0; k < samples; ++k) {
    o.history.push_back({.step = k, .observed = k % 4 != 3,
                         .state = {.t_s = 0.1 * k, .x = 2.0 * k, .y = 0.5, .yaw = 0.1, .v = 20.0, .a = 0.0, .curvature = 0.0}});
  }
  return o;
}

uap::core::ObstaclePrediction prediction(int id, int members, int modes, int steps) {
  uap::core::ObstaclePrediction p(id, uap::core::ObstacleType::car, 4.5, 1.8, members, modes, steps);
  p.set_initial_heading(0.2);
  p.set_initial_speed(12.0);
  for (int m = 0; m < members; ++m) {
    for (int k = 0; k < modes; ++k) {
      p.set_weight(m, k, 1.0 / modes);
      for (int t = 0; t < steps; ++t) p.at(m, k, t).mean = uap::core::Vec2(1.2 * t, 0.3 * k);
    }
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: dds_seeds OUT_DIR\n");
    return 2;
  }
  namespace dds = uap::dds;
  using uap::fuzz::framed;
  using uap::fuzz::MessageKind;
  const std::filesystem::path dir(argv[1]);
  std::filesystem::create_directories(dir);

  dds::CycleInput in;
  in.cycle = 3;
  in.step = 3;
  in.t0_s = 0.3;
  in.ego = {.t_s = 0.3, .x = 1.0, .y = 2.0, .yaw = 0.0, .v = 10.0, .a = 0.5, .curvature = 0.01};
  write(dir / "observation_empty", framed(MessageKind::observation, dds::to_msg(in)));
  in.obstacles = {obstacle(1, uap::core::ObstacleType::car, 5), obstacle(7, uap::core::ObstacleType::pedestrian, 2)};
  write(dir / "observation_two", framed(MessageKind::observation, dds::to_msg(in)));

  uap::core::PredictionSet p{.t0_s = 0.3, .dt_s = 0.1, .obstacles = {}, .age_s = 0.0};
  write(dir / "prediction_empty", framed(MessageKind::prediction_set, dds::to_msg(p, 3, 3)));
  p.obstacles = {prediction(1, 1, 1, 3), prediction(2, 2, 3, 2)};
  p.age_s = 0.1;
  write(dir / "prediction_ensemble", framed(MessageKind::prediction_set, dds::to_msg(p, 3, 3)));

  dds::CycleOutput out;
  out.cycle = 3;
  out.step = 3;
  out.reason = "lowest cost";
  out.trajectory.states = {in.ego, in.ego};
  out.has_risk = true;
  out.risk_prediction = 1e-4;
  write(dir / "planned_ok", framed(MessageKind::planned_trajectory, dds::to_msg(out)));
  out.status = uap::core::PlanStatus::failed;
  out.error = "planner threw";
  out.trajectory.states.clear();
  write(dir / "planned_failed", framed(MessageKind::planned_trajectory, dds::to_msg(out)));
  return 0;
}
