// Dataset building, the binary cache and the generator's split.
#include "uap_prediction/dataset.hpp"

#include "uap_core/atomic_file.hpp"
#include "uap_scenario/io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace uap::prediction {

namespace fs = std::filesystem;

std::string DatasetConfig::fingerprint() const {
  std::ostringstream os;
  os << features.fingerprint() << " stride" << stride_steps << " minh" << min_history_steps << " minf"
     << min_future_steps << " max" << max_samples;
  return os.str();
}

void DatasetConfig::validate() const {
  features.validate();
  if (stride_steps < 1) throw std::invalid_argument("dataset config: stride_steps must be >= 1");
  if (min_history_steps < 1 || min_history_steps > features.history_steps) {
    throw std::invalid_argument("dataset config: min_history_steps must be in [1, history_steps]");
  }
  if (min_future_steps < 1 || min_future_steps > features.future_steps) {
    throw std::invalid_argument("dataset config: min_future_steps must be in [1, future_steps]");
  }
  if (max_samples < 0) throw std::invalid_argument("dataset config: max_samples must be >= 0");
}

void Dataset::add(const AgentFeatures& f, const std::vector<float>& future_xy, const std::vector<float>& mask,
                  int scenario_index, int obstacle, int time_step) {
  history.insert(history.end(), f.history.begin(), f.history.end());
  future.insert(future.end(), future_xy.begin(), future_xy.end());
  future_mask.insert(future_mask.end(), mask.begin(), mask.end());
  for (const float v : f.map) map.push_back(static_cast<std::uint8_t>(std::lround(v * 254.0F)));
  nb_cell.insert(nb_cell.end(), f.neighbour_cells.begin(), f.neighbour_cells.end());
  nb_history.insert(nb_history.end(), f.neighbour_histories.begin(), f.neighbour_histories.end());
  nb_offset.push_back(static_cast<std::int32_t>(nb_cell.size()));
  scenario.push_back(scenario_index);
  obstacle_id.push_back(obstacle);
  step.push_back(time_step);
}

Dataset Dataset::subset(const std::vector<std::size_t>& index) const {
  Dataset d;
  d.features = features;
  const auto h3 = static_cast<std::size_t>(features.history_steps) * static_cast<std::size_t>(features.history_channels());
  const auto t = static_cast<std::size_t>(features.future_steps);
  const auto p2 = static_cast<std::size_t>(features.map_px) * static_cast<std::size_t>(features.map_px);
  for (const std::size_t i : index) {
    if (i >= size()) throw std::out_of_range("Dataset::subset: index out of range");
    d.history.insert(d.history.end(), history.begin() + static_cast<std::ptrdiff_t>(i * h3),
                     history.begin() + static_cast<std::ptrdiff_t>((i + 1) * h3));
    d.future.insert(d.future.end(), future.begin() + static_cast<std::ptrdiff_t>(i * t * 2),
                    future.begin() + static_cast<std::ptrdiff_t>((i + 1) * t * 2));
    d.future_mask.insert(d.future_mask.end(), future_mask.begin() + static_cast<std::ptrdiff_t>(i * t),
                         future_mask.begin() + static_cast<std::ptrdiff_t>((i + 1) * t));
    d.map.insert(d.map.end(), map.begin() + static_cast<std::ptrdiff_t>(i * p2),
                 map.begin() + static_cast<std::ptrdiff_t>((i + 1) * p2));
    const auto b = static_cast<std::size_t>(nb_offset[i]), e = static_cast<std::size_t>(nb_offset[i + 1]);
    d.nb_cell.insert(d.nb_cell.end(), nb_cell.begin() + static_cast<std::ptrdiff_t>(b),
                     nb_cell.begin() + static_cast<std::ptrdiff_t>(e));
    d.nb_history.insert(d.nb_history.end(), nb_history.begin() + static_cast<std::ptrdiff_t>(b * h3),
                        nb_history.begin() + static_cast<std::ptrdiff_t>(e * h3));
    d.nb_offset.push_back(static_cast<std::int32_t>(d.nb_cell.size()));
    d.scenario.push_back(scenario[i]);
    d.obstacle_id.push_back(obstacle_id[i]);
    d.step.push_back(step[i]);
  }
  return d;
}

