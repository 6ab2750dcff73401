// Middleware overhead of one closed-loop cycle: three hops (observation -> prediction node,
// observation + prediction -> planner node, trajectory -> simulator) between three processes over
// the localhost profile (shared memory), with the real message types and conversions and no
// compute (the relays answer with prepared messages). Reported: mean (Google Benchmark's time)
// and the median / p99 of the per-cycle round trip as counters.
//
//   bench_dds [--benchmark_filter=...]      UAP_DDS_DOMAIN picks the domain (default 118);
//   UAP_DDS_BENCH_CYCLES sets the cycles per case (default 2000).
#include "src/node_common.hpp"
#include "uap_dds/launch.hpp"

#include <benchmark/benchmark.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

extern char** environ;

namespace {

using namespace uap;
using namespace uap::dds;

int bench_domain() {
  const char* v = std::getenv("UAP_DDS_DOMAIN");
  return v != nullptr && *v != '\0' ? parse_domain_id(v, "UAP_DDS_DOMAIN") : 118;
}

CycleInput observation(int obstacles) {
  CycleInput in;
  in.ego.v = 10.0;
  for (int i = 0; i < obstacles; ++i) {
    core::ObservedObstacle o;
    o.id = i;
    o.type = core::ObstacleType::car;
    o.length_m = 4.5;
    o.width_m = 1.8;
    for (int k = 0; k < 30; ++k) o.history.push_back({k, true, core::State{0.1 * k, 1.0 * k, 0.5 * i, 0.0, 10.0, 0.0, 0.0}});
    in.obstacles.push_back(o);
  }
  return in;
}

core::PredictionSet prediction(int obstacles, int members, int modes) {
  core::PredictionSet p;
  for (int i = 0; i < obstacles; ++i) {
    core::ObstaclePrediction o(i, core::ObstacleType::car, 4.5, 1.8, members, modes, 30);
    for (int m = 0; m < members; ++m) {
      for (int k = 0; k < modes; ++k) o.set_weight(m, k, 1.0 / modes);
    }
    p.obstacles.push_back(o);
  }
  return p;
}

// Child process: one relay, until the simulator's final observation or 60 s of silence.
int relay(const std::string& role, int domain, int obstacles, int members, int modes) {
  NodeOptions o;
  o.timeouts.idle_s = 60.0;
  if (role == "prediction") {
    Session s(domain, 1, "bench_prediction");
    detail::PredictionWriter pred(s, kPredictionTopic);
    if (pred.wait_matched(1, 30.0) != WaitResult::received) return 1;
    detail::ObservationReader obs(s, kObservationTopic);
    const core::PredictionSet p = prediction(obstacles, members, modes);
    for (int last = -1;;) {
      uap_msgs::Observation m;
      bool finished = false;
      if (detail::next_observation(obs, o, "bench_prediction", last, m, finished) >= 0) return finished ? 0 : 1;
      const CycleInput in = from_msg(m);
      uap_msgs::PredictionSet out = to_msg(p, in.cycle, in.step);
      pred.write(out);
      last = in.cycle;
    }
  }
  Session s(domain, 2, "bench_planner");
  detail::PredictionReader preds(s, kPredictionTopic);
  detail::TrajectoryWriter traj(s, kTrajectoryTopic);
  if (traj.wait_matched(1, 30.0) != WaitResult::received) return 1;
  detail::ObservationReader obs(s, kObservationTopic);
  CycleOutput answer;
  answer.trajectory.states.resize(31);
  for (int last = -1;;) {
    uap_msgs::Observation m;
    bool finished = false;
    if (detail::next_observation(obs, o, "bench_planner", last, m, finished) >= 0) return finished ? 0 : 1;
    const CycleInput in = from_msg(m);
    uap_msgs::PredictionSet pm;
    if (preds.wait([&](const uap_msgs::PredictionSet& x) { return x.cycle() == in.cycle; }, 10.0, pm) != WaitResult::received) return 1;
    const core::PredictionSet p = from_msg(pm);
    benchmark::DoNotOptimize(p.obstacles.size());
    answer.cycle = in.cycle;
    uap_msgs::PlannedTrajectory out = to_msg(answer);
    traj.write(out);
    last = in.cycle;
  }
}

pid_t spawn_relay(const std::string& role, int domain, int obstacles, int members, int modes) {
  std::vector<std::string> args = {"/proc/self/exe", "--uap-relay", role, std::to_string(domain), std::to_string(obstacles),
                                   std::to_string(members), std::to_string(modes)};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

void BM_ClosedLoopCycle(benchmark::State& state) {
  const int obstacles = static_cast<int>(state.range(0));
  const int members = static_cast<int>(state.range(1));
  const int modes = static_cast<int>(state.range(2));
  const int domain = bench_domain();
  const pid_t a = spawn_relay("prediction", domain, obstacles, members, modes);
  const pid_t b = spawn_relay("planner", domain, obstacles, members, modes);
  if (a < 0 || b < 0) {
    state.SkipWithError("cannot start the relay processes");
    return;
  }
  std::vector<double> ms;
  {
    Session s(domain, 0, "bench_sim");
    detail::TrajectoryReader traj(s, kTrajectoryTopic);
    detail::ObservationWriter obs(s, kObservationTopic);
    if (obs.wait_matched(2, 30.0) != WaitResult::received || traj.wait_matched(1, 30.0) != WaitResult::received) {
      state.SkipWithError("the relays did not match within 30 s");
      ::kill(a, SIGKILL);
      ::kill(b, SIGKILL);
      return;
    }
    CycleInput in = observation(obstacles);
    int cycle = 0;
    for (auto _ : state) {
      const auto t0 = std::chrono::steady_clock::now();
      in.cycle = cycle;
      uap_msgs::Observation m = to_msg(in);
      obs.write(m);
      uap_msgs::PlannedTrajectory reply;
      if (traj.wait([&](const uap_msgs::PlannedTrajectory& x) { return x.cycle() == cycle; }, 10.0, reply) != WaitResult::received) {
        state.SkipWithError("no trajectory within 10 s");
        break;
      }
      const CycleOutput out = from_msg(reply);
      benchmark::DoNotOptimize(out.trajectory.states.size());
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      ++cycle;
    }
    uap_msgs::Observation fin;
    fin.finished(true);
    obs.write(fin);
    obs.flush(2.0);
  }
  int st = 0;
  ::waitpid(a, &st, 0);
  ::waitpid(b, &st, 0);
  if (!ms.empty()) {
    std::sort(ms.begin(), ms.end());
    state.counters["median_ms"] = ms[ms.size() / 2];
    state.counters["p99_ms"] = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
    state.counters["obs_kB"] = 0.0;
  }
  {
    CycleInput in = observation(obstacles);
    uap_msgs::Observation m = to_msg(in);
    uap_msgs::ObservationPubSubType t1;
    uap_msgs::PredictionSet pm = to_msg(prediction(obstacles, members, modes), 0, 0);
    uap_msgs::PredictionSetPubSubType t2;
    state.counters["obs_kB"] = t1.getSerializedSizeProvider(&m)() / 1024.0;
    state.counters["pred_kB"] = t2.getSerializedSizeProvider(&pm)() / 1024.0;
  }
}

int cycles() {
  const char* v = std::getenv("UAP_DDS_BENCH_CYCLES");
  return v != nullptr && *v != '\0' ? std::max(1, std::atoi(v)) : 2000;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 7 && std::strcmp(argv[1], "--uap-relay") == 0) {
    try {
      return relay(argv[2], std::atoi(argv[3]), std::atoi(argv[4]), std::atoi(argv[5]), std::atoi(argv[6]));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_dds relay: %s\n", e.what());
      return 1;
    }
  }
  // 10 obstacles: CV (1 member x 1 mode) and an ensemble (5 members x 3 modes); 30 obstacles CV.
  for (const auto& args : std::vector<std::vector<int64_t>>{{10, 1, 1}, {10, 5, 3}, {30, 1, 1}}) {
    benchmark::RegisterBenchmark("BM_ClosedLoopCycle", BM_ClosedLoopCycle)
        ->Args(args)
        ->ArgNames({"obstacles", "members", "modes"})
        ->Iterations(cycles())
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  (void)clean_shared_memory();
  return 0;
}
