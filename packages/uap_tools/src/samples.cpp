// Sample scenarios, built from lane centre lines: every lanelet is its centre line offset by half
// the lane width; obstacles drive along lane centre lines at constant speed.
#include "samples.hpp"

#include "uap_core/reference_path.hpp"
#include "uap_scenario/io.hpp"

#include <cmath>
#include <initializer_list>
#include <numbers>

namespace uap::tools {
namespace {

using core::Vec2;
using scenario::Lanelet;
using scenario::Obstacle;
using scenario::ObstacleState;
using scenario::Scenario;

constexpr double kLaneWidth = 3.5;

std::vector<Vec2> line(Vec2 a, Vec2 b, int n) {
  std::vector<Vec2> out;
  for (int i = 0; i <= n; ++i) out.push_back(a + (b - a) * (static_cast<double>(i) / n));
  return out;
}

std::vector<Vec2> arc(Vec2 centre, double radius, double from_rad, double to_rad, int n) {
  std::vector<Vec2> out;
  for (int i = 0; i <= n; ++i) {
    const double a = from_rad + (to_rad - from_rad) * static_cast<double>(i) / n;
    out.push_back(centre + radius * Vec2(std::cos(a), std::sin(a)));
  }
  return out;
}

/// A lanelet whose bounds are the centre line offset by +/- half a lane width.
Lanelet lane(int id, const std::vector<Vec2>& centre) {
  Lanelet l;
  l.id = id;
  for (std::size_t i = 0; i < centre.size(); ++i) {
    const Vec2 t = i + 1 < centre.size() ? Vec2(centre[i + 1] - centre[i]) : Vec2(centre[i] - centre[i - 1]);
    const Vec2 n = Vec2(-t.y(), t.x()).normalized();
    l.left_bound.push_back(centre[i] + n * (kLaneWidth / 2));
    l.right_bound.push_back(centre[i] - n * (kLaneWidth / 2));
  }
  l.left_marking = "dashed";
  l.right_marking = "solid";
  return l;
}

/// Each lanelet of `route` is followed by the next one.
void link(Scenario& sc, std::initializer_list<int> route) {
  for (auto from = route.begin(), to = from + 1; to < route.end(); ++from, ++to) {
    sc.lanelets.at(*from).successors.push_back(*to);
    sc.lanelets.at(*to).predecessors.push_back(*from);
  }
}

/// `left` is the left neighbour of `right`. Seen from `left`, `right` is on its right when both
/// drive the same way and on its left when they drive opposite ways.
void neighbours(Scenario& sc, int left, int right, scenario::DrivingDirection dir) {
  sc.lanelets.at(right).adjacent_left = scenario::Adjacency{left, dir};
  if (dir == scenario::DrivingDirection::same) {
    sc.lanelets.at(left).adjacent_right = scenario::Adjacency{right, dir};
  } else {
    sc.lanelets.at(left).adjacent_left = scenario::Adjacency{right, dir};
  }
}

/// Lanelets `right` and `left` side by side, driven the same way: a dashed marking between them.
void lane_pair(Scenario& sc, int right, const std::vector<Vec2>& right_centre, int left, const std::vector<Vec2>& left_centre) {
  sc.lanelets[right] = lane(right, right_centre);
  sc.lanelets[left] = lane(left, left_centre);
  sc.lanelets[left].right_marking = "dashed";  // lane() dashes the left marking already
  neighbours(sc, left, right, scenario::DrivingDirection::same);
}

Scenario base(const std::string& id, const std::vector<std::string>& tags) {
  Scenario sc;
  sc.benchmark_id = id;
  sc.version = "2020a";
  sc.dt = 0.1;
  sc.author = "UAP developers";
  sc.affiliation = "UAP";
  sc.source = "uap_write_samples (hand-built sample scenario)";
  sc.date = "2026-12-13";
  sc.tags = tags;
  return sc;
}

/// A vehicle driving along `path` at constant speed from arc length s0, for `steps` steps.
Obstacle vehicle(int id, core::ObstacleType type, double length, double width, const std::vector<Vec2>& path,
                 double s0, double speed, int steps) {
  core::ReferencePathOptions opt;
  opt.smoothing_passes = 0;
  const core::ReferencePath ref(path, opt);
  Obstacle o;
  o.id = id;
  o.role = scenario::ObstacleRole::dynamic_obstacle;
  o.type = type;
  o.shape = scenario::Rectangle{length, width, 0.0, Vec2::Zero()};
  for (int k = 0; k <= steps; ++k) {
    const double s = std::min(s0 + speed * k * 0.1, ref.length());
    ObstacleState st;
    st.time_step = k;
    st.position = ref.position(s);
    st.orientation = ref.heading(s);
    st.velocity = s < ref.length() ? speed : 0.0;
    st.acceleration = 0.0;
    if (k == 0) {
      o.initial_state = st;
    } else {
      o.trajectory.push_back(st);
    }
  }
  return o;
}

std::vector<Vec2> concat(std::initializer_list<std::vector<Vec2>> parts) {
  std::vector<Vec2> out;
  for (const auto& p : parts) {
    for (const auto& q : p) {
      if (out.empty() || (out.back() - q).norm() > 1e-9) out.push_back(q);
    }
  }
  return out;
}

/// Adds planning problem `id` with the one goal `goal`: the ego starts at `pos`, heading `yaw`, at speed `v`.
void add_problem(Scenario& sc, int id, Vec2 pos, double yaw, double v, const scenario::GoalState& goal) {
  scenario::PlanningProblem pp;
  pp.id = id;
  pp.initial_state.time_step = 0;
  pp.initial_state.position = pos;
  pp.initial_state.orientation = yaw;
  pp.initial_state.velocity = v;
  pp.initial_state.acceleration = 0.0;
  pp.initial_state.yaw_rate = 0.0;
  pp.initial_state.slip_angle = 0.0;
  pp.goals.push_back(goal);
  sc.planning_problems.push_back(pp);
}

Scenario highway() {
  Scenario sc = base("ZAM_UAPSample-1_1_T-1", {"highway", "multi_lane", "parallel_lanes"});
  // Right lane y = 0 (10, 11), left lane y = 3.5 (20, 21); each split at x = 100.
  lane_pair(sc, 10, line({0, 0}, {100, 0}, 10), 20, line({0, kLaneWidth}, {100, kLaneWidth}, 10));
  lane_pair(sc, 11, line({100, 0}, {200, 0}, 10), 21, line({100, kLaneWidth}, {200, kLaneWidth}, 10));
  link(sc, {10, 11});
  link(sc, {20, 21});
  const auto right = line({0, 0}, {200, 0}, 20);
  const auto left = line({0, kLaneWidth}, {200, kLaneWidth}, 20);
  sc.obstacles.push_back(vehicle(100, core::ObstacleType::car, 4.5, 1.8, right, 35.0, 11.0, 100));
  sc.obstacles.push_back(vehicle(101, core::ObstacleType::car, 4.6, 1.9, left, 2.0, 19.0, 100));
  sc.obstacles.push_back(vehicle(102, core::ObstacleType::truck, 12.0, 2.5, right, 90.0, 9.0, 100));
  scenario::GoalState g;
  g.time_step = {40, 110};
  g.position = scenario::GoalPosition{{scenario::Rectangle{20.0, 7.0, 0.0, Vec2(175.0, kLaneWidth / 2)}}, {}};
  g.velocity = scenario::RealInterval{0.0, 30.0};
  add_problem(sc, 300, {8.0, 0.0}, 0.0, 15.0, g);
  return sc;
}

Scenario curve() {
  Scenario sc = base("ZAM_UAPSample-2_1_T-1", {"rural", "multi_lane", "lane_change"});
  constexpr double r = 60.0;
  const double half_pi = std::numbers::pi / 2;
  // Straight 40 m along x, then a left-hand quarter circle of radius 60 m (right lane).
  lane_pair(sc, 1, line({-40, 0}, {0, 0}, 8), 2, line({-40, kLaneWidth}, {0, kLaneWidth}, 8));
  lane_pair(sc, 3, arc({0, r}, r, -half_pi, 0.0, 24), 4, arc({0, r}, r - kLaneWidth, -half_pi, 0.0, 24));
  link(sc, {1, 3});
  link(sc, {2, 4});
  const auto right = concat({line({-40, 0}, {0, 0}, 8), arc({0, r}, r, -half_pi, 0.0, 48)});
  sc.obstacles.push_back(vehicle(110, core::ObstacleType::car, 4.3, 1.8, right, 28.0, 9.0, 120));
  // A broken-down car on the right lane's shoulder near the end of the curve.
  Obstacle parked;
  parked.id = 111;
  parked.role = scenario::ObstacleRole::static_obstacle;
  parked.type = core::ObstacleType::parked_vehicle;
  parked.shape = scenario::Rectangle{4.4, 1.8, 0.0, Vec2::Zero()};
  ObstacleState ps;
  ps.position = Vec2(r + 3.2, r - 8.0);
  ps.orientation = half_pi;
  parked.initial_state = ps;
  sc.obstacles.push_back(parked);
  scenario::GoalState g;
  g.time_step = {50, 150};
  g.position = scenario::GoalPosition{{}, {4}};
  add_problem(sc, 310, {-35.0, 0.0}, 0.0, 10.0, g);
  return sc;
}

Scenario tjunction() {
  Scenario sc = base("ZAM_UAPSample-3_1_T-1", {"urban", "intersection", "turn_left"});
  const double h = kLaneWidth / 2;  // lane centre offset from the road axis
  const double j = 6.0;             // half size of the junction box
  const double pi = std::numbers::pi;
  // Main road along x: eastbound y = -h (30, 31, 32), westbound y = +h (40, 41, 42).
  sc.lanelets[30] = lane(30, line({-60, -h}, {-j, -h}, 9));
  sc.lanelets[31] = lane(31, line({-j, -h}, {j, -h}, 3));
  sc.lanelets[32] = lane(32, line({j, -h}, {60, -h}, 9));
  sc.lanelets[40] = lane(40, line({60, h}, {j, h}, 9));
  sc.lanelets[41] = lane(41, line({j, h}, {-j, h}, 3));
  sc.lanelets[42] = lane(42, line({-j, h}, {-60, h}, 9));
  // Branch to the south: southbound x = -h (50), northbound x = +h (51).
  sc.lanelets[50] = lane(50, line({-h, -j}, {-h, -60}, 9));
  sc.lanelets[51] = lane(51, line({h, -60}, {h, -j}, 9));
  // Turns inside the junction.
  sc.lanelets[52] = lane(52, arc({-j, -j}, j + h, 0.0, pi / 2, 12));          // north -> west (left)
  sc.lanelets[53] = lane(53, arc({j, -j}, j - h, pi, pi / 2, 8));             // north -> east (right)
  sc.lanelets[54] = lane(54, arc({-j, -j}, j - h, pi / 2, 0.0, 8));           // east -> south (right)
  sc.lanelets[55] = lane(55, arc({j, -j}, j + h, pi / 2, pi, 12));            // west -> south (left)
  for (auto& [id, l] : sc.lanelets) {
    l.types = {"urban"};
    if (id >= 52 || id == 31 || id == 41) l.types = {"intersection"};
    l.left_marking = "solid";
  }
  // Straight on along the main road both ways, then the four turns.
  link(sc, {30, 31, 32});
  link(sc, {40, 41, 42});
  link(sc, {30, 54, 50});
  link(sc, {40, 55, 50});
  link(sc, {51, 52, 42});
  link(sc, {51, 53, 32});
  neighbours(sc, 42, 30, scenario::DrivingDirection::opposite);
  neighbours(sc, 41, 31, scenario::DrivingDirection::opposite);
  neighbours(sc, 40, 32, scenario::DrivingDirection::opposite);
  neighbours(sc, 51, 50, scenario::DrivingDirection::opposite);
  const auto westbound = line({60, h}, {-60, h}, 24);
  const auto eastbound = line({-60, -h}, {60, -h}, 24);
  sc.obstacles.push_back(vehicle(120, core::ObstacleType::car, 4.5, 1.8, westbound, 5.0, 8.0, 150));
  sc.obstacles.push_back(vehicle(121, core::ObstacleType::car, 4.4, 1.8, eastbound, 10.0, 9.0, 150));
  sc.obstacles.push_back(vehicle(122, core::ObstacleType::bicycle, 1.8, 0.6, eastbound, 0.0, 4.0, 150));
  scenario::GoalState g;
  g.time_step = {40, 160};
  g.position = scenario::GoalPosition{{}, {42}};
  add_problem(sc, 320, {h, -45.0}, pi / 2, 6.0, g);
  return sc;
}

}  // namespace

std::vector<scenario::Scenario> sample_scenarios() { return {highway(), curve(), tjunction()}; }

std::vector<std::filesystem::path> write_sample_scenarios(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> out;
  for (const auto& sc : sample_scenarios()) {
    const auto file = dir / (sc.benchmark_id + ".xml");
    scenario::write_scenario(sc, file);
    out.push_back(file);
  }
  return out;
}

}  // namespace uap::tools
