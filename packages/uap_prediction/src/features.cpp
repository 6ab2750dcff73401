// Feature encoding shared by datasets and the NetworkPredictor.
#include "uap_prediction/features.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace uap::prediction {

void FeatureConfig::validate() const {
  auto bad = [](const std::string& what) { throw std::invalid_argument("feature config: " + what); };
  if (history_steps < 1 || history_steps > 100) bad("history_steps must be in [1, 100]");
  if (future_steps < 1 || future_steps > 50) bad("future_steps must be in [1, 50] (5 s at 0.1 s)");
  if (grid_lon < 1 || grid_lat < 1 || grid_lon % 2 == 0 || grid_lat % 2 == 0) {
    bad("grid_lon and grid_lat must be odd and >= 1 (the target sits in the centre cell)");
  }
  if (!(grid_cell_m > 0.0)) bad("grid_cell_m must be > 0");
  if (map_px < 8 || map_px > 256 || map_px % 8 != 0) bad("map_px must be a multiple of 8 in [8, 256]");
  if (!(map_res_m > 0.0)) bad("map_res_m must be > 0");
  if (!(map_ahead_m >= 0.0) || map_ahead_m > map_px * map_res_m) bad("map_ahead_m must be in [0, map_px * map_res_m]");
  if (!(position_scale_m > 0.0)) bad("position_scale_m must be > 0");
}

std::string FeatureConfig::fingerprint() const {
  std::ostringstream os;
  os.precision(17);
  os << "h" << history_steps << " f" << future_steps << " g" << grid_lon << 'x' << grid_lat << '@' << grid_cell_m
     << " m" << map_px << '@' << map_res_m << '+' << map_ahead_m << " s" << position_scale_m;
  if (kinematics) os << " kinematics";  // absent by default: earlier caches and models keep their key
  return os.str();
}

core::Mat2 AgentFrame::rotation() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  core::Mat2 r;
  r << c, -s, s, c;
  return r;
}
core::Vec2 AgentFrame::to_local(const core::Vec2& world) const { return rotation().transpose() * (world - origin); }
core::Vec2 AgentFrame::to_world(const core::Vec2& local) const { return origin + rotation() * local; }
core::Mat2 AgentFrame::cov_to_world(const core::Mat2& local) const {
  const core::Mat2 r = rotation();
  return r * local * r.transpose();
}

MapSegments MapSegments::from_scenario(const scenario::Scenario& s) {
  MapSegments m;
  auto add = [&m](const std::vector<core::Vec2>& pts, float v) {
    for (std::size_t i = 1; i < pts.size(); ++i) {
      m.a.push_back(pts[i - 1]);
      m.b.push_back(pts[i]);
      m.value.push_back(v);
    }
  };
  for (const auto& [id, l] : s.lanelets) {
    add(l.left_bound, l.adjacent_left ? 0.5F : 1.0F);
    add(l.right_bound, l.adjacent_right ? 0.5F : 1.0F);
  }
  return m;
}