void add_scenario_samples(const scenario::Scenario& s, int scenario_index, const DatasetConfig& cfg,
                          const HeldOut& held_out, Dataset& out) {
  const FeatureConfig& fc = cfg.features;
  out.features = fc;
  const MapSegments map = MapSegments::from_scenario(s);
  int last = 0;
  for (const auto& ob : s.obstacles) {
    if (ob.role == scenario::ObstacleRole::dynamic_obstacle) last = std::max(last, ob.last_step());
  }
  const int t_steps = fc.future_steps;
  std::vector<float> fut(static_cast<std::size_t>(t_steps) * 2), mask(static_cast<std::size_t>(t_steps));
  for (int step = cfg.min_history_steps - 1; step < last; step += cfg.stride_steps) {
    const std::vector<core::ObservedObstacle> obs = observe_recorded(s, step, fc.history_steps);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const core::ObservedObstacle& o = obs[i];
      if (held_out.count(o.id) != 0) continue;
      const auto observed = std::count_if(o.history.begin(), o.history.end(),
                                          [](const core::ObservedSample& x) { return x.observed; });
      if (observed < cfg.min_history_steps) continue;
      const scenario::Obstacle* ob = nullptr;
      for (const auto& x : s.obstacles) {
        if (x.id == o.id) {
          ob = &x;
          break;
        }
      }
      if (ob == nullptr) continue;
      const auto& now = o.history.back().state;
      AgentFrame frame;
      frame.origin = core::Vec2(now.x, now.y);
      frame.yaw = now.yaw;
      int valid = 0;
      for (int k = 0; k < t_steps; ++k) {
        const auto st = ob->state_at(step + k + 1);
        const auto uk = static_cast<std::size_t>(k);
        if (st) {
          const core::Vec2 p = frame.to_local(st->position);
          fut[2 * uk] = static_cast<float>(p.x());
          fut[2 * uk + 1] = static_cast<float>(p.y());
          mask[uk] = 1.0F;
          ++valid;
        } else {
          fut[2 * uk] = fut[2 * uk + 1] = 0.0F;
          mask[uk] = 0.0F;
        }
      }
      if (valid < cfg.min_future_steps) continue;
      out.add(encode_agent(obs, i, map, fc), fut, mask, scenario_index, o.id, step);
    }
  }
}

HeldOut ScenarioSplit::rare_of(const fs::path& file) const {
  const std::string name = file.filename().string();
  for (const auto& [n, ids] : rare) {
    if (n == name) return ids;
  }
  return {};
}

ScenarioSplit read_split(const fs::path& dir) {
  const fs::path file = dir / "split.json";
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open (a folder made by `uap generate` has one)");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": not valid JSON: " + e.what());
  }
  ScenarioSplit s;
  auto list = [&](const char* key, std::vector<fs::path>& out) {
    if (!j.contains(key) || !j[key].is_array()) throw std::runtime_error(file.string() + ": no '" + key + "' list");
    for (const auto& v : j[key]) out.push_back(dir / v.get<std::string>());
  };
  list("train", s.train);
  list("validation", s.validation);
  list("test", s.test);
  std::ifstream man(dir / "manifest.csv");
  std::string line;
  if (man && std::getline(man, line)) {  // header: file,kind,seed,split,attempts,rare_behaviours
    while (std::getline(man, line)) {
      std::vector<std::string> cols;
      std::stringstream ss(line);
      std::string c;
      while (std::getline(ss, c, ',')) cols.push_back(c);
      if (cols.size() < 6 || cols[5].empty()) continue;
      HeldOut ids;
      std::stringstream rs(cols[5]);
      std::string item;
      while (std::getline(rs, item, ';')) {
        try {
          ids.insert(std::stoi(item.substr(0, item.find(':'))));
        } catch (const std::exception&) {
          throw std::runtime_error((dir / "manifest.csv").string() + ": bad rare behaviour entry '" + item + "'");
        }
      }
      s.rare.emplace_back(cols[0], std::move(ids));
    }
  }
  return s;
}

std::vector<fs::path> resolve_scenarios(const std::string& spec) {
  std::error_code ec;
  const auto colon = spec.rfind(':');
  if (colon != std::string::npos && colon > 0 && !fs::exists(spec, ec)) {
    const std::string part = spec.substr(colon + 1);
    const ScenarioSplit s = read_split(spec.substr(0, colon));
    if (part == "train") return s.train;
    if (part == "validation" || part == "val") return s.validation;
    if (part == "test") return s.test;
    throw std::runtime_error(spec + ": unknown split '" + part + "' (train, validation, test)");
  }
  std::vector<fs::path> out;
  if (fs::is_directory(spec, ec)) {
    for (const auto& e : fs::directory_iterator(spec)) {
      const std::string n = e.path().filename().string();
      if (e.path().extension() == ".xml" && n.find(".solution.") == std::string::npos) out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    if (out.empty()) throw std::runtime_error(spec + ": no scenario (*.xml) files in this folder");
    return out;
  }
  if (fs::is_regular_file(spec, ec)) {
    if (fs::path(spec).extension() == ".xml") return {fs::path(spec)};
    std::ifstream in(spec);
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty() && line[0] != '#') out.push_back(line);
    }
    if (out.empty()) throw std::runtime_error(spec + ": the list names no scenario file");
    return out;
  }
  throw std::runtime_error(spec + ": no such folder, file or DIR:split");
}

Dataset build_dataset(const std::vector<fs::path>& files, const DatasetConfig& config, const ScenarioSplit* split,
                      bool hold_out_rare, const ProgressFn& progress) {
  config.validate();
  Dataset d;
  d.features = config.features;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const scenario::Scenario s = scenario::read_scenario(files[i]);
    const HeldOut held = (hold_out_rare && split != nullptr) ? split->rare_of(files[i]) : HeldOut{};
    add_scenario_samples(s, static_cast<int>(i), config, held, d);
    if (progress) progress(i + 1, files.size());
  }
  if (config.max_samples > 0 && d.size() > static_cast<std::size_t>(config.max_samples)) {
    std::vector<std::size_t> keep;
    const double step = static_cast<double>(d.size()) / config.max_samples;
    for (int k = 0; k < config.max_samples; ++k) keep.push_back(static_cast<std::size_t>(k * step));
    d = d.subset(keep);
  }
  return d;
}

