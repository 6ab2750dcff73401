// The witness: the generated scenario's solution, replayed in the closed loop, reaches the goal (SR
// = 1, no collision / off-road) on 500 freshly generated scenarios of every kind; the `witness`
// method is resolved from the shipped methods file.
#include "uap_generator/generator.hpp"
#include "uap_scenario/io.hpp"
#include "uap_sim/methods.hpp"
#include "uap_sim/replay_planner.hpp"
#include "uap_sim/simulator.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>

namespace {

using namespace uap;

int count_from_env(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::atoi(v) : fallback;
}

void witness_succeeds(generator::ScenarioKind kind, int n) {
  int success = 0;
  std::map<std::string, int> other;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t seed = 100000 + static_cast<std::uint64_t>(kind) * 10000 + static_cast<std::uint64_t>(i);
    const auto g = generator::generate_scenario(kind, seed, generator::generated_benchmark_id(kind, i + 1));
    const auto sc = scenario::read_scenario_string(scenario::write_scenario_string(g.scenario), "generated");
    const auto sol = generator::read_solution_string(generator::write_solution_string(g.solution), "generated.solution");
    sim::ClosedLoop loop(sc, sol.planning_problem_id);
    sim::ReplayPlanner planner(sol.trajectory, sol.first_step, "witness");
    const auto r = loop.run(planner, nullptr, nullptr, sim::PerceptionConfig{});
    if (r.outcome == sim::Outcome::success) {
      ++success;
    } else {
      ++other[std::string(sim::to_string(r.outcome))];
      ADD_FAILURE() << sc.benchmark_id << " seed " << seed << ": " << sim::to_string(r.outcome) << " at step "
                    << r.outcome_step << " obstacle " << r.collision_obstacle;
    }
  }
  EXPECT_EQ(success, n) << "SR = " << static_cast<double>(success) / n;
}

const int kWitnessN = count_from_env("UAP_SIM_TEST_SCENARIOS", 500);

TEST(Witness, SucceedsOnHighways) { witness_succeeds(generator::ScenarioKind::highway, kWitnessN); }
TEST(Witness, SucceedsOnMerges) { witness_succeeds(generator::ScenarioKind::merge, kWitnessN); }
TEST(Witness, SucceedsOnIntersections) { witness_succeeds(generator::ScenarioKind::intersection, kWitnessN); }
TEST(Witness, SucceedsOnTJunctions) { witness_succeeds(generator::ScenarioKind::tjunction, kWitnessN); }

TEST(Witness, IsResolvedByNameFromTheShippedFile) {
  const auto reg = sim::MethodRegistry::load(sim::MethodRegistry::default_file());
  const auto& w = reg.spec("witness");
  EXPECT_EQ(w.planner, "solution_replay");
  EXPECT_TRUE(w.planner_fixed);
  EXPECT_THROW((void)reg.spec("nope"), std::invalid_argument);
  // Without a solution file the witness cannot be built.
  scenario::Scenario sc;
  EXPECT_THROW((void)sim::instantiate(w, {&sc, "/nonexistent/x.xml", 1}), std::runtime_error);
  sim::MethodSpec bad = w;
  bad.planner = "unregistered";
  bad.planner_fixed = true;
  EXPECT_THROW((void)sim::instantiate(bad, {&sc, "/x.xml", 1}), std::invalid_argument);
}

}  // namespace
