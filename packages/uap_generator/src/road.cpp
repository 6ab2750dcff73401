// Generator roads: parallel-lane roads (highway, merge) and junctions (4-way, T), as lanelets plus
// the description the traffic model drives on; the RNG, polylines and validation geometry.
#include "gen_internal.hpp"

#include "uap_core/collision.hpp"

#include <algorithm>
#include <limits>
#include <numbers>

namespace uap::generator::gen {

// ---------------------------------------------------------------- RNG
namespace {
std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

Rng::Rng(std::uint64_t seed) {
  for (auto& v : s_) v = splitmix(seed);
}

std::uint64_t Rng::next() {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

int Rng::integer(int lo, int hi) {
  if (hi <= lo) return lo;
  return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u = 0.0;
  do {
    u = uniform();
  } while (u <= 1e-300);
  const double v = uniform();
  const double r = std::sqrt(-2.0 * std::log(u));
  spare_ = r * std::sin(2.0 * std::numbers::pi * v);
  has_spare_ = true;
  return r * std::cos(2.0 * std::numbers::pi * v);
}

std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b) {
  std::uint64_t x = a ^ (b * 0xD1B54A32D192ED03ULL + 0x8CB92BA72F3D8DD7ULL);
  return splitmix(x);
}

// ---------------------------------------------------------------- Path
void Path::finish() {
  const std::size_t n = pts.size();
  s.assign(n, 0.0);
  heading.assign(n, 0.0);
  kappa.assign(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) s[i] = s[i - 1] + (pts[i] - pts[i - 1]).norm();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 d = (i + 1 < n ? pts[i + 1] : pts[i]) - (i > 0 ? pts[i - 1] : pts[i]);
    heading[i] = std::atan2(d.y(), d.x());
  }
  // Unwrap so headings interpolate continuously.
  for (std::size_t i = 1; i < n; ++i) {
    while (heading[i] - heading[i - 1] > std::numbers::pi) heading[i] -= 2 * std::numbers::pi;
    while (heading[i] - heading[i - 1] < -std::numbers::pi) heading[i] += 2 * std::numbers::pi;
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double ds = s[i + 1] - s[i - 1];
    kappa[i] = ds > 1e-9 ? (heading[i + 1] - heading[i - 1]) / ds : 0.0;
  }
  if (n >= 3) {
    kappa[0] = kappa[1];
    kappa[n - 1] = kappa[n - 2];
  }
}

std::size_t Path::segment(double sq) const {
  if (s.size() < 2) return 0;
  const auto it = std::upper_bound(s.begin(), s.end(), sq);
  std::size_t i = static_cast<std::size_t>(std::distance(s.begin(), it));
  i = std::clamp<std::size_t>(i, 1, s.size() - 1);
  return i - 1;
}

Vec2 Path::at(double sq) const {
  const std::size_t i = segment(sq);
  const double len = s[i + 1] - s[i];
  const double u = len > 1e-12 ? (sq - s[i]) / len : 0.0;  // extrapolates linearly outside
  return pts[i] + u * (pts[i + 1] - pts[i]);
}

double Path::heading_at(double sq) const {
  const std::size_t i = segment(sq);
  const double len = s[i + 1] - s[i];
  const double u = len > 1e-12 ? std::clamp((sq - s[i]) / len, 0.0, 1.0) : 0.0;
  return heading[i] + u * (heading[i + 1] - heading[i]);
}

double Path::kappa_at(double sq) const {
  const std::size_t i = segment(sq);
  const double len = s[i + 1] - s[i];
  const double u = len > 1e-12 ? std::clamp((sq - s[i]) / len, 0.0, 1.0) : 0.0;
  return kappa[i] + u * (kappa[i + 1] - kappa[i]);
}

// ---------------------------------------------------------------- parallel roads
double ParallelRoad::ramp_gap(double s) const {
  if (!merge || s >= s_accel) return 0.0;
  const double u = std::clamp((s - s_ramp) / (s_accel - s_ramp), 0.0, 1.0);
  return ramp_offset * (1.0 - u * u * (3.0 - 2.0 * u));
}

double ParallelRoad::center_d(int lane, double s) const {
  if (lane >= 0) return (lane + 0.5) * w;
  return -0.5 * w - ramp_gap(s);
}

bool ParallelRoad::exists(int lane, double s) const {
  if (lane >= lanes || lane < -1) return false;
  if (lane >= 0) return s >= 0.0 && s <= ref.length();
  return merge && s >= s_ramp && s <= s_end_accel;
}

Vec2 ParallelRoad::pos(double s, double d) const {
  const Vec2 p = ref.at(s);
  const double h = ref.heading_at(s);
  return p + d * Vec2(-std::sin(h), std::cos(h));
}

namespace {

Path reference_line(double length, bool curved, const GeneratorConfig& c, Rng& rng) {
  // Curvature profile: straight, one arc (either side), straight. Integrated at 1 m.
  double s1 = length, s2 = length, kappa = 0.0;
  if (curved) {
    s1 = rng.uniform(0.15, 0.35) * length;
    s2 = s1 + rng.uniform(0.3, 0.5) * length;
    kappa = (rng.chance(0.5) ? 1.0 : -1.0) / rng.uniform(c.highway_radius_min_m, c.highway_radius_max_m);
  }
  Path p;
  const double heading0 = rng.uniform(-std::numbers::pi, std::numbers::pi);
  double th = heading0;
  Vec2 q(rng.uniform(-50, 50), rng.uniform(-50, 50));
  const int n = static_cast<int>(std::ceil(length));
  const double ds = length / n;
  p.pts.push_back(q);
  for (int i = 0; i < n; ++i) {
    const double sm = (i + 0.5) * ds;
    const double k = (sm >= s1 && sm < s2) ? kappa : 0.0;
    const double th_mid = th + 0.5 * k * ds;
    q += ds * Vec2(std::cos(th_mid), std::sin(th_mid));
    th += k * ds;
    p.pts.push_back(q);
  }
  p.finish();
  return p;
}

std::vector<double> sample_range(double a, double b, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a) / step)));
  std::vector<double> out;
  for (int i = 0; i <= n; ++i) out.push_back(a + (b - a) * i / n);
  return out;
}

