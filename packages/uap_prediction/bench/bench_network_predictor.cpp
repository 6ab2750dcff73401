// Inference time of the NetworkPredictor: the K = 4, M = 5 ensemble (the first 5 members of the
// shipped models/sau_lau_eu; random weights of its sizes when the models are absent — the cost
// depends on the weights by up to 3x, so the shipped ones are the figure) for 20 obstacles in one
// step, one LibTorch thread. Target: <= 5 ms on one core (issue 22). Counters: GFLOP/s of the
// network's arithmetic (flops.hpp) and its ratio to the core's peak (the roofline ratio).
//   BM_EnsemblePredict          NetworkPredictor::predict (features + network + world frame)
//   BM_EnsembleNetwork/fast     Ensemble::predict on prepared features (the batched path)
//   BM_EnsembleNetwork/reference Ensemble::predict_reference (the unoptimised path, same run)
//   BM_EnsemblePredictWithinReach  as BM_EnsemblePredict with the reach filter of an ego at the
//                               first car (10 m/s, 3 s, a 5 m risk cut-off)
#include "../test/scene.hpp"
#include "uap_prediction/flops.hpp"
#include "uap_prediction/network_predictor.hpp"

#include <benchmark/benchmark.h>

#include <string>

namespace {

using namespace uap::prediction;

std::shared_ptr<const Ensemble> model_of(int members, std::string& weights) {
  weights = "shipped";
  try {
    return Ensemble::load(UAP_PREDICTION_CONFIG_DIR "/../models/sau_lau_eu", members);
  } catch (const ModelError&) {
    ModelConfig c = load_model_config(UAP_PREDICTION_CONFIG_DIR "/models/sau_lau.yaml");
    std::vector<PredictionNetwork> nets;
    for (int i = 0; i < members; ++i) nets.emplace_back(c.network, 100 + i);
    weights = "random";
    return std::make_shared<const Ensemble>(c, std::move(nets));
  }
}

/// The FLOPs of one pass over `agents` as counters: GFLOP/s and the roofline ratio.
void set_flop_counters(benchmark::State& state, const Ensemble& model, const std::vector<AgentFeatures>& agents) {
  std::vector<int> neighbours;
  for (const auto& a : agents) neighbours.push_back(static_cast<int>(a.neighbour_cells.size()));
  const double flops = ensemble_flops(model.config().network, model.members(), neighbours).total();
  state.counters["MFLOP"] = flops * 1e-6;
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["roofline"] = benchmark::Counter(flops / kCorePeakFlops, benchmark::Counter::kIsIterationInvariantRate);
}

std::vector<AgentFeatures> features_of(const std::vector<uap::core::ObservedObstacle>& observed, const MapSegments& map,
                                       const FeatureConfig& f) {
  std::vector<AgentFeatures> agents;
  for (std::size_t i = 0; i < observed.size(); ++i) agents.push_back(encode_agent(observed, i, map, f));
  return agents;
}

void run_predictor(benchmark::State& state, bool within_reach) {
  use_single_torch_thread();
  const int members = static_cast<int>(state.range(0));
  const int obstacles = static_cast<int>(state.range(1));
  std::string weights;
  const auto model = model_of(members, weights);
  const ModelConfig& m = model->config();
  const auto scene = uap::prediction::test::straight_road(obstacles, 60);
  const MapSegments map = MapSegments::from_scenario(scene);
  NetworkPredictor p(model, map);
  const auto observed = observe_recorded(scene, 40, m.network.features.history_steps);
  std::size_t predicted = observed.size();
  if (within_reach) {
    PredictionReach reach;
    const auto& ego = observed.front().history.back().state;
    reach.ego_position = uap::core::Vec2(ego.x, ego.y);
    reach.radius_m = 10.0 * 3.0 + 0.5 * 3.0 * 9.0 + 2.5 + 5.0;  // v T + a T^2 / 2 + ego half-diagonal + cut-off
    p.set_reach(reach);
    predicted = p.predict(observed, 4.0, m.network.features.future_steps, 0.1).obstacles.size();
  }
  for (auto _ : state) {
    auto set = p.predict(observed, 4.0, m.network.features.future_steps, 0.1);
    benchmark::DoNotOptimize(set);
  }
  if (!within_reach) set_flop_counters(state, *model, features_of(observed, map, m.network.features));
  state.SetLabel(weights + " M=" + std::to_string(members) + " K=" + std::to_string(m.network.modes) +
                 " obstacles=" + std::to_string(obstacles) + " predicted=" + std::to_string(predicted));
}

void BM_EnsemblePredict(benchmark::State& state) { run_predictor(state, false); }
BENCHMARK(BM_EnsemblePredict)->Args({5, 20})->Args({1, 20})->Args({5, 1})->Unit(benchmark::kMillisecond);

void BM_EnsemblePredictWithinReach(benchmark::State& state) { run_predictor(state, true); }
BENCHMARK(BM_EnsemblePredictWithinReach)->Args({5, 20})->Unit(benchmark::kMillisecond);

void BM_EnsembleNetwork(benchmark::State& state) {
  use_single_torch_thread();
  const bool reference = state.range(0) != 0;
  std::string weights;
  const auto model = model_of(5, weights);
  const auto scene = uap::prediction::test::straight_road(20, 60);
  const auto observed = observe_recorded(scene, 40, model->config().network.features.history_steps);
  const auto agents = features_of(observed, MapSegments::from_scenario(scene), model->config().network.features);
  for (auto _ : state) {
    auto r = reference ? model->predict_reference(agents) : model->predict(agents);
    benchmark::DoNotOptimize(r);
  }
  set_flop_counters(state, *model, agents);
  state.SetLabel(std::string(reference ? "reference " : "fast ") + weights + " M=5 K=4 obstacles=20");
}
BENCHMARK(BM_EnsembleNetwork)->ArgName("reference")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
