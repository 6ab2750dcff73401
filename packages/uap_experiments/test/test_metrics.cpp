// Summaries (SR, SR incl. late, CR, rates, AS, planning time), CSV round trip, shards.
#include "uap_experiments/evaluation.hpp"
#include "uap_experiments/metrics.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

namespace {

using namespace uap;

experiments::ScenarioResult row(const std::string& file, const std::string& outcome, double speed) {
  experiments::ScenarioResult r;
  r.scenario = file;
  r.file = file + ".xml";
  r.method = "witness";
  r.planner = "solution_replay";
  r.perception = "ideal";
  r.outcome = outcome;
  r.mean_speed_mps = speed;
  r.time_to_goal_s = outcome == "success" || outcome == "late" ? 5.0 : -1.0;
  return r;
}

TEST(Metrics, RatesAndSpeed) {
  const std::vector<experiments::ScenarioResult> rs = {row("a", "success", 10), row("b", "success", 12), row("c", "late", 8),
                                               row("d", "collision", 6), row("e", "off_road", 4),
                                               row("f", "timeout", 0), row("g", "error", 0)};
  std::vector<experiments::StepTime> steps;
  for (int i = 1; i <= 100; ++i) steps.push_back({"a", "witness", "solution_replay", "ideal", i, static_cast<double>(i)});
  const auto s = experiments::summarize(rs, steps);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].n, 6);
  EXPECT_EQ(s[0].errors, 1);
  EXPECT_DOUBLE_EQ(s[0].sr, 2.0 / 6);
  EXPECT_DOUBLE_EQ(s[0].sr_incl_late, 3.0 / 6);
  EXPECT_DOUBLE_EQ(s[0].cr, 2.0 / 6);
  EXPECT_DOUBLE_EQ(s[0].collision_rate, 1.0 / 6);
  EXPECT_DOUBLE_EQ(s[0].off_road_rate, 1.0 / 6);
  EXPECT_DOUBLE_EQ(s[0].timeout_rate, 1.0 / 6);
  EXPECT_DOUBLE_EQ(s[0].as_mps, 40.0 / 6);
  EXPECT_DOUBLE_EQ(s[0].plan_ms_mean, 50.5);
  EXPECT_DOUBLE_EQ(s[0].plan_ms_p99, 99.0);
  EXPECT_LT(s[0].sr_ci95_lo, s[0].sr);
  EXPECT_GT(s[0].sr_ci95_hi, s[0].sr);
  const auto j = experiments::summary_json(s);
  for (const char* k : {"n", "sr", "sr_incl_late", "cr", "off_road_rate", "timeout_rate", "as_mps", "plan_ms_mean", "plan_ms_p99"}) {
    EXPECT_TRUE(j["summaries"][0].contains(k)) << k;
  }
}

TEST(Metrics, WilsonInterval) {
  double lo = 0, hi = 0;
  experiments::wilson_interval(50, 100, lo, hi);
  EXPECT_NEAR(lo, 0.4038, 1e-3);
  EXPECT_NEAR(hi, 0.5962, 1e-3);
  experiments::wilson_interval(10, 10, lo, hi);
  EXPECT_DOUBLE_EQ(hi, 1.0);
}

// Exact binomial tails by hand: 2 * sum_{i <= min(b, c)} C(b + c, i) / 2^(b + c), capped at 1.
TEST(Metrics, McNemarExactAgainstHandComputedCases) {
  EXPECT_DOUBLE_EQ(experiments::mcnemar_exact_p(0, 0), 1.0);
  EXPECT_NEAR(experiments::mcnemar_exact_p(0, 5), 2.0 / 32.0, 1e-12);
  EXPECT_NEAR(experiments::mcnemar_exact_p(1, 9), 22.0 / 1024.0, 1e-12);
  EXPECT_NEAR(experiments::mcnemar_exact_p(8, 2), 112.0 / 1024.0, 1e-12);
  EXPECT_DOUBLE_EQ(experiments::mcnemar_exact_p(3, 3), 1.0);
  EXPECT_NEAR(experiments::mcnemar_exact_p(0, 1), 1.0, 1e-12);
  // Large counts stay finite and symmetric; 400 vs 500 of 900 is far out in the tail.
  const double p = experiments::mcnemar_exact_p(400, 500);
  EXPECT_GT(p, 0.0);
  EXPECT_LT(p, 0.002);
  EXPECT_DOUBLE_EQ(p, experiments::mcnemar_exact_p(500, 400));
  EXPECT_THROW((void)experiments::mcnemar_exact_p(-1, 2), std::invalid_argument);
}

