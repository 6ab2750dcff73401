// Inference time of the NetworkPredictor: the K = 4, M = 5 ensemble (the first 5 members of the
// shipped models/sau_lau_eu; random weights of its sizes when the models are absent — the cost
// depends on the weights by up to 3x, so the shipped ones are the figure) for 20 obstacles in one
// step, one LibTorch thread. Target: < 20 ms on one core.
#include "../test/scene.hpp"
#include "uap_prediction/network_predictor.hpp"

#include <benchmark/benchmark.h>

#include <string>

namespace {

using namespace uap::prediction;

void BM_EnsemblePredict(benchmark::State& state) {
  use_single_torch_thread();
  const int members = static_cast<int>(state.range(0));
  const int obstacles = static_cast<int>(state.range(1));
  std::shared_ptr<const Ensemble> model;
  std::string weights = "shipped";
  try {
    model = Ensemble::load(UAP_PREDICTION_CONFIG_DIR "/../models/sau_lau_eu", members);
  } catch (const ModelError&) {
    ModelConfig c = load_model_config(UAP_PREDICTION_CONFIG_DIR "/models/sau_lau.yaml");
    std::vector<PredictionNetwork> nets;
    for (int i = 0; i < members; ++i) nets.emplace_back(c.network, 100 + i);
    model = std::make_shared<const Ensemble>(c, std::move(nets));
    weights = "random";
  }
  const ModelConfig& m = model->config();
  const auto scene = test::straight_road(obstacles, 60);
  NetworkPredictor p(model, MapSegments::from_scenario(scene));
  const auto observed = observe_recorded(scene, 40, m.network.features.history_steps);
  for (auto _ : state) {
    auto set = p.predict(observed, 4.0, m.network.features.future_steps, 0.1);
    benchmark::DoNotOptimize(set);
  }
  state.SetLabel(weights + " M=" + std::to_string(members) + " K=" + std::to_string(m.network.modes) + " obstacles=" +
                 std::to_string(obstacles));
}
BENCHMARK(BM_EnsemblePredict)->Args({5, 20})->Args({1, 20})->Args({5, 1})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
