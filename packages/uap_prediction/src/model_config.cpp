// Model configuration YAML (yaml-cpp).
#include "uap_prediction/model_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace uap::prediction {

const char* to_string(HeadKind h) {
  switch (h) {
    case HeadKind::deterministic: return "deterministic";
    case HeadKind::sau: return "sau";
    case HeadKind::lau: return "lau";
    case HeadKind::cvae: return "cvae";
  }
  return "?";
}
const char* to_string(Strategy s) {
  switch (s) {
    case Strategy::two_phase: return "two_phase";
    case Strategy::spt: return "spt";
    case Strategy::wta: return "wta";
    case Strategy::elbo: return "elbo";
  }
  return "?";
}

void NetworkConfig::validate() const {
  features.validate();
  auto bad = [](const std::string& w) { throw std::invalid_argument("network config: " + w); };
  if (modes < 1 || modes > 16) bad("modes must be in [1, 16]");
  if (head != HeadKind::lau && head != HeadKind::cvae && modes != 1) bad("modes must be 1 unless head is lau or cvae");
  if (head == HeadKind::cvae && modes < 2) bad("a cvae head needs modes (the latent's values) >= 2");
  if (output_modes < 0 || output_modes > modes) bad("output_modes must be in [0, modes]");
  if (head != HeadKind::cvae && output_modes != 0 && output_modes != modes) bad("output_modes is for a cvae head only");
  if (embedding < 1 || encoder < 1 || dynamics < 1 || social_channels < 1 || social_out < 1 || map_channels < 1 ||
      map_features < 1 || decoder < 1) {
    bad("layer sizes must be >= 1");
  }
  if (features.history_steps < 3) bad("history_steps must be >= 3 (the CV part of the means uses the last two steps)");
  if (features.grid_lon < 5 || features.grid_lat < 3) bad("the social convolutions need a grid of at least 5 x 3");
  if (!(sigma_floor_m > 0.0)) bad("sigma_floor_m must be > 0");
  if (!(leaky_slope >= 0.0 && leaky_slope < 1.0)) bad("leaky_slope must be in [0, 1)");
}

std::uint64_t member_seed(std::uint64_t seed, int member) {
  if (member == 0) return seed;
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(member);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return (z ^ (z >> 31)) & 0x7FFFFFFFFFFFULL;
}

namespace {

struct Ctx {
  std::string file;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(file + ": key '" + key + "': " + what);
  }
};

// A map key as text. A null, list or map key would otherwise end in yaml-cpp's "bad conversion",
// which names neither the file nor the key (found by fuzz_model_config).
std::string key_text(const YAML::Node& key, const std::string& where, const Ctx& c) {
  if (!key.IsScalar()) {
    c.fail(where, "line " + std::to_string(key.Mark().line + 1) + ": a key that is empty, a list or a map (keys are plain names)");
  }
  return key.Scalar();
}

template <class T>
T get(const YAML::Node& n, const std::string& key, const Ctx& c) {
  try {
    return n.as<T>();
  } catch (const YAML::Exception& e) {
    c.fail(key, std::string("bad value (") + e.what() + ")");
  }
}

void read_features(const YAML::Node& n, FeatureConfig& f, const Ctx& c) {
  for (const auto& kv : n) {
    const std::string k = key_text(kv.first, "features", c);
    const std::string key = "features." + k;
    if (k == "history_steps") f.history_steps = get<int>(kv.second, key, c);
    else if (k == "future_steps") f.future_steps = get<int>(kv.second, key, c);
    else if (k == "grid_lon") f.grid_lon = get<int>(kv.second, key, c);
    else if (k == "grid_lat") f.grid_lat = get<int>(kv.second, key, c);
    else if (k == "grid_cell_m") f.grid_cell_m = get<double>(kv.second, key, c);
    else if (k == "map_px") f.map_px = get<int>(kv.second, key, c);
    else if (k == "map_res_m") f.map_res_m = get<double>(kv.second, key, c);
    else if (k == "map_ahead_m") f.map_ahead_m = get<double>(kv.second, key, c);
    else if (k == "position_scale_m") f.position_scale_m = get<double>(kv.second, key, c);
    else if (k == "kinematics") f.kinematics = get<bool>(kv.second, key, c);
    else c.fail(key, "unknown key");
  }
}

