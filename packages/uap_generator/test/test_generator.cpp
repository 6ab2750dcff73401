// The generator: recorded traffic never overlaps and stays on the road (500 scenarios); determinism;
// the 3:1:1 split; rare behaviours flagged; priority violations make the witness yield; the config
// file equals the defaults. (That the witness
// reaches its goal in the closed loop is uap_sim's test_witness.)
#include "uap_core/collision.hpp"
#include "uap_scenario/io.hpp"
#include "uap_scenario/routing.hpp"
#include "uap_generator/generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

namespace {

using namespace uap;

int count_from_env(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::atoi(v) : fallback;
}

TEST(Generator, RecordedTrafficHasNoOverlapAndStaysOnTheRoad) {
  // 500 scenarios over the four kinds, checked with the product's own FCL / drivable-area checks.
  const int n = count_from_env("UAP_SIM_TEST_TRAFFIC_SCENARIOS", 500);
  const auto kinds = generator::parse_kinds("");
  int overlaps = 0, off_road = 0;
  long states = 0;
  for (int i = 0; i < n; ++i) {
    const auto kind = kinds[static_cast<std::size_t>(i) % kinds.size()];
    const auto g = generator::generate_scenario(kind, 200000 + static_cast<std::uint64_t>(i), "ZAM_UAPTest-1_1_T-1");
    const auto& sc = g.scenario;
    const core::DrivableArea area = scenario::drivable_area(sc);
    int last = 0;
    for (const auto& o : sc.obstacles) last = std::max(last, o.last_step());
    for (int k = 0; k <= last; ++k) {
      std::vector<core::OrientedBox> boxes;
      std::vector<int> ids;
      for (const auto& o : sc.obstacles) {
        const auto st = o.state_at(k);
        if (!st) continue;
        core::State s;
        s.x = st->position.x();
        s.y = st->position.y();
        s.yaw = st->orientation;
        boxes.push_back(core::footprint(s, o.length(), o.width()));
        ids.push_back(o.id);
        ++states;
        if (!area.contains(boxes.back())) {
          ++off_road;
          ADD_FAILURE() << sc.benchmark_id << " (" << generator::to_string(kind) << ", seed " << g.seed << "): obstacle "
                        << o.id << " leaves the road at step " << k;
        }
      }
      for (std::size_t a = 0; a < boxes.size(); ++a) {
        for (std::size_t b = a + 1; b < boxes.size(); ++b) {
          if ((boxes[a].center - boxes[b].center).norm() > 0.5 * (boxes[a].length + boxes[b].length) + 3.0) continue;
          if (core::boxes_overlap(boxes[a], boxes[b])) {
            ++overlaps;
            ADD_FAILURE() << sc.benchmark_id << " (" << generator::to_string(kind) << ", seed " << g.seed << "): obstacles "
                          << ids[a] << " and " << ids[b] << " overlap at step " << k;
          }
        }
      }
    }
  }
  EXPECT_EQ(overlaps, 0);
  EXPECT_EQ(off_road, 0);
  EXPECT_GT(states, 100L * n);
}

TEST(Generator, DeterministicBySeed) {
  for (const auto kind : generator::parse_kinds("")) {
    const auto a = generator::generate_scenario(kind, 77, "ZAM_UAPTest-1_1_T-1");
    const auto b = generator::generate_scenario(kind, 77, "ZAM_UAPTest-1_1_T-1");
    const auto c = generator::generate_scenario(kind, 78, "ZAM_UAPTest-1_1_T-1");
    EXPECT_EQ(scenario::write_scenario_string(a.scenario), scenario::write_scenario_string(b.scenario));
    EXPECT_EQ(generator::write_solution_string(a.solution), generator::write_solution_string(b.solution));
    EXPECT_NE(scenario::write_scenario_string(a.scenario), scenario::write_scenario_string(c.scenario));
  }
}

TEST(Generator, KindsHaveTheirRoadsAndARoute) {
  for (int i = 0; i < 8; ++i) {
    const auto hw = generator::generate_scenario(generator::ScenarioKind::highway, 300 + i, "ZAM_UAPTest-1_1_T-1");
    const int lanes = static_cast<int>(hw.scenario.lanelets.size()) / 2;  // two segments per lane
    EXPECT_GE(lanes, 2);
    EXPECT_LE(lanes, 4);
    for (const auto kind : generator::parse_kinds("")) {
      const auto g = generator::generate_scenario(kind, 400 + i, "ZAM_UAPTest-1_1_T-1");
      EXPECT_FALSE(g.scenario.obstacles.empty()) << generator::to_string(kind);
      ASSERT_EQ(g.scenario.planning_problems.size(), 1u);
      const auto& goal = g.scenario.planning_problems.front().goals.front();
      EXPECT_TRUE(goal.position.has_value());
      EXPECT_LT(goal.time_step.lo, goal.time_step.hi);
      EXPECT_TRUE(scenario::find_route(g.scenario, g.scenario.planning_problems.front()).has_value())
          << generator::to_string(kind) << " " << i;
    }
  }
}

TEST(Generator, RareBehavioursAreFlaggedWithTheirObstacle) {
  int flagged = 0;
  std::map<std::string, int> kinds_seen;
  for (int i = 0; i < 120; ++i) {
    const auto kind = static_cast<generator::ScenarioKind>(i % 4);
    const auto g = generator::generate_scenario(kind, 500 + i, "ZAM_UAPTest-1_1_T-1");
    for (const auto& r : g.rare) {
      ++flagged;
      ++kinds_seen[r.behaviour];
      const bool present = std::any_of(g.scenario.obstacles.begin(), g.scenario.obstacles.end(),
                                       [&](const auto& o) { return o.id == r.obstacle_id; });
      EXPECT_TRUE(present) << r.behaviour << " of obstacle " << r.obstacle_id;
    }
  }
  EXPECT_GT(flagged, 10);
  EXPECT_GT(kinds_seen["hard_brake"], 0);
  EXPECT_GT(kinds_seen["stop_and_go"], 0);
}

std::vector<generator::GeneratedScenario> junctions(const generator::GeneratorConfig& c, int n, std::uint64_t seed0) {
  std::vector<generator::GeneratedScenario> out;
  for (int i = 0; i < n; ++i) {
    const auto kind = i % 2 == 0 ? generator::ScenarioKind::intersection : generator::ScenarioKind::tjunction;
    out.push_back(generator::generate_scenario(kind, seed0 + static_cast<std::uint64_t>(i), "ZAM_UAPTest-1_1_T-1", c));
  }
  return out;
}

/// The first step at which the witness's footprint overlaps obstacle `o`'s, or -1.
int witness_touches(const generator::GeneratedScenario& g, const scenario::Obstacle& o) {
  const auto& w = g.solution.trajectory.states;
  for (std::size_t j = 0; j < w.size(); ++j) {
    const auto st = o.state_at(static_cast<int>(j));
    if (!st) continue;
    core::State b;
    b.x = st->position.x();
    b.y = st->position.y();
    b.yaw = st->orientation;
    if (core::boxes_overlap(core::footprint(w[j], 4.508, 1.610), core::footprint(b, o.length(), o.width()))) {
      return static_cast<int>(j);
    }
  }
  return -1;
}

TEST(Generator, PriorityViolationsMakeTheWitnessYield) {
  // Every vehicle that may (probability 1) takes the junction late, while the witness holds it; the
  // witness, still able to stop, yields, and never touches the violator.
  generator::GeneratorConfig c;
  c.priority_violation_probability = 1.0;
  c.junction_goal_step_max = 170;
  int with_violation = 0;
  const int n = 24;
  for (const auto& g : junctions(c, n, 910000)) {
    ASSERT_LE(g.conflicts.size(), 1u) << "the witness yields once";
    if (g.conflicts.empty()) continue;
    ++with_violation;
    const auto& event = g.conflicts.front();
    EXPECT_EQ(event.behaviour, "priority_violation");
    const auto it = std::find_if(g.scenario.obstacles.begin(), g.scenario.obstacles.end(),
                                 [&](const auto& o) { return o.id == event.obstacle_id; });
    ASSERT_NE(it, g.scenario.obstacles.end()) << "the violator is written";
    const auto& w = g.solution.trajectory.states;
    const auto k = static_cast<std::size_t>(event.step);
    ASSERT_LT(k + 20, w.size());
    // The witness was moving when the violator went and brakes for it within 2 s.
    double slowest = w[k].v;
    for (std::size_t j = k; j < std::min(w.size(), k + 20); ++j) slowest = std::min(slowest, w[j].v);
    EXPECT_GT(w[k].v, 2.0) << g.scenario.benchmark_id;
    EXPECT_LT(slowest, 0.6 * w[k].v) << g.scenario.benchmark_id << ": the witness does not yield";
    // The violator drives off: 2 s later it is faster than when it went and 5 m further on.
    const auto at = [&](int step) { return it->state_at(step); };
    ASSERT_TRUE(at(event.step).has_value() && at(event.step + 20).has_value());
    EXPECT_GT(at(event.step + 20)->velocity, at(event.step)->velocity) << g.scenario.benchmark_id;
    EXPECT_GT((at(event.step + 20)->position - at(event.step)->position).norm(), 5.0) << g.scenario.benchmark_id;
    EXPECT_EQ(witness_touches(g, *it), -1) << g.scenario.benchmark_id << ": the witness touches the violator";
  }
  EXPECT_GE(with_violation, n / 4) << "violations should be common with probability 1";
}

class TurnsAcross : public ::testing::TestWithParam<bool> {};

TEST_P(TurnsAcross, KeepTheirSpeedAndTheWitnessYields) {
  // Every turning vehicle that may (probability 1), or the one placed for it (GetParam()), keeps
  // its speed to its stop line and turns across the witness's path while the witness holds the
  // junction: it is moving when it goes and turns, the witness (which knows) brakes for it and
  // never touches it.
  generator::GeneratorConfig c;
  (GetParam() ? c.turn_across_place_probability : c.turn_across_probability) = 1.0;
  c.junction_goal_step_max = 170;
  int with_turn = 0;
  const int n = 24;
  for (const auto& g : junctions(c, n, 920000)) {
    ASSERT_LE(g.conflicts.size(), 1u) << "the witness yields once";
    if (g.conflicts.empty()) continue;
    ++with_turn;
    const auto& event = g.conflicts.front();
    EXPECT_EQ(event.behaviour, "turn_across");
    const auto it = std::find_if(g.scenario.obstacles.begin(), g.scenario.obstacles.end(),
                                 [&](const auto& o) { return o.id == event.obstacle_id; });
    ASSERT_NE(it, g.scenario.obstacles.end()) << "the turning vehicle is written";
    const auto& w = g.solution.trajectory.states;
    const auto k = static_cast<std::size_t>(event.step);
    ASSERT_LT(k + 20, w.size());
    const auto at = [&](int step) { return it->state_at(step); };
    ASSERT_TRUE(at(event.step).has_value() && at(event.step + 20).has_value());
    // It is moving when it goes and turns: its heading changes by more than 0.5 rad within 6 s.
    EXPECT_GE(at(event.step)->velocity, c.turn_across_min_speed_mps - 0.5) << g.scenario.benchmark_id;
    double turned = 0.0;
    for (int j = event.step; j < event.step + 60; ++j) {
      if (const auto sj = at(j)) turned = std::max(turned, std::abs(core::wrap_angle(sj->orientation - at(event.step)->orientation)));
    }
    EXPECT_GT(turned, 0.5) << g.scenario.benchmark_id << ": it does not turn";
    // The witness was moving and slows down for it within 3 s (by how much depends on how far
    // ahead in time the turning vehicle is: up to turn_across_time_window_s).
    double slowest = w[k].v;
    for (std::size_t j = k; j < std::min(w.size(), k + 30); ++j) slowest = std::min(slowest, w[j].v);
    EXPECT_GT(w[k].v, 2.0) << g.scenario.benchmark_id;
    EXPECT_LT(slowest, 0.9 * w[k].v) << g.scenario.benchmark_id << ": the witness does not yield";
    EXPECT_EQ(witness_touches(g, *it), -1) << g.scenario.benchmark_id << ": the witness touches the turning vehicle";
  }
  EXPECT_GE(with_turn, n / 4) << "turns across should be common with probability 1";
}

INSTANTIATE_TEST_SUITE_P(Generator, TurnsAcross, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Placed" : "Drawn"; });

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The scenarios of `n` seeds from `seed0` on, generated with `c`: highways, or highways and merges in turn.
std::vector<generator::GeneratedScenario> parallel_roads(const generator::GeneratorConfig& c, int n, std::uint64_t seed0,
                                                         bool merges = true) {
  std::vector<generator::GeneratedScenario> out;
  for (int i = 0; i < n; ++i) {
    const auto kind = i % 2 == 0 || !merges ? generator::ScenarioKind::highway : generator::ScenarioKind::merge;
    out.push_back(generator::generate_scenario(kind, seed0 + static_cast<std::uint64_t>(i), "ZAM_UAPTest-1_1_T-1", c));
  }
  return out;
}

int with_conflict(const std::vector<generator::GeneratedScenario>& gs, const std::string& behaviour) {
  return static_cast<int>(std::count_if(gs.begin(), gs.end(), [&](const auto& g) {
    return std::any_of(g.conflicts.begin(), g.conflicts.end(), [&](const auto& e) { return e.behaviour == behaviour; });
  }));
}

TEST(Generator, GapCutInsEndAheadOfTheWitnessInItsLaneAndBrake) {
  generator::GeneratorConfig c;
  c.gap_cut_in_probability = 1.0;
  const auto gs = parallel_roads(c, 24, 930000);
  for (const auto& g : gs) {
    ASSERT_LE(g.conflicts.size(), 1u) << "one cut-in per scenario";
    if (g.conflicts.empty()) continue;
    const auto& event = g.conflicts.front();
    EXPECT_EQ(event.behaviour, "gap_cut_in");
    const auto it = std::find_if(g.scenario.obstacles.begin(), g.scenario.obstacles.end(),
                                 [&](const auto& o) { return o.id == event.obstacle_id; });
    ASSERT_NE(it, g.scenario.obstacles.end()) << "the cutter is written";
    const auto& w = g.solution.trajectory.states;
    const int k = event.step, done = event.step + static_cast<int>(std::lround(c.gap_cut_in_duration_s / 0.1));
    ASSERT_LT(static_cast<std::size_t>(done), w.size()) << g.scenario.benchmark_id;
    const auto rel = [&](int step) {  // the cutter in the witness's frame: (ahead, left)
      const auto o = it->state_at(step);
      EXPECT_TRUE(o.has_value()) << g.scenario.benchmark_id << " step " << step;
      const core::State& s = w[static_cast<std::size_t>(step)];
      const core::Vec2 d = o->position - core::Vec2(s.x, s.y);
      return core::Vec2(d.x() * std::cos(s.yaw) + d.y() * std::sin(s.yaw), -d.x() * std::sin(s.yaw) + d.y() * std::cos(s.yaw));
    };
    // Beside the witness, a lane over, a little ahead when it starts; in its lane, ahead, when done.
    const core::Vec2 before = rel(k), after = rel(done);
    EXPECT_GT(std::abs(before.y()), 2.5) << g.scenario.benchmark_id;
    EXPECT_GT(before.x(), 0.0) << g.scenario.benchmark_id;
    EXPECT_LT(before.x(), 4.5 + c.gap_cut_in_gap_max_m + 0.5) << g.scenario.benchmark_id;
    EXPECT_LT(std::abs(after.y()), 0.6) << g.scenario.benchmark_id;
    EXPECT_GT(after.x(), 0.0) << g.scenario.benchmark_id;
    // It brakes from halfway through, for gap_cut_in_brake_s, by gap_cut_in_brake_mps2 (less its noise).
    const int from = k + static_cast<int>(std::lround(0.5 * c.gap_cut_in_duration_s / 0.1));
    const auto v0 = it->state_at(from), v1 = it->state_at(from + static_cast<int>(std::lround(c.gap_cut_in_brake_s / 0.1)));
    ASSERT_TRUE(v0.has_value() && v1.has_value());
    EXPECT_LT(v1->velocity, std::max(0.5, v0->velocity - 0.6 * c.gap_cut_in_brake_mps2 * c.gap_cut_in_brake_s)) << g.scenario.benchmark_id;
  }
  // On highways (a merge's witness mostly starts on the ramp: no cut-in there) most have one.
  EXPECT_GE(with_conflict(parallel_roads(c, 24, 930100, false), "gap_cut_in"), 12) << "with probability 1";
}

TEST(Generator, GapCutInsComeWithTheirProbability) {
  generator::GeneratorConfig c;
  c.gap_cut_in_probability = 0.5;
  const auto half = with_conflict(parallel_roads(c, 60, 940000, false), "gap_cut_in");
  c.gap_cut_in_probability = 1.0;
  const auto all = with_conflict(parallel_roads(c, 60, 940000, false), "gap_cut_in");
  // the share of scenarios where one can happen (all / 60) times the probability, within binomial noise
  EXPECT_NEAR(static_cast<double>(half), 0.5 * all, 3.0 * std::sqrt(0.25 * all) + 1.0) << half << " of " << all;
  EXPECT_EQ(with_conflict(parallel_roads(generator::GeneratorConfig{}, 20, 940000), "gap_cut_in"), 0);
}

TEST(Generator, TurnsAcrossComeWithTheirProbability) {
  generator::GeneratorConfig c;
  c.junction_goal_step_max = 170;
  c.turn_across_probability = 0.5;
  const auto half = with_conflict(junctions(c, 60, 950000), "turn_across");
  c.turn_across_probability = 1.0;
  const auto all = with_conflict(junctions(c, 60, 950000), "turn_across");
  EXPECT_GE(all, 15) << "with probability 1";
  // The share of scenarios where one can happen (all / 60) times the probability, within binomial
  // noise; a scenario with several vehicles that could turn across gets one a little more often.
  EXPECT_NEAR(static_cast<double>(half), 0.5 * all, 3.0 * std::sqrt(0.25 * all) + 1.0) << half << " of " << all;
  EXPECT_EQ(with_conflict(junctions(generator::GeneratorConfig{}, 20, 950000), "turn_across"), 0);
}

TEST(Generator, PlacedTurnsAcrossComeWithTheirProbability) {
  generator::GeneratorConfig c;
  c.junction_goal_step_max = 170;
  c.turn_across_place_probability = 0.5;
  const auto half = with_conflict(junctions(c, 60, 960000), "turn_across");
  c.turn_across_place_probability = 1.0;
  const auto all = with_conflict(junctions(c, 60, 960000), "turn_across");
  EXPECT_GE(all, 30) << "placed with probability 1, most scenarios get one";
  EXPECT_NEAR(static_cast<double>(half), 0.5 * all, 3.0 * std::sqrt(0.25 * all) + 1.0) << half << " of " << all;
}

TEST(Generator, ViolationParametersAreInertWhileTheProbabilityIsZero) {
  // The defaults (probabilities 0) draw nothing for violations or cut-ins: their other keys change nothing.
  generator::GeneratorConfig c;
  c.violation_margin_max_m = 20.0;
  c.violation_witness_decel_mps2 = 8.0;
  c.violation_accel_mps2 = 5.0;
  c.gap_cut_in_gap_max_m = 30.0;
  c.gap_cut_in_brake_mps2 = 8.0;
  c.gap_cut_in_earliest_step = 5;
  c.turn_across_time_window_s = 3.0;
  c.turn_across_yield_decel_mps2 = 1.0;
  c.turn_across_min_speed_mps = 1.0;
  for (const auto kind : {generator::ScenarioKind::intersection, generator::ScenarioKind::tjunction,
                          generator::ScenarioKind::highway, generator::ScenarioKind::merge}) {
    const auto a = generator::generate_scenario(kind, 4242, "ZAM_UAPTest-1_1_T-1");
    const auto b = generator::generate_scenario(kind, 4242, "ZAM_UAPTest-1_1_T-1", c);
    EXPECT_EQ(scenario::write_scenario_string(a.scenario), scenario::write_scenario_string(b.scenario));
    EXPECT_TRUE(a.conflicts.empty());
  }
}

TEST(Generator, ATestSplitShiftChangesTheTestSplitOnly) {
  const auto dir = std::filesystem::temp_directory_path() / ("uap_generator_shift_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto file = dir / "shift.yaml";
  std::ofstream(file) << "generator:\n  test_split:\n    lane_width_m: 3.0\n    urban_speed_min_mps: 14.0\n"
                         "    urban_speed_max_mps: 17.0\n";
  generator::DatasetRequest req;
  req.count = 10;
  req.seed = 3;
  req.config = generator::load_generator_config(file);
  ASSERT_EQ(req.config.test_split_overrides.size(), 3u);
  EXPECT_DOUBLE_EQ(req.config.lane_width_m, 3.5) << "the other splits keep the default";
  req.out = dir / "shifted";
  const auto shifted = generator::generate_dataset(req, nullptr);
  req.config = generator::GeneratorConfig{};
  req.out = dir / "plain";
  (void)generator::generate_dataset(req, nullptr);
  int tests = 0;
  for (const auto& e : shifted) {
    const auto sc = scenario::read_scenario(dir / "shifted" / e.file);
    const auto& l = sc.lanelets.begin()->second;
    const double width = (l.left_bound.front() - l.right_bound.front()).norm();
    const bool same = read_file(dir / "shifted" / e.file) == read_file(dir / "plain" / e.file);
    if (e.split == "test") {
      ++tests;
      EXPECT_NEAR(width, 3.0, 0.01) << e.file;
      EXPECT_FALSE(same) << e.file;
    } else {
      EXPECT_NEAR(width, 3.5, 0.01) << e.file << " (" << e.split << ")";
      EXPECT_TRUE(same) << e.file << " (" << e.split << ")";
    }
  }
  EXPECT_EQ(tests, 2);
  const std::string split = read_file(dir / "shifted" / "split.json");
  EXPECT_NE(split.find("\"test_split_overrides\""), std::string::npos) << split;
  EXPECT_NE(split.find("\"lane_width_m\": 3.0"), std::string::npos) << split;
  EXPECT_EQ(read_file(dir / "plain" / "split.json").find("test_split"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Generator, ABadTestSplitNamesTheFileAndTheKey) {
  const auto file = std::filesystem::temp_directory_path() / ("uap_generator_bad_shift_" + std::to_string(::getpid()) + ".yaml");
  for (const auto& [body, needle] : std::vector<std::pair<std::string, std::string>>{
           {"  test_split:\n    lane_widht_m: 3.0\n", "lane_widht_m"},
           {"  test_split:\n    goal_step_min: 55.5\n", "goal_step_min"},
           {"  test_split:\n    gap_cut_in_probability: 2.0\n", "gap_cut_in_probability"},
           {"  test_split:\n    lane_width_m: .nan\n", "lane_width_m"},
           {"  test_split: 3\n", "test_split"}}) {
    std::ofstream(file) << "generator:\n" << body;
    try {
      (void)generator::load_generator_config(file);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("test_split"), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove(file);
}

TEST(Generator, SplitIsThreeToOneToOne) {
  const auto s = generator::dataset_splits(2000, 9);
  std::map<std::string, int> n;
  for (const auto& x : s) ++n[x];
  EXPECT_EQ(n["train"], 1200);
  EXPECT_EQ(n["validation"], 400);
  EXPECT_EQ(n["test"], 400);
  EXPECT_EQ(generator::dataset_splits(2000, 9), s);
  EXPECT_NE(generator::dataset_splits(2000, 10), s);
}

TEST(Generator, ConfigFileEqualsTheDefaults) {
  const auto c = generator::load_generator_config(std::filesystem::path(UAP_GENERATOR_SOURCE_DIR) / "config" / "generator.yaml");
  const generator::GeneratorConfig d;
  EXPECT_EQ(c.goal_step_min, d.goal_step_min);
  EXPECT_EQ(c.goal_step_max, d.goal_step_max);
  EXPECT_EQ(c.max_attempts, d.max_attempts);
  EXPECT_DOUBLE_EQ(c.rare_behaviour_rate, d.rare_behaviour_rate);
  EXPECT_DOUBLE_EQ(c.accel_noise_sigma_mps2, d.accel_noise_sigma_mps2);
  EXPECT_DOUBLE_EQ(c.highway_length_m, d.highway_length_m);
  EXPECT_DOUBLE_EQ(c.idm_comfort_decel_mps2, d.idm_comfort_decel_mps2);
  EXPECT_DOUBLE_EQ(c.turn_left_probability, d.turn_left_probability);
  EXPECT_DOUBLE_EQ(c.priority_violation_probability, d.priority_violation_probability);
  EXPECT_DOUBLE_EQ(c.violation_witness_decel_mps2, d.violation_witness_decel_mps2);
  EXPECT_DOUBLE_EQ(c.violation_margin_max_m, d.violation_margin_max_m);
  EXPECT_DOUBLE_EQ(c.gap_cut_in_probability, d.gap_cut_in_probability);
  EXPECT_DOUBLE_EQ(c.turn_across_probability, d.turn_across_probability);
  EXPECT_DOUBLE_EQ(c.turn_across_time_window_s, d.turn_across_time_window_s);
  EXPECT_DOUBLE_EQ(c.turn_across_yield_decel_mps2, d.turn_across_yield_decel_mps2);
  EXPECT_DOUBLE_EQ(c.turn_across_min_speed_mps, d.turn_across_min_speed_mps);
  EXPECT_DOUBLE_EQ(c.turn_across_place_probability, d.turn_across_place_probability);
  EXPECT_EQ(c.gap_cut_in_earliest_step, d.gap_cut_in_earliest_step);
  EXPECT_EQ(c.gap_cut_in_latest_step, d.gap_cut_in_latest_step);
  EXPECT_DOUBLE_EQ(c.gap_cut_in_gap_min_m, d.gap_cut_in_gap_min_m);
  EXPECT_DOUBLE_EQ(c.gap_cut_in_gap_max_m, d.gap_cut_in_gap_max_m);
  EXPECT_DOUBLE_EQ(c.gap_cut_in_max_dv_mps, d.gap_cut_in_max_dv_mps);
  EXPECT_DOUBLE_EQ(c.gap_cut_in_duration_s, d.gap_cut_in_duration_s);
  EXPECT_DOUBLE_EQ(c.gap_cut_in_brake_mps2, d.gap_cut_in_brake_mps2);
  EXPECT_DOUBLE_EQ(c.gap_cut_in_brake_s, d.gap_cut_in_brake_s);
}

TEST(Generator, AViolationProbabilityOutsideZeroToOneNamesTheFileAndKey) {
  const auto file = std::filesystem::temp_directory_path() / "uap_generator_bad_probability.yaml";
  std::ofstream(file) << "generator:\n  priority_violation_probability: 1.5\n";
  try {
    (void)generator::load_generator_config(file);
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("priority_violation_probability"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}

TEST(Generator, BadKindIsAnError) {
  EXPECT_THROW((void)generator::parse_kinds("highway,roundabout"), std::invalid_argument);
  EXPECT_EQ(generator::parse_kinds("merge, tjunction").size(), 2u);
}

}  // namespace