int parallel_id(int lane, int segment) { return 100 * (segment + 1) + lane + 2; }

void add_parallel_lanelet(Road& road, int lane, int seg, double s0, double s1, const std::string& type) {
  const ParallelRoad& r = road.parallel;
  scenario::Lanelet l;
  l.id = parallel_id(lane, seg);
  for (const double s : sample_range(s0, s1, 2.0)) {
    const double dc = r.center_d(lane, s);
    l.left_bound.push_back(r.pos(s, dc + 0.5 * r.w));
    l.right_bound.push_back(r.pos(s, dc - 0.5 * r.w));
  }
  const bool leftmost = lane == r.lanes - 1;
  const bool rightmost = lane == -1 || (lane == 0 && !(r.merge && s0 >= r.s_accel - 1e-9 && s1 <= r.s_end_accel + 1e-9));
  l.left_marking = leftmost ? "solid" : "dashed";
  l.right_marking = rightmost ? "solid" : "dashed";
  if (lane == -1 && s1 <= r.s_accel + 1e-9) l.left_marking = "solid";
  l.types.push_back(type);
  road.lanelet_of[{lane, seg}] = l.id;
  road.lanelets.emplace(l.id, std::move(l));
}

void link_parallel(Road& road) {
  for (auto& [key, id] : road.lanelet_of) {
    const auto [lane, seg] = key;
    auto& l = road.lanelets.at(id);
    if (auto it = road.lanelet_of.find({lane, seg + 1}); it != road.lanelet_of.end()) l.successors.push_back(it->second);
    if (auto it = road.lanelet_of.find({lane, seg - 1}); it != road.lanelet_of.end()) l.predecessors.push_back(it->second);
    // Neighbours only where the lanes touch (the ramp part of lane -1 does not).
    const bool ramp_part = lane == -1 && road.breaks[static_cast<std::size_t>(seg + 1)] <= road.parallel.s_accel + 1e-9;
    if (ramp_part) continue;
    if (auto it = road.lanelet_of.find({lane + 1, seg}); it != road.lanelet_of.end()) {
      l.adjacent_left = scenario::Adjacency{it->second, scenario::DrivingDirection::same};
    }
    if (auto it = road.lanelet_of.find({lane - 1, seg}); it != road.lanelet_of.end()) {
      const bool other_is_ramp = lane - 1 == -1 && road.breaks[static_cast<std::size_t>(seg + 1)] <= road.parallel.s_accel + 1e-9;
      if (!other_is_ramp) l.adjacent_right = scenario::Adjacency{it->second, scenario::DrivingDirection::same};
    }
  }
}

}  // namespace