void rasterise_map(const MapSegments& map, const AgentFrame& frame, const FeatureConfig& config,
                   std::vector<float>& out) {
  const int n = config.map_px;
  out.assign(static_cast<std::size_t>(n) * static_cast<std::size_t>(n), 0.0F);
  const double res = config.map_res_m;
  const double extent = n * res;
  const double x_max = config.map_ahead_m, x_min = x_max - extent;  // longitudinal
  const double y_max = extent / 2.0, y_min = -y_max;               // lateral
  // A cheap world-space reject: a circle around the raster's centre.
  const core::Vec2 centre = frame.to_world(core::Vec2((x_min + x_max) / 2.0, 0.0));
  const double reach = extent * 0.7072 + 1.0;
  const core::Mat2 rt = frame.rotation().transpose();
  for (std::size_t i = 0; i < map.a.size(); ++i) {
    const core::Vec2& a = map.a[i];
    const core::Vec2& b = map.b[i];
    const core::Vec2 ab = b - a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0 ? std::clamp((centre - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    if ((a + u * ab - centre).norm() > reach) continue;
    const core::Vec2 la = rt * (a - frame.origin), lb = rt * (b - frame.origin);
    const int samples = std::max(1, static_cast<int>(std::ceil((lb - la).norm() / (0.5 * res))));
    for (int k = 0; k <= samples; ++k) {
      const core::Vec2 p = la + (lb - la) * (static_cast<double>(k) / samples);
      if (p.x() < x_min || p.x() >= x_max || p.y() < y_min || p.y() >= y_max) continue;
      const int row = std::min(n - 1, static_cast<int>((x_max - p.x()) / res));
      const int col = std::min(n - 1, static_cast<int>((y_max - p.y()) / res));
      float& px = out[static_cast<std::size_t>(row * n + col)];
      px = std::max(px, map.value[i]);
    }
  }
}

namespace {

const core::ObservedSample* latest_observed(const core::ObservedObstacle& o) {
  for (auto it = o.history.rbegin(); it != o.history.rend(); ++it) {
    if (it->observed) return &*it;
  }
  return nullptr;
}

// Writes the history of `o` over steps [now - H + 1, now] into out (H x history_channels()) in
// `frame`.
void encode_history(const core::ObservedObstacle& o, int now_step, const AgentFrame& frame,
                    const FeatureConfig& cfg, float* out) {
  const int h = cfg.history_steps;
  const double inv = 1.0 / cfg.position_scale_m;
  std::vector<const core::ObservedSample*> by_step(static_cast<std::size_t>(h), nullptr);
  for (const core::ObservedSample& s : o.history) {
    const int idx = s.step - (now_step - h + 1);
    if (s.observed && idx >= 0 && idx < h) by_step[static_cast<std::size_t>(idx)] = &s;
  }
  // Imputation: before the first observed point repeat it; inside gaps hold the last one.
  const core::ObservedSample* fill = nullptr;
  for (int i = 0; i < h && fill == nullptr; ++i) fill = by_step[static_cast<std::size_t>(i)];
  const int ch = cfg.history_channels();
  std::vector<core::Vec2> p(static_cast<std::size_t>(h), core::Vec2::Zero());
  for (int i = 0; i < h; ++i) {
    const core::ObservedSample* s = by_step[static_cast<std::size_t>(i)];
    if (s != nullptr) fill = s;
    if (fill != nullptr) p[static_cast<std::size_t>(i)] = frame.to_local(core::Vec2(fill->state.x, fill->state.y)) * inv;
    float* row = out + static_cast<std::ptrdiff_t>(ch) * i;
    row[0] = static_cast<float>(p[static_cast<std::size_t>(i)].x());
    row[1] = static_cast<float>(p[static_cast<std::size_t>(i)].y());
    row[ch - 1] = s != nullptr ? 1.0F : 0.0F;
  }
  if (!cfg.kinematics) return;
  // Backward differences over observed points only: v_i needs i-1 and i, a_i needs i-2 .. i.
  const auto seen = [&by_step](int i) { return i >= 0 && by_step[static_cast<std::size_t>(i)] != nullptr; };
  const auto vel = [&p](int i) -> core::Vec2 {
    return (p[static_cast<std::size_t>(i)] - p[static_cast<std::size_t>(i - 1)]) / kFeatureStepS;
  };
  for (int i = 0; i < h; ++i) {
    float* row = out + static_cast<std::ptrdiff_t>(ch) * i;
    const bool has_v = seen(i) && seen(i - 1), has_a = has_v && seen(i - 2);
    const core::Vec2 v = has_v ? vel(i) : core::Vec2::Zero();
    const core::Vec2 a = has_a ? core::Vec2((v - vel(i - 1)) / kFeatureStepS) : core::Vec2(core::Vec2::Zero());
    row[2] = static_cast<float>(v.x());
    row[3] = static_cast<float>(v.y());
    row[4] = static_cast<float>(a.x());
    row[5] = static_cast<float>(a.y());
  }
}

bool finite_state(const core::State& s) {
  return std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.yaw);
}

}  // namespace

AgentFeatures encode_agent(const std::vector<core::ObservedObstacle>& observed, std::size_t target,
                           const MapSegments& map, const FeatureConfig& cfg) {
  if (target >= observed.size()) throw std::invalid_argument("encode_agent: target index out of range");
  const core::ObservedObstacle& me = observed[target];
  const core::ObservedSample* now = latest_observed(me);
  if (now == nullptr) {
    throw std::invalid_argument("encode_agent: obstacle " + std::to_string(me.id) + " has no observed sample");
  }
  if (!finite_state(now->state)) {
    throw std::invalid_argument("encode_agent: obstacle " + std::to_string(me.id) + " has a non-finite state at step " +
                                std::to_string(now->step));
  }
  AgentFeatures f;
  f.frame.origin = core::Vec2(now->state.x, now->state.y);
  f.frame.yaw = now->state.yaw;
  const int h = cfg.history_steps;
  const auto row = static_cast<std::size_t>(h) * static_cast<std::size_t>(cfg.history_channels());
  f.history.resize(row);
  encode_history(me, now->step, f.frame, cfg, f.history.data());

  // Social grid: cell (i_lon, i_lat), i_lon = 0 farthest ahead, i_lat = 0 leftmost; index i_lon*lat + i_lat.
  const double half_lon = cfg.grid_lon * cfg.grid_cell_m / 2.0, half_lat = cfg.grid_lat * cfg.grid_cell_m / 2.0;
  const int centre_cell = (cfg.grid_lon / 2) * cfg.grid_lat + cfg.grid_lat / 2;
  std::vector<double> best(static_cast<std::size_t>(cfg.grid_cells()), std::numeric_limits<double>::infinity());
  std::vector<int> who(static_cast<std::size_t>(cfg.grid_cells()), -1);
  for (std::size_t j = 0; j < observed.size(); ++j) {
    if (j == target) continue;
    const core::ObservedSample* s = latest_observed(observed[j]);
    if (s == nullptr || s->step != now->step || !finite_state(s->state)) continue;
    const core::Vec2 p = f.frame.to_local(core::Vec2(s->state.x, s->state.y));
    if (p.x() <= -half_lon || p.x() >= half_lon || p.y() <= -half_lat || p.y() >= half_lat) continue;
    const int i_lon = std::clamp(static_cast<int>((half_lon - p.x()) / cfg.grid_cell_m), 0, cfg.grid_lon - 1);
    const int i_lat = std::clamp(static_cast<int>((half_lat - p.y()) / cfg.grid_cell_m), 0, cfg.grid_lat - 1);
    const int cell = i_lon * cfg.grid_lat + i_lat;
    if (cell == centre_cell) continue;  // the target's own cell
    const core::Vec2 c(half_lon - (i_lon + 0.5) * cfg.grid_cell_m, half_lat - (i_lat + 0.5) * cfg.grid_cell_m);
    const double d = (p - c).squaredNorm();
    if (d < best[static_cast<std::size_t>(cell)]) {
      best[static_cast<std::size_t>(cell)] = d;
      who[static_cast<std::size_t>(cell)] = static_cast<int>(j);
    }
  }
  for (int cell = 0; cell < cfg.grid_cells(); ++cell) {
    const int j = who[static_cast<std::size_t>(cell)];
    if (j < 0) continue;
    f.neighbour_cells.push_back(cell);
    const std::size_t off = f.neighbour_histories.size();
    f.neighbour_histories.resize(off + row);
    encode_history(observed[static_cast<std::size_t>(j)], now->step, f.frame, cfg, f.neighbour_histories.data() + off);
  }
  rasterise_map(map, f.frame, cfg, f.map);
  return f;
}

std::vector<core::ObservedObstacle> observe_recorded(const scenario::Scenario& s, int step, int history_steps) {
  std::vector<core::ObservedObstacle> out;
  for (const scenario::Obstacle& ob : s.obstacles) {
    if (ob.role != scenario::ObstacleRole::dynamic_obstacle) continue;
    if (!ob.state_at(step)) continue;
    core::ObservedObstacle o;
    o.id = ob.id;
    o.type = ob.type;
    o.length_m = ob.length();
    o.width_m = ob.width();
    for (int k = step - history_steps + 1; k <= step; ++k) {
      if (k < 0) continue;
      core::ObservedSample smp;
      smp.step = k;
      if (const auto st = ob.state_at(k)) {
        smp.observed = true;
        smp.state = scenario::to_state(*st, k * s.dt);
      }
      o.history.push_back(smp);
    }
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace uap::prediction
