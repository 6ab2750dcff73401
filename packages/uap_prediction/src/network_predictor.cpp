// Ensemble loading and the NetworkPredictor.
#include "uap_prediction/network_predictor.hpp"

#include "packed_ensemble.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace uap::prediction {

namespace fs = std::filesystem;

Ensemble::Ensemble(ModelConfig config, std::vector<PredictionNetwork> members)
    : config_(std::move(config)), members_(std::move(members)) {
  if (members_.empty()) throw std::invalid_argument("Ensemble: needs at least one member");
  // The packed fast path covers the network's heads; a cvae runs member by member (it decodes
  // every latent value and keeps the likeliest, which the packed decoder does not).
  if (config_.network.head != HeadKind::cvae) packed_ = std::make_shared<const PackedEnsemble>(members_);
}

std::shared_ptr<const Ensemble> Ensemble::load(const fs::path& dir, int max_members) {
  const fs::path file = dir / kModelFile;
  std::ifstream in(file);
  if (!in) throw ModelError(file.string() + ": model file not found (a model folder holds model.yaml and member_*/weights.pt)");
  std::stringstream ss;
  ss << in.rdbuf();
  ModelConfig config;
  std::vector<std::string> names;
  try {
    config = parse_model_config(ss.str(), file.string());
    const YAML::Node root = YAML::Load(ss.str());
    const YAML::Node list = root["members"];
    if (!list || !list.IsSequence() || list.size() == 0) throw ModelError(file.string() + ": no 'members' list");
    for (const auto& n : list) names.push_back(n.as<std::string>());
  } catch (const ModelError&) {
    throw;
  } catch (const std::exception& e) {
    throw ModelError(e.what());
  }
  if (max_members > 0 && static_cast<std::size_t>(max_members) < names.size()) names.resize(static_cast<std::size_t>(max_members));
  use_single_torch_thread();  // fastest here (TOOLCHAIN §3)
  std::vector<PredictionNetwork> members;
  for (const std::string& n : names) {
    if (n.find("..") != std::string::npos || n.empty() || n.front() == '/') {
      throw ModelError(file.string() + ": member '" + n + "' must be a folder inside the model folder");
    }
    members.push_back(PredictionNetwork::load(dir / n / "weights.pt", config.network));
  }
  return std::make_shared<const Ensemble>(std::move(config), std::move(members));
}

std::vector<RawPrediction> Ensemble::predict(const std::vector<AgentFeatures>& agents) const {
  return packed_ ? packed_->predict(agents) : predict_ensemble(members_, agents);
}

std::vector<RawPrediction> Ensemble::predict_reference(const std::vector<AgentFeatures>& agents) const {
  return predict_ensemble(members_, agents);
}

bool within_reach(const core::ObservedObstacle& o, const PredictionReach& reach, double horizon_s) {
  for (auto it = o.history.rbegin(); it != o.history.rend(); ++it) {
    if (!it->observed) continue;
    const core::State& s = it->state;
    const double travel = std::abs(s.v) * horizon_s + 0.5 * reach.obstacle_accel_mps2 * horizon_s * horizon_s;
    const double r = reach.radius_m + std::hypot(o.length_m, o.width_m) / 2.0 + travel;
    return std::hypot(s.x - reach.ego_position.x(), s.y - reach.ego_position.y()) <= r;
  }
  return false;
}

NetworkPredictor::NetworkPredictor(std::shared_ptr<const Ensemble> model, MapSegments map, std::string name)
    : model_(std::move(model)), map_(std::move(map)), name_(std::move(name)) {
  if (!model_) throw std::invalid_argument("NetworkPredictor: no model");
}