Road build_highway(const GeneratorConfig& c, Rng& rng) {
  Road road;
  ParallelRoad& r = road.parallel;
  r.w = c.lane_width_m;
  r.lanes = rng.integer(c.highway_lanes_min, c.highway_lanes_max);
  const double length = c.highway_length_m * rng.uniform(0.9, 1.1);
  r.ref = reference_line(length, rng.chance(c.highway_curved_probability), c, rng);
  road.breaks = {0.0, 0.5 * r.ref.length(), r.ref.length()};
  for (int lane = 0; lane < r.lanes; ++lane) {
    for (int seg = 0; seg + 1 < static_cast<int>(road.breaks.size()); ++seg) {
      add_parallel_lanelet(road, lane, seg, road.breaks[static_cast<std::size_t>(seg)],
                           road.breaks[static_cast<std::size_t>(seg + 1)], "highway");
    }
  }
  link_parallel(road);
  return road;
}

Road build_merge(const GeneratorConfig& c, Rng& rng) {
  Road road;
  ParallelRoad& r = road.parallel;
  r.w = c.lane_width_m;
  r.lanes = rng.integer(c.merge_main_lanes_min, c.merge_main_lanes_max);
  r.merge = true;
  r.s_ramp = rng.uniform(10.0, 30.0);
  r.s_accel = r.s_ramp + c.merge_ramp_length_m * rng.uniform(0.9, 1.1);
  r.s_end_accel = r.s_accel + c.merge_accel_length_m * rng.uniform(0.85, 1.15);
  r.ramp_offset = c.merge_ramp_offset_m * rng.uniform(0.8, 1.2);
  const double length = r.s_end_accel + rng.uniform(110.0, 160.0);
  r.ref = reference_line(length, rng.chance(0.3 * c.highway_curved_probability), c, rng);
  road.breaks = {0.0, r.s_accel, r.s_end_accel, r.ref.length()};
  for (int lane = 0; lane < r.lanes; ++lane) {
    for (int seg = 0; seg < 3; ++seg) {
      add_parallel_lanelet(road, lane, seg, road.breaks[static_cast<std::size_t>(seg)],
                           road.breaks[static_cast<std::size_t>(seg + 1)], "mainCarriageWay");
    }
  }
  // Lane -1: the ramp (segment 0 of the lane starts at s_ramp) and the acceleration lane.
  add_parallel_lanelet(road, -1, 0, r.s_ramp, r.s_accel, "accessRamp");
  add_parallel_lanelet(road, -1, 1, r.s_accel, r.s_end_accel, "mainCarriageWay");
  link_parallel(road);
  return road;
}