void read_sampling(const YAML::Node& n, DatasetConfig& d, const std::string& prefix, const Ctx& c) {
  for (const auto& kv : n) {
    const std::string k = key_text(kv.first, prefix.substr(0, prefix.size() - 1), c);
    const std::string key = prefix + k;
    if (k == "stride_steps") d.stride_steps = get<int>(kv.second, key, c);
    else if (k == "min_history_steps") d.min_history_steps = get<int>(kv.second, key, c);
    else if (k == "min_future_steps") d.min_future_steps = get<int>(kv.second, key, c);
    else if (k == "max_samples") d.max_samples = get<int>(kv.second, key, c);
    else c.fail(key, "unknown key");
  }
}

}  // namespace

ModelConfig parse_model_config(const std::string& yaml, const std::string& file) {
  const Ctx c{file};
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw std::runtime_error(file + ": expected a map at the top level");
  ModelConfig m;
  for (const auto& top : root) {
    const std::string section = key_text(top.first, "(top level)", c);
    const YAML::Node& n = top.second;
    if (section == "name") {
      m.name = get<std::string>(n, "name", c);
      continue;
    }
    if (section == "members" || section == "metrics" || section == "produced_by") continue;  // written by training
    if (!n.IsMap()) c.fail(section, "expected a map");
    for (const auto& kv : n) {
      const std::string k = key_text(kv.first, section, c);
      const std::string key = section + "." + k;
      const YAML::Node& v = kv.second;
      if (section == "network") {
        NetworkConfig& w = m.network;
        if (k == "head") {
          const auto s = get<std::string>(v, key, c);
          if (s == "deterministic") w.head = HeadKind::deterministic;
          else if (s == "sau") w.head = HeadKind::sau;
          else if (s == "lau") w.head = HeadKind::lau;
          else if (s == "cvae") w.head = HeadKind::cvae;
          else c.fail(key, "'" + s + "' is not deterministic, sau, lau or cvae");
        } else if (k == "modes") w.modes = get<int>(v, key, c);
        else if (k == "output_modes") w.output_modes = get<int>(v, key, c);
        else if (k == "embedding") w.embedding = get<int>(v, key, c);
        else if (k == "encoder") w.encoder = get<int>(v, key, c);
        else if (k == "dynamics") w.dynamics = get<int>(v, key, c);
        else if (k == "social_channels") w.social_channels = get<int>(v, key, c);
        else if (k == "social_out") w.social_out = get<int>(v, key, c);
        else if (k == "map_channels") w.map_channels = get<int>(v, key, c);
        else if (k == "map_features") w.map_features = get<int>(v, key, c);
        else if (k == "decoder") w.decoder = get<int>(v, key, c);
        else if (k == "sigma_floor_m") w.sigma_floor_m = get<double>(v, key, c);
        else if (k == "leaky_slope") w.leaky_slope = get<double>(v, key, c);
        else if (k == "features") read_features(v, w.features, c);
        else c.fail(key, "unknown key");
      } else if (section == "data") {
        DataSource& d = m.data;
        if (k == "scenarios") d.scenarios = get<std::string>(v, key, c);
        else if (k == "generator_seed") d.generator_seed = get<std::uint64_t>(v, key, c);
        else if (k == "generator_command") d.generator_command = get<std::string>(v, key, c);
        else if (k == "hold_out_rare") d.hold_out_rare = get<bool>(v, key, c);
        else if (k == "train") read_sampling(v, d.train, key + ".", c);
        else if (k == "validation") read_sampling(v, d.validation, key + ".", c);
        else c.fail(key, "unknown key");
      } else if (section == "training") {
        TrainingConfig& t = m.training;
        if (k == "strategy") {
          const auto s = get<std::string>(v, key, c);
          if (s == "two_phase") t.strategy = Strategy::two_phase;
          else if (s == "spt") t.strategy = Strategy::spt;
          else if (s == "wta") t.strategy = Strategy::wta;
          else if (s == "elbo") t.strategy = Strategy::elbo;
          else c.fail(key, "'" + s + "' is not two_phase, spt, wta or elbo");
        } else if (k == "mse_epochs") t.mse_epochs = get<int>(v, key, c);
        else if (k == "nll_epochs") t.nll_epochs = get<int>(v, key, c);
        else if (k == "batch_size") t.batch_size = get<int>(v, key, c);
        else if (k == "learning_rate") t.learning_rate = get<double>(v, key, c);
        else if (k == "grad_clip_norm") t.grad_clip_norm = get<double>(v, key, c);
        else if (k == "kl_anneal_epochs") t.kl_anneal_epochs = get<int>(v, key, c);
        else if (k == "mutual_information_weight") t.mutual_information_weight = get<double>(v, key, c);
        else if (k == "seed") t.seed = get<std::uint64_t>(v, key, c);
        else c.fail(key, "unknown key");
      } else if (section == "ensemble") {
        if (k == "members") m.ensemble.members = get<int>(v, key, c);
        else if (k == "resample") {
          const auto s = get<std::string>(v, key, c);
          if (s == "bootstrap") m.ensemble.resample = Resample::bootstrap;
          else if (s == "shuffle") m.ensemble.resample = Resample::shuffle;
          else c.fail(key, "'" + s + "' is not bootstrap or shuffle");
        } else c.fail(key, "unknown key");
      } else if (section == "calibration") {
        CalibrationConfig& q = m.calibration;
        if (k == "sigma_scale") q.sigma_scale = get<double>(v, key, c);
        else if (k == "fitted_on") q.fitted_on = get<std::string>(v, key, c);
        else if (k == "validation_inside_1sigma") q.validation_inside_1sigma = get<double>(v, key, c);
        else if (k == "validation_inside_2sigma") q.validation_inside_2sigma = get<double>(v, key, c);
        else if (k == "command") continue;  // recorded
        else c.fail(key, "unknown key");
      } else {
        c.fail(section, "unknown section (name, network, data, training, ensemble, calibration)");
      }
    }
  }
  if (m.name.empty()) c.fail("name", "missing");
  m.data.train.features = m.network.features;
  m.data.validation.features = m.network.features;
  try {
    m.network.validate();
    m.data.train.validate();
    m.data.validation.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
  const TrainingConfig& t = m.training;
  if (t.mse_epochs < 0 || t.nll_epochs < 0 || t.mse_epochs + t.nll_epochs < 1) {
    c.fail("training", "needs mse_epochs, nll_epochs >= 0 and at least one epoch");
  }
  if (t.strategy == Strategy::spt && t.nll_epochs < 1) c.fail("training.nll_epochs", "spt needs >= 1 NLL epoch");
  if (m.network.head == HeadKind::deterministic && t.mse_epochs < 1) {
    c.fail("training.mse_epochs", "a deterministic head trains MSE epochs only; needs >= 1");
  }
  if ((t.strategy == Strategy::elbo) != (m.network.head == HeadKind::cvae)) {
    c.fail("training.strategy", "a cvae head trains with strategy elbo, and elbo is for a cvae head only");
  }
  if (t.strategy == Strategy::elbo && (t.mse_epochs != 0 || t.nll_epochs < 1)) {
    c.fail("training.mse_epochs", "elbo trains nll_epochs (>= 1) epochs of the bound from the start; set mse_epochs: 0");
  }
  if (t.kl_anneal_epochs < 1) c.fail("training.kl_anneal_epochs", "must be >= 1");
  if (!(t.mutual_information_weight >= 0.0) || !std::isfinite(t.mutual_information_weight)) {
    c.fail("training.mutual_information_weight", "must be a finite number >= 0");
  }
  if (t.batch_size < 1) c.fail("training.batch_size", "must be >= 1");
  if (!(t.learning_rate > 0.0)) c.fail("training.learning_rate", "must be > 0");
  if (!(t.grad_clip_norm > 0.0)) c.fail("training.grad_clip_norm", "must be > 0");
  if (m.ensemble.members < 1 || m.ensemble.members > 64) c.fail("ensemble.members", "must be in [1, 64]");
  if (!std::isfinite(m.calibration.sigma_scale) || m.calibration.sigma_scale <= 0.0 || m.calibration.sigma_scale > 10.0) {
    c.fail("calibration.sigma_scale", "must be a finite number in (0, 10]");
  }
  return m;
}

ModelConfig load_model_config(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the model config");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_model_config(ss.str(), file.string());
}

std::string to_yaml(const ModelConfig& m) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << m.name;
  const NetworkConfig& w = m.network;
  const FeatureConfig& f = w.features;
  e << YAML::Key << "network" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "head" << YAML::Value << to_string(w.head) << YAML::Key << "modes" << YAML::Value << w.modes;
  if (w.head == HeadKind::cvae) e << YAML::Key << "output_modes" << YAML::Value << w.output_modes;
  e << YAML::Key << "embedding" << YAML::Value << w.embedding << YAML::Key << "encoder" << YAML::Value << w.encoder;
  e << YAML::Key << "dynamics" << YAML::Value << w.dynamics;
  e << YAML::Key << "social_channels" << YAML::Value << w.social_channels;
  e << YAML::Key << "social_out" << YAML::Value << w.social_out;
  e << YAML::Key << "map_channels" << YAML::Value << w.map_channels;
  e << YAML::Key << "map_features" << YAML::Value << w.map_features;
  e << YAML::Key << "decoder" << YAML::Value << w.decoder;
  e << YAML::Key << "sigma_floor_m" << YAML::Value << w.sigma_floor_m;
  e << YAML::Key << "leaky_slope" << YAML::Value << w.leaky_slope;
  e << YAML::Key << "features" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "history_steps" << YAML::Value << f.history_steps;
  e << YAML::Key << "future_steps" << YAML::Value << f.future_steps;
  e << YAML::Key << "grid_lon" << YAML::Value << f.grid_lon << YAML::Key << "grid_lat" << YAML::Value << f.grid_lat;
  e << YAML::Key << "grid_cell_m" << YAML::Value << f.grid_cell_m;
  e << YAML::Key << "map_px" << YAML::Value << f.map_px << YAML::Key << "map_res_m" << YAML::Value << f.map_res_m;
  e << YAML::Key << "map_ahead_m" << YAML::Value << f.map_ahead_m;
  e << YAML::Key << "position_scale_m" << YAML::Value << f.position_scale_m;
  // Written only when on, so that the model files of the position-only models stay as they were.
  if (f.kinematics) e << YAML::Key << "kinematics" << YAML::Value << true;
  e << YAML::EndMap << YAML::EndMap;
  const DataSource& d = m.data;
  auto sampling = [&e](const char* key, const DatasetConfig& s) {
    e << YAML::Key << key << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "stride_steps" << YAML::Value << s.stride_steps;
    e << YAML::Key << "min_history_steps" << YAML::Value << s.min_history_steps;
    e << YAML::Key << "min_future_steps" << YAML::Value << s.min_future_steps;
    e << YAML::Key << "max_samples" << YAML::Value << s.max_samples << YAML::EndMap;
  };
  e << YAML::Key << "data" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "scenarios" << YAML::Value << d.scenarios;
  e << YAML::Key << "generator_seed" << YAML::Value << d.generator_seed;
  e << YAML::Key << "generator_command" << YAML::Value << d.generator_command;
  e << YAML::Key << "hold_out_rare" << YAML::Value << d.hold_out_rare;
  sampling("train", d.train);
  sampling("validation", d.validation);
  e << YAML::EndMap;
  const TrainingConfig& t = m.training;
  e << YAML::Key << "training" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "strategy" << YAML::Value << to_string(t.strategy);
  e << YAML::Key << "mse_epochs" << YAML::Value << t.mse_epochs << YAML::Key << "nll_epochs" << YAML::Value << t.nll_epochs;
  e << YAML::Key << "batch_size" << YAML::Value << t.batch_size;
  e << YAML::Key << "learning_rate" << YAML::Value << t.learning_rate;
  e << YAML::Key << "grad_clip_norm" << YAML::Value << t.grad_clip_norm;
  if (t.strategy == Strategy::elbo) {
    e << YAML::Key << "kl_anneal_epochs" << YAML::Value << t.kl_anneal_epochs;
    e << YAML::Key << "mutual_information_weight" << YAML::Value << t.mutual_information_weight;
  }
  e << YAML::Key << "seed" << YAML::Value << t.seed << YAML::EndMap;
  e << YAML::Key << "ensemble" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "members" << YAML::Value << m.ensemble.members;
  e << YAML::Key << "resample" << YAML::Value << (m.ensemble.resample == Resample::bootstrap ? "bootstrap" : "shuffle");
  e << YAML::EndMap;
  const CalibrationConfig& q = m.calibration;
  if (q.sigma_scale != 1.0 || !q.fitted_on.empty()) {
    e << YAML::Key << "calibration" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "sigma_scale" << YAML::Value << q.sigma_scale;
    e << YAML::Key << "fitted_on" << YAML::Value << q.fitted_on;
    e << YAML::Key << "validation_inside_1sigma" << YAML::Value << q.validation_inside_1sigma;
    e << YAML::Key << "validation_inside_2sigma" << YAML::Value << q.validation_inside_2sigma << YAML::EndMap;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace uap::prediction
