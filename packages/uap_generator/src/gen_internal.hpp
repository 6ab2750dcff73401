// Internals of the scenario generator shared by road.cpp, the traffic files and generator.cpp: a
// portable RNG, polylines with arc length, road descriptions, traffic tracks, and the validation checks.
#pragma once

#include "uap_core/geometry.hpp"
#include "uap_scenario/model.hpp"
#include "uap_generator/generator.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <vector>

namespace uap::generator::gen {

using core::Vec2;

/// SplitMix64-seeded xoshiro256** with our own uniform / normal, so a seed gives the same scenario
/// with any standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();
  double uniform();  ///< [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int integer(int lo, int hi);  ///< inclusive
  bool chance(double p) { return uniform() < p; }
  double normal();

 private:
  std::array<std::uint64_t, 4> s_{};
  bool has_spare_ = false;
  double spare_ = 0.0;
};

std::uint64_t mix_seed(std::uint64_t a, std::uint64_t b);

/// A polyline with cumulative arc length and per-vertex heading / curvature.
struct Path {
  std::vector<Vec2> pts;
  std::vector<double> s;
  std::vector<double> heading;
  std::vector<double> kappa;
  void finish();  ///< computes s, heading, kappa from pts
  [[nodiscard]] double length() const { return s.empty() ? 0.0 : s.back(); }
  [[nodiscard]] Vec2 at(double sq) const;
  [[nodiscard]] double heading_at(double sq) const;
  [[nodiscard]] double kappa_at(double sq) const;
  [[nodiscard]] std::size_t segment(double sq) const;
};

/// A road of parallel lanes around a reference line (highway, merge). Lane i >= 0 has its centre at
/// d = (i + 0.5) w; lane -1 is the merge lane (ramp, then acceleration lane), centre -0.5 w - g(s).
struct ParallelRoad {
  Path ref;
  double w = 3.5;
  int lanes = 2;
  bool merge = false;
  double s_ramp = 0.0;   ///< ramp start
  double s_accel = 0.0;  ///< ramp joins: acceleration lane starts
  double s_end_accel = 0.0;
  double ramp_offset = 0.0;
  [[nodiscard]] double ramp_gap(double s) const;  ///< g(s) >= 0
  [[nodiscard]] double center_d(int lane, double s) const;
  [[nodiscard]] bool exists(int lane, double s) const;
  [[nodiscard]] Vec2 pos(double s, double d) const;
  [[nodiscard]] double lane_start(int lane) const { return lane < 0 ? s_ramp : 0.0; }
  [[nodiscard]] double lane_end(int lane) const { return lane < 0 ? s_end_accel : ref.length(); }
};

/// A lanelet with its span on a route (junctions).
struct Route {
  std::vector<int> lanelets;
  std::vector<double> start;  ///< arc length of each lanelet's start on the path
  Path path;
  int connector = -1;       ///< the junction lanelet on the route, -1 for none
  double stop_s = 0.0;      ///< where the connector starts
  double clear_s = 0.0;     ///< where it ends
  std::vector<double> speed_limit;  ///< per metre along the path
};

struct Junction {
  std::vector<int> incoming;    ///< lanelet per arm (-1 if none)
  std::vector<int> outgoing;
  std::vector<Route> routes;    ///< incoming -> connector -> outgoing, and outgoing-only
  std::vector<int> turn;        ///< per route: -1 right, 0 straight, 1 left, 2 outgoing only
  std::vector<int> arm;         ///< per route: the arm it comes from
  std::map<int, std::vector<int>> conflicts;  ///< connector lanelet -> conflicting connector lanelets
  Vec2 centre = Vec2::Zero();   ///< centre of the junction box (world)
  double half_size = 0.0;       ///< half side of the junction box
};

/// Result of building a road: lanelets plus the family-specific description.
struct Road {
  std::map<int, scenario::Lanelet> lanelets;
  ParallelRoad parallel;
  Junction junction;
  bool is_junction = false;
  // parallel-road lanelet ids by (lane, segment); segment breakpoints
  std::vector<double> breaks;
  std::map<std::pair<int, int>, int> lanelet_of;
};

Road build_highway(const GeneratorConfig& c, Rng& rng);
Road build_merge(const GeneratorConfig& c, Rng& rng);
Road build_junction(const GeneratorConfig& c, Rng& rng, bool four_way);

/// One simulated vehicle's recorded motion from `spawn_step` on.
struct Track {
  int id = -1;
  core::ObstacleType type = core::ObstacleType::car;
  double length = 4.5;
  double width = 1.8;
  bool witness = false;
  int spawn_step = 0;
  std::vector<Vec2> pos;
  std::vector<double> v;
  std::vector<double> a;
  std::vector<double> path_heading;
  std::vector<double> yaw;  ///< filled by finish_yaw
  std::vector<RareEvent> rare;
  std::vector<RareEvent> conflicts;  ///< interactions with the witness (GeneratedScenario::conflicts)
  [[nodiscard]] int last_step() const { return spawn_step + static_cast<int>(pos.size()) - 1; }
  [[nodiscard]] bool alive_at(int k) const { return k >= spawn_step && k <= last_step(); }
};

struct Traffic {
  std::vector<Track> tracks;
  int steps = 0;
  int witness = -1;  ///< index into tracks
};

/// Simulates `steps` steps of traffic with a witness ego. Fails softly (witness < 0) when the
/// witness could not be placed.
Traffic simulate(const Road& road, ScenarioKind kind, const GeneratorConfig& c, Rng& rng, int steps);

/// Headings from the motion (central differences), the path heading while standing.
void finish_yaw(Track& t);

/// Point-in-road queries over the lanelets' quads (for validation).
class RoadIndex {
 public:
  explicit RoadIndex(const std::map<int, scenario::Lanelet>& lanelets);
  [[nodiscard]] bool contains(const Vec2& p) const;
  [[nodiscard]] bool contains(const core::OrientedBox& b) const;

 private:
  std::vector<std::array<Vec2, 4>> quads_;
  std::unordered_map<std::int64_t, std::vector<int>> grid_;
  double cell_ = 4.0;
  [[nodiscard]] std::int64_t key(int i, int j) const { return (static_cast<std::int64_t>(i) << 32) ^ static_cast<std::uint32_t>(j); }
};

}  // namespace uap::generator::gen