TEST(Metrics, PairedSuccessPairsByFileAndPlanningProblem) {
  std::vector<experiments::ScenarioResult> a = {row("s1", "success", 1), row("s2", "success", 1), row("s3", "timeout", 1),
                                                row("s4", "success", 1), row("s5", "error", 0)};
  std::vector<experiments::ScenarioResult> b = {row("s1", "success", 1), row("s2", "collision", 1),
                                                row("s3", "success", 1), row("s5", "success", 1)};
  a[3].planning_problem = 7;  // s4 is not in b at all
  const experiments::PairedSuccess s = experiments::paired_success(a, b);
  EXPECT_EQ(s.pairs, 3);  // s1, s2, s3 (s4 unpaired, s5 an error in a)
  EXPECT_EQ(s.only_a, 1);
  EXPECT_EQ(s.only_b, 1);
  EXPECT_DOUBLE_EQ(s.p, 1.0);
  b[0].planning_problem = 2;  // another planning problem of s1: no longer a pair
  EXPECT_EQ(experiments::paired_success(a, b).pairs, 2);
}

TEST(Metrics, ResultFolderRoundTrip) {
  const auto dir = std::filesystem::temp_directory_path() / ("uap_sim_metrics_" + std::to_string(::getpid()));
  std::vector<experiments::ScenarioResult> rs = {row("b", "success", 10.25), row("a", "collision", 3.5)};
  rs[1].collision_obstacle = 1234;
  rs[1].outcome_step = 17;
  rs[0].error = "a, \"quoted\" message";
  const std::vector<experiments::StepTime> st = {{"a", "witness", "solution_replay", "ideal", 0, 0.5}};
  experiments::write_result_dir(dir, rs, st);
  std::vector<experiments::ScenarioResult> back;
  std::vector<experiments::StepTime> back_steps;
  experiments::read_result_dir(dir, back, back_steps);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].file, "a.xml");  // canonical order
  EXPECT_EQ(back[0].collision_obstacle, 1234);
  EXPECT_EQ(back[0].outcome_step, 17);
  EXPECT_EQ(back[1].error, "a, \"quoted\" message");
  EXPECT_DOUBLE_EQ(back[1].mean_speed_mps, 10.25);
  ASSERT_EQ(back_steps.size(), 1u);
  for (const char* f : {"results.csv", "steps.csv", "summary.json", "summary.md"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  std::filesystem::remove_all(dir);
}

TEST(Metrics, SummaryOfTwoMethodsCarriesTheirPairedTest) {
  const auto dir = std::filesystem::temp_directory_path() / ("uap_sim_paired_" + std::to_string(::getpid()));
  std::vector<experiments::ScenarioResult> rs;
  for (int i = 0; i < 6; ++i) {
    experiments::ScenarioResult a = row("s" + std::to_string(i), "success", 10.0);
    a.method = "cv";
    experiments::ScenarioResult b = row("s" + std::to_string(i), i < 1 ? "success" : "timeout", 10.0);
    b.method = "oracle";
    rs.push_back(a);
    rs.push_back(b);
  }
  experiments::write_result_dir(dir, rs, {});
  std::ifstream in(dir / "summary.md");
  const std::string md((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // only cv succeeds on 5 of the 6: p = 2 / 32
  EXPECT_NE(md.find("| cv / solution_replay / ideal | oracle / solution_replay / ideal | 6 | 5 | 0 | 0.062 |"),
            std::string::npos)
      << md;
  std::filesystem::remove_all(dir);
}

TEST(Shards, DisjointAndComplete) {
  std::vector<std::filesystem::path> all;
  for (int i = 0; i < 10; ++i) all.emplace_back("s" + std::to_string(i) + ".xml");
  std::vector<std::filesystem::path> joined;
  for (int i = 1; i <= 3; ++i) {
    const auto part = experiments::shard(all, i, 3);
    joined.insert(joined.end(), part.begin(), part.end());
  }
  std::sort(joined.begin(), joined.end());
  auto sorted = all;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(joined, sorted);
  int i = 0, n = 0;
  experiments::parse_shard("2/4", i, n);
  EXPECT_EQ(i, 2);
  EXPECT_EQ(n, 4);
  EXPECT_THROW(experiments::parse_shard("5/4", i, n), std::invalid_argument);
  EXPECT_THROW(experiments::parse_shard("x", i, n), std::invalid_argument);
  EXPECT_THROW(experiments::parse_shard("1/0", i, n), std::invalid_argument);
}

TEST(Counts, EncodeAndAddRoundTripWithColonsInReasons) {
  const std::map<std::string, int> counts{{"nlp_failed", 3}, {"no_valid_candidate: best tier off_road", 2}};
  const std::string encoded = experiments::encode_counts(counts);
  EXPECT_EQ(encoded, "nlp_failed:3;no_valid_candidate: best tier off_road:2");
  std::map<std::string, int> back{{"nlp_failed", 1}};
  experiments::add_counts(encoded, back);
  EXPECT_EQ(back.at("nlp_failed"), 4);
  EXPECT_EQ(back.at("no_valid_candidate: best tier off_road"), 2);
  EXPECT_EQ(experiments::encode_counts({}), "");
}

// The real suite holds one scenario in several format versions (count once) and distinct
// scenarios sharing one benchmark ID (the OSC files: all kept).
TEST(Duplicates, SameIdInitialStatesAndObstaclesCountOnce) {
  const auto dir = std::filesystem::temp_directory_path() / ("uap_sim_duplicates_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& id, const std::string& x, int obstacles) {
    std::ofstream f(dir / name);
    f << "<?xml version=\"1.0\"?>\n<commonRoad benchmarkID=\"" << id << "\">\n";
    for (int i = 0; i < obstacles; ++i) f << "  <obstacle id=\"" << 10 + i << "\"/>\n";
    f << "  <planningProblem id=\"1\"><initialState><position><point><x>" << x
      << "</x><y>2</y></point></position><orientation><exact>0</exact></orientation><time><exact>0</exact></time>"
         "</initialState></planningProblem>\n</commonRoad>\n";
    return dir / name;
  };
  const auto a = write("a_2018a.xml", "DEU_X-1_1_T-1", "5", 2);
  const auto b = write("a_2020a.xml", "DEU_X-1_1_T-1", "5.0000", 2);      // the same, written differently
  const auto c = write("osc_cutin.xml", "ZAM_OpenDrive-1", "5", 2);
  const auto d = write("osc_overtake.xml", "ZAM_OpenDrive-1", "40", 2);   // another start
  const auto e = write("a_pedestrian.xml", "DEU_X-1_1_T-1", "5", 3);       // one more obstacle
  std::vector<std::string> dropped;
  const auto kept = experiments::drop_duplicate_benchmarks({a, b, c, d, e}, &dropped);
  EXPECT_EQ(kept, (std::vector<std::filesystem::path>{a, c, d, e}));
  ASSERT_EQ(dropped.size(), 1U);
  EXPECT_NE(dropped[0].find("a_2020a.xml: benchmark ID DEU_X-1_1_T-1"), std::string::npos) << dropped[0];
  EXPECT_NE(dropped[0].find("a_2018a.xml"), std::string::npos) << dropped[0];
  std::filesystem::remove_all(dir);
}

TEST(Seeds, ScenarioSeedDependsOnTheIdOnly) {
  EXPECT_EQ(experiments::scenario_seed(1, "A"), experiments::scenario_seed(1, "A"));
  EXPECT_NE(experiments::scenario_seed(1, "A"), experiments::scenario_seed(1, "B"));
  EXPECT_NE(experiments::scenario_seed(1, "A"), experiments::scenario_seed(2, "A"));
}

}  // namespace
