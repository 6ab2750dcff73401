// CommonRoad solution files: round trip (rear-axle reference point), bad input, naming.
#include "uap_generator/solution.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace uap;

TEST(Solution, RoundTrip) {
  generator::Solution s;
  s.benchmark_id = "ZAM_UAPHighway-1_1_T-1";
  s.planning_problem_id = 9000;
  for (int i = 0; i < 5; ++i) {
    core::State st;
    st.t_s = 0.1 * i;
    st.x = 10.0 + i;
    st.y = -3.0;
    st.yaw = 0.3;
    st.v = 10.0;
    st.curvature = 0.01;
    s.trajectory.states.push_back(st);
  }
  const std::string xml = generator::write_solution_string(s);
  EXPECT_NE(xml.find("<CommonRoadSolution"), std::string::npos);
  EXPECT_NE(xml.find("KS2:SM1:ZAM_UAPHighway-1_1_T-1:2020a"), std::string::npos);
  EXPECT_NE(xml.find("<ksTrajectory planningProblem=\"9000\">"), std::string::npos);
  // The file holds the rear axle: 1.423 m behind the centre for the BMW 320i.
  EXPECT_NE(xml.find("<x>" + std::to_string(10.0 - 1.423 * std::cos(0.3)).substr(0, 5)), std::string::npos) << xml;
  const auto back = generator::read_solution_string(xml, "t");
  EXPECT_EQ(back.benchmark_id, s.benchmark_id);
  EXPECT_EQ(back.planning_problem_id, 9000);
  ASSERT_EQ(back.trajectory.states.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(back.trajectory.states[i].x, s.trajectory.states[i].x, 2e-4);
    EXPECT_NEAR(back.trajectory.states[i].y, s.trajectory.states[i].y, 2e-4);
    EXPECT_NEAR(back.trajectory.states[i].curvature, 0.01, 1e-3);
    EXPECT_NEAR(back.trajectory.states[i].t_s, 0.1 * static_cast<double>(i), 1e-12);
  }
}

TEST(Solution, BadInputNamesTheProblem) {
  EXPECT_THROW((void)generator::read_solution_string("<x/>", "f.xml"), generator::SolutionError);
  try {
    (void)generator::read_solution_string(
        "<CommonRoadSolution benchmark_id=\"KS2:SM1:A:2020a\"><ksTrajectory planningProblem=\"1\"><ksState><x>1</x>"
        "</ksState></ksTrajectory></CommonRoadSolution>",
        "f.xml");
    FAIL();
  } catch (const generator::SolutionError& e) {
    EXPECT_NE(std::string(e.what()).find("f.xml: ksState 0: <y> missing"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)generator::read_solution("/nonexistent/file.solution.xml"), generator::SolutionError);
}

TEST(Solution, PathBesideTheScenario) {
  EXPECT_EQ(generator::solution_path_for("/a/b/ZAM_X-1_1_T-1.xml"), std::filesystem::path("/a/b/ZAM_X-1_1_T-1.solution.xml"));
  EXPECT_TRUE(generator::is_solution_file("x.solution.xml"));
  EXPECT_FALSE(generator::is_solution_file("x.xml"));
}

}  // namespace