// ---------------------------------------------------------------- junctions
namespace {

Vec2 nl(const Vec2& u) { return {-u.y(), u.x()}; }  // left normal
Vec2 nr(const Vec2& u) { return {u.y(), -u.x()}; }  // right normal

struct Frame {
  double c = 1, s = 0;
  Vec2 t = Vec2::Zero();
  [[nodiscard]] Vec2 operator()(const Vec2& p) const { return {c * p.x() - s * p.y() + t.x(), s * p.x() + c * p.y() + t.y()}; }
};

std::vector<std::array<Vec2, 4>> lanelet_quads(const scenario::Lanelet& l) {
  std::vector<std::array<Vec2, 4>> q;
  const std::size_t n = std::min(l.left_bound.size(), l.right_bound.size());
  for (std::size_t i = 0; i + 1 < n; ++i) {
    q.push_back({l.right_bound[i], l.right_bound[i + 1], l.left_bound[i + 1], l.left_bound[i]});
  }
  return q;
}

void speed_profile(Route& r, double a_lat, double decel) {
  const int n = static_cast<int>(std::ceil(r.path.length())) + 1;
  r.speed_limit.assign(static_cast<std::size_t>(n), 50.0);
  for (int i = 0; i < n; ++i) {
    const double k = std::abs(r.path.kappa_at(i));
    if (k > 1e-4) r.speed_limit[static_cast<std::size_t>(i)] = std::min(50.0, std::sqrt(a_lat / k));
  }
  for (int i = n - 2; i >= 0; --i) {
    auto& v = r.speed_limit[static_cast<std::size_t>(i)];
    v = std::min(v, std::sqrt(r.speed_limit[static_cast<std::size_t>(i + 1)] * r.speed_limit[static_cast<std::size_t>(i + 1)] + 2.0 * decel));
  }
}

}  // namespace