core::PredictionSet NetworkPredictor::predict(const std::vector<core::ObservedObstacle>& observed, double t0_s,
                                              int horizon_steps, double dt_s) {
  if (horizon_steps < 1 || !std::isfinite(t0_s)) {
    throw std::invalid_argument("NetworkPredictor: need horizon_steps >= 1 and a finite t0");
  }
  if (std::abs(dt_s - kFeatureStepS) > 1e-9) {
    throw std::invalid_argument("NetworkPredictor: the network predicts at dt = 0.1 s, asked for dt = " + std::to_string(dt_s));
  }
  const ModelConfig& cfg = model_->config();
  const FeatureConfig& fc = cfg.network.features;
  core::PredictionSet set;
  set.t0_s = t0_s;
  set.dt_s = dt_s;
  std::vector<AgentFeatures> agents;
  std::vector<std::size_t> which;
  std::vector<const core::ObservedSample*> latest;
  for (std::size_t i = 0; i < observed.size(); ++i) {
    const core::ObservedSample* last = nullptr;
    for (auto it = observed[i].history.rbegin(); it != observed[i].history.rend(); ++it) {
      if (it->observed) {
        last = &*it;
        break;
      }
    }
    if (last == nullptr) continue;
    // The obstacle's prediction spans the horizon plus the age of its latest observation.
    if (reach_ && !within_reach(observed[i], *reach_, horizon_steps * dt_s + std::max(0.0, t0_s - last->state.t_s))) continue;
    agents.push_back(encode_agent(observed, i, map_, fc));
    which.push_back(i);
    latest.push_back(last);
  }
  if (agents.empty()) return set;
  const std::vector<RawPrediction> raw = model_->predict(agents);
  const int M = model_->members(), K = cfg.network.predicted_modes(), T = fc.future_steps;
  const bool deterministic = cfg.network.head == HeadKind::deterministic;
  const core::Mat2 det_cov = core::default_deterministic_covariance();
  const double sigma_scale = cfg.calibration.sigma_scale;  // post-hoc calibration (model.yaml)
  for (std::size_t a = 0; a < agents.size(); ++a) {
    const core::ObservedObstacle& o = observed[which[a]];
    const core::State& now = latest[a]->state;
    const AgentFrame& frame = agents[a].frame;
    core::ObstaclePrediction p(o.id, o.type, o.length_m, o.width_m, M, K, horizon_steps);
    p.set_initial_heading(now.yaw);
    p.set_initial_speed(std::abs(now.v));
    const int lag = std::max(0, static_cast<int>(std::lround((t0_s - now.t_s) / dt_s)));
    const auto ai = static_cast<int>(a);
    for (int m = 0; m < M; ++m) {
      const RawPrediction& r = raw[static_cast<std::size_t>(m)];
      double wsum = 0.0;
      for (int k = 0; k < K; ++k) wsum += r.weights[static_cast<std::size_t>(ai * K + k)];
      for (int k = 0; k < K; ++k) {
        p.set_weight(m, k, r.weights[static_cast<std::size_t>(ai * K + k)] / wsum);
        core::Vec2 last_mu = core::Vec2::Zero(), vel = core::Vec2::Zero();
        core::Mat2 last_cov = det_cov;
        for (int t = 0; t < horizon_steps; ++t) {
          const int j = t + lag;  // network step (0 = one dt after the latest observation)
          core::Gaussian2& g = p.at(m, k, t);
          if (j < T) {
            const float* q = r.at(ai, k, j);
            const core::Vec2 mu(q[0], q[1]);
            core::Mat2 cov = det_cov;
            if (!deterministic) {
              const double sx = sigma_scale * q[2], sy = sigma_scale * q[3], rho = q[4];
              core::Mat2 local;
              local << sx * sx, rho * sx * sy, rho * sx * sy, sy * sy;
              cov = frame.cov_to_world(local);
              cov(0, 1) = cov(1, 0) = 0.5 * (cov(0, 1) + cov(1, 0));
            }
            g.mean = frame.to_world(mu);
            g.cov = cov;
            if (j >= 1) {
              const float* q0 = r.at(ai, k, j - 1);
              vel = frame.rotation() * core::Vec2(q[0] - q0[0], q[1] - q0[1]);
            } else {
              vel = frame.rotation() * mu;
            }
          } else {
            g.mean = last_mu + vel;
            g.cov = last_cov;
          }
          last_mu = g.mean;
          last_cov = g.cov;
        }
      }
    }
    set.obstacles.push_back(std::move(p));
  }
  return set;
}

}  // namespace uap::prediction
