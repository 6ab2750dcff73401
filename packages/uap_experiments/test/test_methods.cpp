// The first closed-loop methods (issue: sampling planner): cv and oracle on freshly generated
// scenarios through the whole product (generator -> methods.yaml -> predictor -> risk -> planner ->
// closed loop -> metrics). Prints both tables; the oracle must reach SR >= 0.95 (below that the
// planner, not the prediction, fails).
#include "uap_scenario/io.hpp"
#include "uap_experiments/evaluation.hpp"
#include "uap_generator/generator.hpp"
#include "uap_sim/methods.hpp"
#include "uap_experiments/metrics.hpp"
#include "uap_sim/oracle.hpp"
#include "uap_sim/perception.hpp"
#include "uap_sim/refined_planner.hpp"


#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
namespace sim = uap::sim;
namespace experiments = uap::experiments;
namespace generator = uap::generator;
namespace scenario = uap::scenario;
namespace core = uap::core;

namespace {

fs::path methods_file() { return fs::path(UAP_REPO_ROOT) / "scenarios/experiments/methods.yaml"; }

/// Generates `count` scenarios into a fresh folder and returns their files (not the solutions), sorted.
std::vector<fs::path> fresh_scenarios(const fs::path& dir, int count, std::uint64_t seed) {
  fs::remove_all(dir);
  generator::DatasetRequest gen;
  gen.out = dir;
  gen.count = count;
  gen.seed = seed;
  gen.jobs = 2;
  (void)generator::generate_dataset(gen, nullptr);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto name = e.path().filename().string();
    if (e.path().extension() == ".xml" && name.find(".solution.") == std::string::npos) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST(Methods, CvAndOracleAreDefinedWithTheSamplingPlanner) {
  const auto reg = sim::MethodRegistry::load(methods_file());
  for (const char* name : {"cv", "oracle"}) {
    const auto& m = reg.spec(name);
    EXPECT_EQ(m.planner, "sampling") << name;
    EXPECT_EQ(m.risk, "sau") << name;
  }
  EXPECT_EQ(reg.spec("cv").predictor, "cv");
  EXPECT_EQ(reg.spec("oracle").predictor, "oracle");
}

TEST(Methods, OracleReturnsTheRecordedFuture) {
  const auto g = generator::generate_scenario(generator::ScenarioKind::highway, 77, "ZAM_UAPTest-1_1_T-1");
  const auto& sc = g.scenario;
  sim::OraclePredictor oracle(sc);
  const auto set = oracle.predict_all(1.0, 30, 0.1);
  ASSERT_FALSE(set.obstacles.empty());
  for (const auto& p : set.obstacles) {
    const auto it = std::find_if(sc.obstacles.begin(), sc.obstacles.end(), [&](const auto& x) { return x.id == p.obstacle_id(); });
    ASSERT_NE(it, sc.obstacles.end()) << "predicted obstacle " << p.obstacle_id() << " is not in the scenario";
    const auto* o = &*it;
    for (int t = 0; t < 30; ++t) {
      const auto s = o->state_at(11 + t);
      if (!s) break;
      EXPECT_NEAR((p.at(0, 0, t).mean - s->position).norm(), 0.0, 1e-12);
    }
  }
}

TEST(Methods, OracleDrivesAnObstacleOnPastTheEndOfItsRecording) {
  auto g = generator::generate_scenario(generator::ScenarioKind::highway, 77, "ZAM_UAPTest-1_1_T-1");
  auto& sc = g.scenario;
  const auto moving = std::find_if(sc.obstacles.begin(), sc.obstacles.end(), [](const scenario::Obstacle& o) {
    return o.role == scenario::ObstacleRole::dynamic_obstacle && o.initial_state && o.initial_state->velocity > 1.0 &&
           o.trajectory.size() > 40;
  });
  ASSERT_NE(moving, sc.obstacles.end());
  // The recording ends at step 15: the prediction from step 10 holds 5 recorded steps, then the
  // last recorded velocity (the obstacle leaves the map; a standing phantom would block the road).
  moving->trajectory.resize(15);
  ASSERT_EQ(moving->last_step(), 15);
  const scenario::ObstacleState last = *moving->state_at(15);
  sim::OraclePredictor oracle(sc);
  const auto set = oracle.predict_all(1.0, 30, 0.1);
  const auto p = std::find_if(set.obstacles.begin(), set.obstacles.end(),
                              [&](const core::ObstaclePrediction& x) { return x.obstacle_id() == moving->id; });
  ASSERT_NE(p, set.obstacles.end());
  const core::Vec2 u(std::cos(last.orientation), std::sin(last.orientation));
  for (int t = 0; t < 30; ++t) {
    const int step = 11 + t;
    const core::Vec2 want = step <= 15 ? moving->state_at(step)->position
                                       : core::Vec2(last.position + last.velocity * 0.1 * (step - 15) * u);
    EXPECT_NEAR((p->at(0, 0, t).mean - want).norm(), 0.0, 1e-9) << "step " << step;
  }
  EXPECT_GT((p->at(0, 0, 29).mean - last.position).norm(), 20.0 * 0.1 * last.velocity);
}

TEST(Methods, OracleReachesSr95OnFreshScenariosAndTablesArePrinted) {
  const fs::path dir = fs::temp_directory_path() / ("uap_methods_" + std::to_string(::getpid()));
  experiments::EvaluationRequest req;
  req.scenarios = fresh_scenarios(dir, 200, 90210);  // not the default suite's seed
  ASSERT_EQ(req.scenarios.size(), 200u);
  req.methods = {"cv", "oracle"};
  req.jobs = 2;
  req.methods_file = methods_file();
  req.progress = false;
  const auto out = experiments::evaluate(req, std::cerr);
  const auto summaries = experiments::summarize(out.results, out.steps);
  std::ostringstream table;
  experiments::write_summary_markdown(table, summaries);
  std::cout << "\n" << table.str() << "\n";
  for (const auto& r : out.results) {
    if (r.outcome != "success") std::cout << r.method << " " << r.file << ": " << r.outcome << " at step " << r.outcome_step << "\n";
  }
  ASSERT_EQ(summaries.size(), 2u);
  for (const auto& s : summaries) {
    EXPECT_EQ(s.errors, 0) << s.method;
    if (s.method == "oracle") {
      EXPECT_GE(s.sr, 0.95) << "the oracle knows the future: failures are the planner's";
    }
  }
  fs::remove_all(dir);
}

TEST(Methods, AStartInCollisionIsSkippedWithItsReason) {
  auto g = generator::generate_scenario(generator::ScenarioKind::highway, 78, "ZAM_UAPTest-2_1_T-1");
  auto& sc = g.scenario;
  ASSERT_FALSE(sc.obstacles.empty());
  auto& o = sc.obstacles.front();
  o.initial_state->time_step = sc.planning_problems.front().initial_state.time_step;
  o.initial_state->position = sc.planning_problems.front().initial_state.position;
  // Across the ego (not a copy of it, which the closed loop drops with a note).
  o.initial_state->orientation = sc.planning_problems.front().initial_state.orientation + 1.5;
  o.trajectory.clear();
  const fs::path file = fs::temp_directory_path() / ("uap_skip_" + std::to_string(::getpid()) + ".xml");
  uap::scenario::write_scenario(sc, file);
  const auto reg = sim::MethodRegistry::load(methods_file());
  const auto r = experiments::evaluate_one(file, reg.spec("cv"), "", sim::perception_preset("ideal"));
  EXPECT_EQ(r.outcome, "skipped");
  EXPECT_NE(r.error.find("overlaps obstacle " + std::to_string(o.id)), std::string::npos) << r.error;
  // The same obstacle along the ego's heading is a recording of the ego: dropped, run, noted.
  o.initial_state->orientation = sc.planning_problems.front().initial_state.orientation;
  uap::scenario::write_scenario(sc, file);
  const auto d = experiments::evaluate_one(file, reg.spec("cv"), "", sim::perception_preset("ideal"));
  EXPECT_NE(d.outcome, "skipped") << d.error;
  EXPECT_NE(d.note.find("obstacle " + std::to_string(o.id) + " duplicates the ego's initial state"), std::string::npos)
      << d.note;
  fs::remove(file);
}

TEST(Methods, ComfortCostCountsJerkAndSteeringRateFromTheEgo) {
  // 10 steps at a = 1 m/s^2 from an ego at a = 0: one jerk of 10 m/s^3, mean 1; curvature 0.01 1/m
  // from an ego at 0: one steering-angle step of atan(L 0.01), mean over 10 steps
  uap::core::State ego;
  ego.v = 5.0;
  uap::core::Trajectory t;
  t.dt_s = 0.1;
  for (int k = 0; k <= 10; ++k) {
    uap::core::State s = ego;
    s.v = 5.0 + 0.1 * k;
    s.curvature = k == 0 ? 0.0 : 0.01;
    t.states.push_back(s);
  }
  const double L = 2.5;
  uap::refiner::ComparisonConfig w;
  w.k_jerk = 2.0;
  w.k_steering_rate = 0.0;
  EXPECT_NEAR(sim::comfort_cost(t, ego, L, w), 2.0 * 1.0, 1e-9);
  w.k_jerk = 0.0;
  w.k_steering_rate = 3.0;
  EXPECT_NEAR(sim::comfort_cost(t, ego, L, w), 3.0 * std::atan(L * 0.01) / 0.1 / 10.0, 1e-9);
  ego.a = 1.0;  // already accelerating: no jerk
  w.k_jerk = 2.0;
  w.k_steering_rate = 0.0;
  EXPECT_NEAR(sim::comfort_cost(t, ego, L, w), 0.0, 1e-9);
}

TEST(Methods, TheRefinedPlannerRunsAnyMethodAndNamesEveryFallback) {
  const fs::path dir = fs::temp_directory_path() / ("uap_refined_" + std::to_string(::getpid()));
  const auto reg = sim::MethodRegistry::load(methods_file());
  int planned = 0;
  for (const auto& file : fresh_scenarios(dir, 4, 4242)) {
    const auto r = experiments::evaluate_one(file, reg.spec("cv"), "refined", sim::perception_preset("ideal"));
    ASSERT_NE(r.outcome, "error") << r.error;
    EXPECT_EQ(r.planner, "refined");
    planned += r.steps;
    std::map<std::string, int> reasons;
    experiments::add_counts(r.fallback_reasons, reasons);
    int counted = 0;
    for (const auto& [why, n] : reasons) {
      counted += n;
      EXPECT_TRUE(why == "nlp_failed" || why == "cpu_limit" || why == "worse_than_sampled" ||
                  why == "riskier_than_sampled" || why == "closer_than_sampled" || why == "overlaps_prediction" ||
                  why == "goal_window_within_horizon" || why.rfind("infeasible_after_check/", 0) == 0 ||
                  why.rfind("no_valid_candidate", 0) == 0)
          << why;
    }
    EXPECT_EQ(counted, r.fallback_steps);
  }
  EXPECT_GT(planned, 0);
  fs::remove_all(dir);
}

// Issue 18 item 8: on ZAM_Tjunction-1_1_T-1 the refined planner drove into the traffic the sampling
// planner avoids (the refinement hugged the predicted cars, whose tiny oracle covariance gives
// both plans ~0 risk, and the lattice found nothing valid from there). Refinements that come
// closer than the sampled plan, or carry more risk, are now refused.
TEST(Methods, TheRefinedPlannerIsNotLessSafeOnTheRealTJunction) {
  const fs::path file = fs::path(UAP_REPO_ROOT) / "../shared/scenarios/commonroad/ZAM_Tjunction-1_1_T-1.xml";
  if (!fs::exists(file)) GTEST_SKIP() << file << " (../shared) is not here";
  const auto reg = sim::MethodRegistry::load(methods_file());
  for (const char* method : {"cv", "oracle"}) {
    const auto sampled = experiments::evaluate_one(file, reg.spec(method), "sampling", sim::perception_preset("ideal"));
    const auto refined = experiments::evaluate_one(file, reg.spec(method), "refined", sim::perception_preset("ideal"));
    ASSERT_EQ(sampled.outcome, "success") << method << ": " << sampled.failure_cause;
    EXPECT_EQ(refined.outcome, "success") << method << ": " << refined.failure_cause;
    std::map<std::string, int> reasons;
    experiments::add_counts(refined.fallback_reasons, reasons);
    EXPECT_GT(reasons["closer_than_sampled"] + reasons["riskier_than_sampled"], 0) << method << ": the guard never fired";
  }
}

// Issue 18 item 8, session 12: on the OSC overtaking scenario the refined planner (oracle) moved
// the ego 0.1 m toward the overtaking car; from there no lattice candidate passed the collision
// check, the planner fell back to the sampled selection and the car hit the ego two steps later
// (sampling alone: success). The rest of the last refined trajectory is now tried first.
TEST(Methods, TheRefinedPlannerKeepsItsOwnEscapeOnTheRealOvertaking) {
  const fs::path file =
      fs::path(UAP_REPO_ROOT) / "../shared/scenarios/commonroad/ZAM_OpenDrive-1__OSC_Overtake-1_1_T-1.xml";
  if (!fs::exists(file)) GTEST_SKIP() << file << " (../shared) is not here";
  const auto reg = sim::MethodRegistry::load(methods_file());
  const auto sampled = experiments::evaluate_one(file, reg.spec("oracle"), "sampling", sim::perception_preset("ideal"));
  const auto refined = experiments::evaluate_one(file, reg.spec("oracle"), "refined", sim::perception_preset("ideal"));
  ASSERT_EQ(sampled.outcome, "success") << sampled.failure_cause;
  EXPECT_EQ(refined.outcome, "success") << refined.failure_cause << " at step " << refined.outcome_step;
}

// Session 13: the DEU_test_* files put the ego's centre on the map's first edge. They were
// skipped ("the initial footprint leaves the drivable area"); the entered lanelet now has an apron
// behind its entry edge (scenario::drivable_area with the start footprint).
TEST(Methods, AStartOnTheMapsFirstEdgeIsPlannedNotSkipped) {
  const fs::path file = fs::path(UAP_REPO_ROOT) / "../shared/scenarios/commonroad/DEU_test_safe_distance.xml";
  if (!fs::exists(file)) GTEST_SKIP() << file << " (../shared) is not here";
  const auto reg = sim::MethodRegistry::load(methods_file());
  const auto r = experiments::evaluate_one(file, reg.spec("cv"), "sampling", sim::perception_preset("ideal"));
  EXPECT_EQ(r.outcome, "success") << r.error << r.failure_cause;
}

// ZAM_Zip-2_1_T-1's planning problem has no goal state at all: skipped with that reason (it was a
// timeout no planner could avoid).
TEST(Methods, AProblemWithoutAGoalStateIsSkippedWithTheReason) {
  const fs::path file = fs::path(UAP_REPO_ROOT) / "../shared/scenarios/commonroad/ZAM_Zip-2_1_T-1.xml";
  if (!fs::exists(file)) GTEST_SKIP() << file << " (../shared) is not here";
  const auto reg = sim::MethodRegistry::load(methods_file());
  const auto r = experiments::evaluate_one(file, reg.spec("cv"), "sampling", sim::perception_preset("ideal"));
  EXPECT_EQ(r.outcome, "skipped");
  EXPECT_NE(r.error.find("planning problem 35: no goal state"), std::string::npos) << r.error;
}

// Session 13: DEU_Test-1_1_T-1 has a parked car 33 m ahead of an ego at 20 m/s and the goal lanelet
// beyond it in the window 3.5-4 s. Every lateral row reached its offset only at the 3 s horizon, so
// no candidate at speed cleared the car and the ego braked to 8 m/s (timeout). The short lateral
// rows (goal_directed: 4 rows at 1.5 s) swerve in time.
TEST(Methods, AParkedCarAheadIsPassedAtSpeedWithTheShortLateralRows) {
  const fs::path file = fs::path(UAP_REPO_ROOT) / "../shared/scenarios/commonroad/DEU_Test-1_1_T-1.xml";
  if (!fs::exists(file)) GTEST_SKIP() << file << " (../shared) is not here";
  const auto reg = sim::MethodRegistry::load(methods_file());
  const auto with_rows = experiments::evaluate_one(file, reg.spec("oracle"), "sampling", sim::perception_preset("ideal"));
  EXPECT_EQ(with_rows.outcome, "success") << with_rows.failure_cause;

  const fs::path dir = fs::temp_directory_path() / ("uap_short_rows_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "no_short_rows.yaml")
      << "sampling_planner:\n  preset: goal_directed\n  sampling:\n    short_lateral_offsets: 0\n";
  sim::MethodSpec without = reg.spec("oracle");
  without.params["planner_config"] = (dir / "no_short_rows.yaml").string();
  const auto without_rows = experiments::evaluate_one(file, without, "sampling", sim::perception_preset("ideal"));
  fs::remove_all(dir);
  EXPECT_NE(without_rows.outcome, "success") << "the scene no longer needs the short rows";
}

namespace {

/// A 4 m x 2 m car predicted at t0 = 1 s for 3 steps of 0.1 s at means x0 + vx t, y (t = 0, 1, 2),
/// and an ego trajectory of 4 states from t0 at x = ex0 + evx k.
struct PredictedPair {
  uap::core::PredictionSet ps;
  uap::core::Trajectory tr;
};
PredictedPair predicted_pair(double x0, double vx, double y, double ex0, double evx) {
  PredictedPair p;
  p.ps.t0_s = 1.0;
  p.ps.dt_s = 0.1;
  uap::core::ObstaclePrediction o(7, uap::core::ObstacleType::car, 4.0, 2.0, 1, 1, 3);
  o.set_weight(0, 0, 1.0);
  o.set_initial_heading(0.0);
  for (int t = 0; t < 3; ++t) o.at(0, 0, t).mean = uap::core::Vec2(x0 + vx * t, y);
  p.ps.obstacles.push_back(o);
  p.tr.dt_s = 0.1;
  for (int k = 0; k <= 3; ++k) {
    uap::core::State s;
    s.t_s = 1.0 + 0.1 * k;
    s.x = ex0 + evx * k;
    p.tr.states.push_back(s);
  }
  return p;
}

}  // namespace

TEST(Methods, OverlapsPredictionMeetsTheObstaclesBoxAtTheSameStep) {
  // The car beside the ego's path (y = 2.4), the ego (8 .. 14) closing in on it from behind.
  auto [ps, tr] = predicted_pair(10.0, 1.0, 2.4, 8.0, 2.0);
  // Lateral gap between the boxes: 2.4 - (1.0 + 0.9) = 0.5 m (ego 4.5 x 1.8).
  EXPECT_FALSE(sim::overlaps_prediction(tr, ps, 4.5, 1.8, 0.2));
  EXPECT_TRUE(sim::overlaps_prediction(tr, ps, 4.5, 1.8, 0.6));
  // Drifting 0.4 m toward it at the last step (t0 + 0.3, prediction step 2) closes the gap.
  tr.states[3].y = 0.4;
  EXPECT_TRUE(sim::overlaps_prediction(tr, ps, 4.5, 1.8, 0.2));
  // The same drift at a time the prediction does not cover counts for nothing.
  for (auto& s : tr.states) s.t_s += 1.0;
  EXPECT_FALSE(sim::overlaps_prediction(tr, ps, 4.5, 1.8, 0.2));
}

TEST(Methods, PredictionClearanceIsTheGapToThePredictedMeansAtTheSameSteps) {
  // means 20, 18, 16 at t0 + 0.1 .. 0.3; the ego at 0 .. 3
  auto [ps, tr] = predicted_pair(20.0, -2.0, 0.0, 0.0, 1.0);
  // closest at k = 3: 16 - 3 = 13 m between centres, minus (4.5 + 4) / 2
  EXPECT_NEAR(sim::prediction_clearance(tr, ps, 4.5), 13.0 - 4.25, 1e-9);
  ps.obstacles.clear();
  EXPECT_TRUE(std::isinf(sim::prediction_clearance(tr, ps, 4.5)));
}

/// The shipped methods file with `method`'s refiner given a CPU-time budget no solve reaches. The
/// refiner stops Ipopt at 0.15 s of CPU time by default; on a slow build (the sanitizers') a solve
/// near that budget ends differently from run to run, and then the runs differ for a reason that
/// is not the one under test.
fs::path methods_without_cpu_budget(const fs::path& dir, const std::string& method) {
  std::ifstream in(fs::path(UAP_REPO_ROOT) / "packages/uap_refiner/config/refiner.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string refiner = text.str();
  const std::string key = "max_cpu_time_s: 0.0";
  const std::size_t at = refiner.find(key);
  if (at == std::string::npos) throw std::runtime_error("refiner.yaml: no '" + key + "'");
  refiner.replace(at, key.size(), "max_cpu_time_s: 1000.0");
  fs::create_directories(dir);
  std::ofstream(dir / "refiner.yaml") << refiner;
  YAML::Node methods = YAML::LoadFile(methods_file().string());
  methods["methods"][method]["refiner_config"] = (dir / "refiner.yaml").string();
  std::ofstream(dir / "methods.yaml") << YAML::Dump(methods) << '\n';
  return dir / "methods.yaml";
}

TEST(Methods, SharedPredictionsChangeNoResultAndCountTheirComputeTime) {
  // Two methods on one model (different risk models) and one of them with both planners: with
  // the memo, one worker runs every run of a scenario and the later runs reuse the first one's
  // predictions. Every result but the measured times must equal the runs without it, with one
  // and with two workers, and the reused predictions are charged what they cost.
  const fs::path dir = fs::temp_directory_path() / ("uap_shared_" + std::to_string(::getpid()));
  experiments::EvaluationRequest req;
  req.scenarios = fresh_scenarios(dir, 4, 31337);
  req.runs = {{"sau_lau_wr", "sampling"}, {"sau_lau_maxr", "sampling"}, {"sau_lau_maxr", "refined"}};
  req.methods_file = methods_without_cpu_budget(dir / "methods", "sau_lau_maxr");
  req.progress = false;
  const auto without = [&] {
    experiments::EvaluationRequest r = req;
    r.share_predictions = false;
    return experiments::evaluate(r, std::cerr);
  }();
  const auto results_file = [](const std::vector<experiments::ScenarioResult>& rs) {
    // results.csv without its two measured columns (plan_ms_mean, plan_ms_max)
    std::ostringstream csv;
    experiments::write_results_csv(csv, rs);
    std::istringstream in(csv.str());
    std::string out;
    for (std::string line; std::getline(in, line);) {
      int field = 0;
      for (const char ch : line) {
        if (ch == ',') ++field;
        if (field != 11 && field != 12) out += ch;
      }
      out += '\n';
    }
    return out;
  };
  for (const int jobs : {1, 2}) {
    experiments::EvaluationRequest r = req;
    r.jobs = jobs;
    const auto shared = experiments::evaluate(r, std::cerr);
    ASSERT_EQ(shared.results.size(), without.results.size());
    for (const auto& a : shared.results) EXPECT_NE(a.outcome, "error") << a.error;
    EXPECT_EQ(results_file(shared.results), results_file(without.results)) << "jobs " << jobs;
    if (jobs > 1) continue;  // workers hand their results over as CSV text: compared as such
    for (std::size_t i = 0; i < shared.results.size(); ++i) {
      const auto& a = shared.results[i];
      const auto& b = without.results[i];
      const std::string what = a.method + " " + a.planner + " " + a.file;
      EXPECT_EQ(a.outcome_step, b.outcome_step) << what;
      EXPECT_EQ(a.mean_speed_mps, b.mean_speed_mps) << what;
      EXPECT_EQ(a.mean_abs_jerk_mps3, b.mean_abs_jerk_mps3) << what;
      EXPECT_EQ(a.mean_abs_steering_rate_radps, b.mean_abs_steering_rate_radps) << what;
    }
  }
  // The memo itself: the second method's run of a scenario computes nothing new.
  const auto reg = sim::MethodRegistry::load(methods_file());
  sim::PredictionMemo memo;
  const auto first = experiments::evaluate_one(req.scenarios[0], reg.spec("sau_lau_wr"), "sampling",
                                       sim::perception_preset("ideal"), nullptr, nullptr, {}, 0, &memo);
  const std::size_t computed = memo.misses();
  EXPECT_EQ(computed, static_cast<std::size_t>(first.steps));
  EXPECT_EQ(memo.hits(), 0u);
  const auto second = experiments::evaluate_one(req.scenarios[0], reg.spec("sau_lau_maxr"), "sampling",
                                        sim::perception_preset("ideal"), nullptr, nullptr, {}, 0, &memo);
  EXPECT_GT(memo.hits(), 0u);
  EXPECT_EQ(memo.hits() + memo.misses(), static_cast<std::size_t>(first.steps + second.steps));
  EXPECT_LE(memo.misses() - computed, static_cast<std::size_t>(std::max(0, second.steps - first.steps)))
      << "only steps beyond the first run's end are new";
  fs::remove_all(dir);
}

TEST(Methods, RiskCurvesAreComputedWhenReadAndChangeNoOutcome) {
  // evaluate_one computes each plan's risk (prediction / ground truth) only for a caller that
  // reads the steps (cases, renders, run logs); the outcome is the same either way.
  const fs::path dir = fs::temp_directory_path() / ("uap_curves_" + std::to_string(::getpid()));
  const auto reg = sim::MethodRegistry::load(methods_file());
  for (const auto& file : fresh_scenarios(dir, 2, 8080)) {
    sim::SimulationResult full;
    const auto with = experiments::evaluate_one(file, reg.spec("sau"), "", sim::perception_preset("ideal"), nullptr, &full);
    const auto without = experiments::evaluate_one(file, reg.spec("sau"), "", sim::perception_preset("ideal"));
    ASSERT_NE(with.outcome, "error") << with.error;
    EXPECT_EQ(with.outcome, without.outcome);
    EXPECT_EQ(with.outcome_step, without.outcome_step);
    EXPECT_EQ(with.mean_speed_mps, without.mean_speed_mps);
    int planned = 0;
    for (const auto& s : full.steps) {
      if (s.step == full.outcome_step) continue;  // the terminal step is not planned
      ++planned;
      EXPECT_GE(s.risk_prediction, 0.0) << "step " << s.step;
      EXPECT_GE(s.risk_ground_truth, 0.0) << "step " << s.step;
    }
    EXPECT_GT(planned, 10);
  }
  fs::remove_all(dir);
}