Road build_junction(const GeneratorConfig& c, Rng& rng, bool four_way) {
  Road road;
  road.is_junction = true;
  Junction& J = road.junction;
  const double w = c.lane_width_m;
  const double h = c.junction_half_size_m;
  Frame F;
  const double rot = rng.uniform(-std::numbers::pi, std::numbers::pi);
  F.c = std::cos(rot);
  F.s = std::sin(rot);
  F.t = Vec2(rng.uniform(-50, 50), rng.uniform(-50, 50));
  J.centre = F(Vec2::Zero());
  J.half_size = h;
  std::vector<double> angles = four_way ? std::vector<double>{0.0, 0.5 * std::numbers::pi, std::numbers::pi, 1.5 * std::numbers::pi}
                                        : std::vector<double>{0.0, std::numbers::pi, 1.5 * std::numbers::pi};
  const int arms = static_cast<int>(angles.size());
  std::vector<Vec2> u(static_cast<std::size_t>(arms));
  std::vector<double> arm_len(static_cast<std::size_t>(arms));
  int next_id = 1;
  for (int a = 0; a < arms; ++a) {
    const auto ai = static_cast<std::size_t>(a);
    u[ai] = Vec2(std::cos(angles[ai]), std::sin(angles[ai]));
    arm_len[ai] = c.urban_arm_length_m * rng.uniform(0.9, 1.25);
    scenario::Lanelet in, out;
    in.id = next_id++;
    out.id = next_id++;
    for (const double r : sample_range(0.0, 1.0, 2.0 / (arm_len[ai] - h))) {
      const double rin = arm_len[ai] - r * (arm_len[ai] - h);  // towards the centre
      in.left_bound.push_back(F(rin * u[ai]));
      in.right_bound.push_back(F(rin * u[ai] + w * nl(u[ai])));
      const double rout = h + r * (arm_len[ai] - h);
      out.left_bound.push_back(F(rout * u[ai]));
      out.right_bound.push_back(F(rout * u[ai] + w * nr(u[ai])));
    }
    in.left_marking = "solid";
    in.right_marking = "solid";
    out.left_marking = "solid";
    out.right_marking = "solid";
    in.types = {"urban"};
    out.types = {"urban"};
    in.adjacent_left = scenario::Adjacency{out.id, scenario::DrivingDirection::opposite};
    out.adjacent_left = scenario::Adjacency{in.id, scenario::DrivingDirection::opposite};
    J.incoming.push_back(in.id);
    J.outgoing.push_back(out.id);
    road.lanelets.emplace(in.id, std::move(in));
    road.lanelets.emplace(out.id, std::move(out));
  }
  // Connectors (one per incoming -> other outgoing) and their routes.
  std::map<int, std::vector<std::array<Vec2, 4>>> conn_quads;
  std::map<int, std::pair<int, int>> conn_arms;
  for (int a = 0; a < arms; ++a) {
    for (int b = 0; b < arms; ++b) {
      if (a == b) continue;
      const auto ai = static_cast<std::size_t>(a), bi = static_cast<std::size_t>(b);
      const Vec2 A = h * u[ai] + 0.5 * w * nl(u[ai]);
      const Vec2 tA = -u[ai];
      const Vec2 B = h * u[bi] + 0.5 * w * nr(u[bi]);
      const Vec2 tB = u[bi];
      const double cross = tA.x() * tB.y() - tA.y() * tB.x();
      const double dth = std::abs(std::atan2(cross, tA.dot(tB)));
      const double chord = (B - A).norm();
      double k = chord / 3.0;
      if (dth > 0.01) {
        const double R = chord / (2.0 * std::sin(0.5 * dth));
        k = 4.0 / 3.0 * std::tan(0.25 * dth) * R;
      }
      const Vec2 P1 = A + k * tA, P2 = B - k * tB;
      std::vector<Vec2> dense;
      for (int i = 0; i <= 400; ++i) {
        const double t = i / 400.0, m = 1 - t;
        dense.push_back(m * m * m * A + 3 * m * m * t * P1 + 3 * m * t * t * P2 + t * t * t * B);
      }
      double dense_length = 0.0;
      for (std::size_t i = 1; i < dense.size(); ++i) dense_length += (dense[i] - dense[i - 1]).norm();
      // about 1 m apart, at least 2 segments
      const int segments = std::max(2, static_cast<int>(std::ceil(dense_length / 1.0)));
      const std::vector<Vec2> centre = core::resample_polyline(dense, static_cast<std::size_t>(segments) + 1);
      scenario::Lanelet l;
      l.id = next_id++;
      for (std::size_t i = 0; i < centre.size(); ++i) {
        Vec2 tan;
        if (i == 0) tan = tA;
        else if (i + 1 == centre.size()) tan = tB;
        else tan = (centre[i + 1] - centre[i - 1]).normalized();
        l.left_bound.push_back(F(centre[i] + 0.5 * w * nl(tan)));
        l.right_bound.push_back(F(centre[i] - 0.5 * w * nl(tan)));
      }
      l.left_marking = "no_marking";
      l.right_marking = "no_marking";
      l.types = {"intersection"};
      l.predecessors.push_back(J.incoming[ai]);
      l.successors.push_back(J.outgoing[bi]);
      road.lanelets.at(J.incoming[ai]).successors.push_back(l.id);
      road.lanelets.at(J.outgoing[bi]).predecessors.push_back(l.id);
      conn_quads[l.id] = lanelet_quads(l);
      conn_arms[l.id] = {a, b};
      // The route's path: incoming centre, connector centre, outgoing centre.
      Route route;
      route.lanelets = {J.incoming[ai], l.id, J.outgoing[bi]};
      route.connector = l.id;
      auto centre_of = [&](const scenario::Lanelet& x) {
        std::vector<Vec2> cl;
        for (std::size_t i = 0; i < x.left_bound.size(); ++i) cl.push_back(0.5 * (x.left_bound[i] + x.right_bound[i]));
        return cl;
      };
      const auto cin = centre_of(road.lanelets.at(J.incoming[ai]));
      const auto ccon = centre_of(l);
      const auto cout = centre_of(road.lanelets.at(J.outgoing[bi]));
      auto len = [](const std::vector<Vec2>& p) {
        double s = 0;
        for (std::size_t i = 1; i < p.size(); ++i) s += (p[i] - p[i - 1]).norm();
        return s;
      };
      route.start = {0.0, len(cin), len(cin) + len(ccon)};
      route.path.pts = cin;
      route.path.pts.insert(route.path.pts.end(), ccon.begin() + 1, ccon.end());
      route.path.pts.insert(route.path.pts.end(), cout.begin() + 1, cout.end());
      route.path.finish();
      route.stop_s = route.start[1];
      route.clear_s = route.start[2];
      speed_profile(route, c.lateral_accel_max_mps2, c.idm_comfort_decel_mps2);
      J.routes.push_back(std::move(route));
      J.turn.push_back(cross > 0.5 ? 1 : (cross < -0.5 ? -1 : 0));
      J.arm.push_back(a);
      road.lanelets.emplace(l.id, std::move(l));
    }
  }
  for (int b = 0; b < arms; ++b) {
    Route route;
    const auto& l = road.lanelets.at(J.outgoing[static_cast<std::size_t>(b)]);
    route.lanelets = {l.id};
    route.start = {0.0};
    for (std::size_t i = 0; i < l.left_bound.size(); ++i) route.path.pts.push_back(0.5 * (l.left_bound[i] + l.right_bound[i]));
    route.path.finish();
    speed_profile(route, c.lateral_accel_max_mps2, c.idm_comfort_decel_mps2);
    J.routes.push_back(std::move(route));
    J.turn.push_back(2);
    J.arm.push_back(b);
  }
  for (const auto& [id, q] : conn_quads) {
    for (const auto& [id2, q2] : conn_quads) {
      if (id2 == id) continue;
      bool hit = conn_arms[id].first == conn_arms[id2].first || conn_arms[id].second == conn_arms[id2].second;
      for (std::size_t i = 0; i < q.size() && !hit; ++i) {
        for (std::size_t j = 0; j < q2.size() && !hit; ++j) hit = core::convex_polygons_overlap(q[i], q2[j], 1e-6);
      }
      if (hit) J.conflicts[id].push_back(id2);
    }
  }
  return road;
}