namespace {

constexpr char kMagic[8] = {'U', 'A', 'P', 'D', 'S', 'E', 'T', '1'};

template <class T>
void put_vec(std::string& out, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

struct Reader {
  const std::string& buf;
  std::size_t pos = 0;
  const fs::path& file;
  template <class T>
  std::vector<T> vec() {
    std::uint64_t n = 0;
    raw(&n, sizeof n);
    if (n > (buf.size() - pos) / sizeof(T)) throw std::runtime_error(file.string() + ": truncated dataset cache");
    std::vector<T> v(n);
    raw(v.data(), n * sizeof(T));
    return v;
  }
  void raw(void* dst, std::size_t n) {
    if (buf.size() - pos < n) throw std::runtime_error(file.string() + ": truncated dataset cache");
    std::memcpy(dst, buf.data() + pos, n);
    pos += n;
  }
};

}  // namespace

void save_dataset(const Dataset& d, const fs::path& file) {
  std::string out(kMagic, sizeof kMagic);
  const std::string fp = d.features.fingerprint();
  put_vec(out, std::vector<char>(fp.begin(), fp.end()));
  put_vec(out, d.history);
  put_vec(out, d.future);
  put_vec(out, d.future_mask);
  put_vec(out, d.map);
  put_vec(out, d.nb_offset);
  put_vec(out, d.nb_cell);
  put_vec(out, d.nb_history);
  put_vec(out, d.scenario);
  put_vec(out, d.obstacle_id);
  put_vec(out, d.step);
  core::write_file_atomically(file, out);
}

Dataset load_dataset(const fs::path& file, const FeatureConfig& expected) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the dataset cache");
  const std::string buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (buf.size() < sizeof kMagic || std::memcmp(buf.data(), kMagic, sizeof kMagic) != 0) {
    throw std::runtime_error(file.string() + ": not a UAP dataset cache (bad magic)");
  }
  Reader r{buf, sizeof kMagic, file};
  const auto fp = r.vec<char>();
  if (std::string(fp.begin(), fp.end()) != expected.fingerprint()) {
    throw std::runtime_error(file.string() + ": built with other feature sizes (" + std::string(fp.begin(), fp.end()) +
                             ", expected " + expected.fingerprint() + ")");
  }
  Dataset d;
  d.features = expected;
  d.history = r.vec<float>();
  d.future = r.vec<float>();
  d.future_mask = r.vec<float>();
  d.map = r.vec<std::uint8_t>();
  d.nb_offset = r.vec<std::int32_t>();
  d.nb_cell = r.vec<std::int32_t>();
  d.nb_history = r.vec<float>();
  d.scenario = r.vec<std::int32_t>();
  d.obstacle_id = r.vec<std::int32_t>();
  d.step = r.vec<std::int32_t>();
  const std::size_t n = d.step.size();
  const auto h3 = static_cast<std::size_t>(expected.history_steps) * static_cast<std::size_t>(expected.history_channels());
  const auto t = static_cast<std::size_t>(expected.future_steps);
  const auto p2 = static_cast<std::size_t>(expected.map_px) * static_cast<std::size_t>(expected.map_px);
  if (d.history.size() != n * h3 || d.future.size() != n * t * 2 || d.future_mask.size() != n * t ||
      d.map.size() != n * p2 || d.nb_offset.size() != n + 1 || d.scenario.size() != n || d.obstacle_id.size() != n ||
      static_cast<std::size_t>(d.nb_offset.back()) != d.nb_cell.size() || d.nb_history.size() != d.nb_cell.size() * h3) {
    throw std::runtime_error(file.string() + ": inconsistent array sizes in the dataset cache");
  }
  return d;
}

std::string cache_key(const std::vector<fs::path>& files, const DatasetConfig& config, bool hold_out_rare) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](const std::string& s) {
    for (const unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ULL;
    }
  };
  mix(config.fingerprint());
  mix(hold_out_rare ? "rare-held-out" : "all");
  for (const auto& f : files) {
    std::error_code ec;
    mix(f.filename().string());
    mix(std::to_string(fs::file_size(f, ec)));
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Dataset cached_dataset(const std::vector<fs::path>& files, const DatasetConfig& config, const ScenarioSplit* split,
                       bool hold_out_rare, const fs::path& cache_file, const ProgressFn& progress) {
  std::error_code ec;
  if (fs::exists(cache_file, ec)) return load_dataset(cache_file, config.features);
  Dataset d = build_dataset(files, config, split, hold_out_rare, progress);
  if (!cache_file.parent_path().empty()) fs::create_directories(cache_file.parent_path());
  save_dataset(d, cache_file);
  return d;
}

}  // namespace uap::prediction