// ---------------------------------------------------------------- validation geometry
RoadIndex::RoadIndex(const std::map<int, scenario::Lanelet>& lanelets) {
  for (const auto& [id, l] : lanelets) {
    for (const auto& q : lanelet_quads(l)) quads_.push_back(q);
  }
  for (std::size_t k = 0; k < quads_.size(); ++k) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& p : quads_[k]) {
      x0 = std::min(x0, p.x());
      y0 = std::min(y0, p.y());
      x1 = std::max(x1, p.x());
      y1 = std::max(y1, p.y());
    }
    for (int i = static_cast<int>(std::floor(x0 / cell_)); i <= static_cast<int>(std::floor(x1 / cell_)); ++i) {
      for (int j = static_cast<int>(std::floor(y0 / cell_)); j <= static_cast<int>(std::floor(y1 / cell_)); ++j) {
        grid_[key(i, j)].push_back(static_cast<int>(k));
      }
    }
  }
}

bool RoadIndex::contains(const Vec2& p) const {
  const auto it = grid_.find(key(static_cast<int>(std::floor(p.x() / cell_)), static_cast<int>(std::floor(p.y() / cell_))));
  if (it == grid_.end()) return false;
  for (const int k : it->second) {
    const auto& q = quads_[static_cast<std::size_t>(k)];
    bool inside = false;
    for (std::size_t i = 0, j = 3; i < 4; j = i++) {
      if ((q[i].y() > p.y()) != (q[j].y() > p.y()) &&
          p.x() < (q[j].x() - q[i].x()) * (p.y() - q[i].y()) / (q[j].y() - q[i].y()) + q[i].x()) {
        inside = !inside;
      }
    }
    if (inside) return true;
  }
  return false;
}

bool RoadIndex::contains(const core::OrientedBox& b) const {
  const Vec2 h = b.heading();
  const Vec2 n(-h.y(), h.x());
  for (const double fx : {-0.5, 0.0, 0.5}) {
    for (const double fy : {-0.5, 0.0, 0.5}) {
      const Vec2 p = b.center + (fx * b.length) * h + (fy * b.width) * n;
      if (!contains(p)) return false;
    }
  }
  return true;
}

}  // namespace uap::generator::gen
