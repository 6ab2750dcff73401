// Goal check (CommonRoad semantics) and goal_kinds.
#include "uap_scenario/goal.hpp"
#include "uap_scenario/io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace uap::scenario {
namespace {

const std::string kData = UAP_TEST_DATA;
constexpr double kPi = std::numbers::pi;

core::State ego(double x, double y, double yaw = 0.0, double v = 5.0) {
  core::State s;
  s.x = x;
  s.y = y;
  s.yaw = yaw;
  s.v = v;
  return s;
}

Scenario one_goal(const GoalState& g) {
  Scenario sc;
  Lanelet l;
  l.id = 1;
  l.left_bound = {Vec2(0, 4), Vec2(100, 4)};
  l.right_bound = {Vec2(0, 0), Vec2(100, 0)};
  sc.lanelets[1] = l;
  PlanningProblem pp;
  pp.id = 2;
  pp.goals.push_back(g);
  sc.planning_problems.push_back(pp);
  return sc;
}

TEST(Goal, TimeIntervalIsInclusive) {
  GoalState g;
  g.time_step = {10, 20};
  const Scenario sc = one_goal(g);
  const PlanningProblem& pp = sc.planning_problems[0];
  EXPECT_FALSE(check_goal(sc, pp, ego(0, 0), 9).reached);
  EXPECT_TRUE(check_goal(sc, pp, ego(0, 0), 9).position_ok);  // a time-only goal: "place" always holds
  EXPECT_TRUE(check_goal(sc, pp, ego(0, 0), 10).reached);
  EXPECT_TRUE(check_goal(sc, pp, ego(0, 0), 20).reached);
  EXPECT_FALSE(check_goal(sc, pp, ego(0, 0), 21).reached);
  EXPECT_EQ(check_goal(sc, pp, ego(0, 0), 15).goal_index, 0);
  EXPECT_EQ(check_goal(sc, pp, ego(0, 0), 21).goal_index, -1);
}

TEST(Goal, RectangleCircleAndPolygonPositions) {
  GoalState g;
  g.time_step = {0, 100};
  g.position = GoalPosition{{Rectangle{10.0, 2.0, kPi / 2, Vec2(50, 2)}}, {}};
  Scenario sc = one_goal(g);
  const auto check = [&](double x, double y) { return check_goal(sc, sc.planning_problems[0], ego(x, y), 5).reached; };
  // the rectangle is turned by 90 degrees: 2 m along x, 10 m along y
  EXPECT_TRUE(check(50, 6.9));
  EXPECT_FALSE(check(52, 2));
  EXPECT_TRUE(check(50.9, -2.9));

  sc.planning_problems[0].goals[0].position = GoalPosition{{Circle{3.0, Vec2(20, 2)}}, {}};
  EXPECT_TRUE(check(22.9, 2));
  EXPECT_FALSE(check(23.1, 2));

  sc.planning_problems[0].goals[0].position = GoalPosition{{Polygon{{Vec2(0, 0), Vec2(10, 0), Vec2(0, 10)}}}, {}};
  EXPECT_TRUE(check(2, 2));
  EXPECT_FALSE(check(6, 6));
}

TEST(Goal, LaneletGoalUsesTheLaneletPolygon) {
  GoalState g;
  g.time_step = {0, 100};
  g.position = GoalPosition{{}, {1}};
  const Scenario sc = one_goal(g);
  const PlanningProblem& pp = sc.planning_problems[0];
  EXPECT_TRUE(check_goal(sc, pp, ego(50, 2), 1).reached);
  EXPECT_TRUE(check_goal(sc, pp, ego(50, 4), 1).reached);  // on the bound
  EXPECT_FALSE(check_goal(sc, pp, ego(50, 4.1), 1).reached);
  EXPECT_FALSE(check_goal(sc, pp, ego(101, 2), 1).reached);
}

TEST(Goal, VelocityInterval) {
  GoalState g;
  g.time_step = {0, 100};
  g.velocity = RealInterval{2.0, 8.0};
  const Scenario sc = one_goal(g);
  const PlanningProblem& pp = sc.planning_problems[0];
  EXPECT_TRUE(check_goal(sc, pp, ego(0, 0, 0, 2.0), 1).reached);
  EXPECT_TRUE(check_goal(sc, pp, ego(0, 0, 0, 8.0), 1).reached);
  EXPECT_FALSE(check_goal(sc, pp, ego(0, 0, 0, 8.5), 1).reached);
  EXPECT_FALSE(check_goal(sc, pp, ego(0, 0, 0, 8.5), 1).position_ok);
}

TEST(Goal, OrientationWrapsModuloTwoPi) {
  GoalState g;
  g.time_step = {0, 100};
  g.orientation = RealInterval{3.0, 3.5};  // straddles pi
  const Scenario sc = one_goal(g);
  const PlanningProblem& pp = sc.planning_problems[0];
  EXPECT_TRUE(check_goal(sc, pp, ego(0, 0, 3.2), 1).reached);
  EXPECT_TRUE(check_goal(sc, pp, ego(0, 0, 3.2 - 2 * kPi), 1).reached);  // -3.083
  EXPECT_TRUE(check_goal(sc, pp, ego(0, 0, 3.2 + 4 * kPi), 1).reached);
  EXPECT_FALSE(check_goal(sc, pp, ego(0, 0, 2.9), 1).reached);
  EXPECT_FALSE(check_goal(sc, pp, ego(0, 0, 0.0), 1).reached);

  Scenario neg = sc;
  neg.planning_problems[0].goals[0].orientation = RealInterval{-0.2, 0.2};
  EXPECT_TRUE(check_goal(neg, neg.planning_problems[0], ego(0, 0, 2 * kPi - 0.1), 1).reached);
  EXPECT_FALSE(check_goal(neg, neg.planning_problems[0], ego(0, 0, 0.3), 1).reached);
  // an interval of 2*pi or more holds for every heading
  neg.planning_problems[0].goals[0].orientation = RealInterval{-4.0, 4.0};
  EXPECT_TRUE(check_goal(neg, neg.planning_problems[0], ego(0, 0, 1.0), 1).reached);
}

TEST(Goal, EveryPresentFieldMustHoldAndAnyGoalIsEnough) {
  GoalState near;
  near.time_step = {0, 10};
  near.position = GoalPosition{{Circle{1.0, Vec2(10, 2)}}, {}};
  near.velocity = RealInterval{0, 5};
  GoalState far;
  far.time_step = {30, 40};
  far.position = GoalPosition{{}, {1}};
  Scenario sc = one_goal(near);
  sc.planning_problems[0].goals.push_back(far);
  const PlanningProblem& pp = sc.planning_problems[0];
  // in the first goal's circle but too fast: the second (lanelet) goal is not yet in time
  GoalCheck c = check_goal(sc, pp, ego(10, 2, 0, 6), 5);
  EXPECT_FALSE(c.reached);
  EXPECT_TRUE(c.position_ok);  // the second goal's place holds, only its time does not
  c = check_goal(sc, pp, ego(10, 2, 0, 4), 5);
  EXPECT_TRUE(c.reached);
  EXPECT_EQ(c.goal_index, 0);
  c = check_goal(sc, pp, ego(60, 2, 0, 20), 35);
  EXPECT_TRUE(c.reached);
  EXPECT_EQ(c.goal_index, 1);
}

TEST(Goal, FixturesFromFiles) {
  const Scenario sc = read_scenario(kData + "/v2017a.xml");
  const PlanningProblem& pp = sc.planning_problems.at(0);
  // rectangle around (90, 1.75), orientation [-0.5, 0.5], steps [5, 15]
  EXPECT_TRUE(check_goal(sc, pp, ego(90, 1.75, 0.1), 10).reached);
  EXPECT_FALSE(check_goal(sc, pp, ego(90, 1.75, 0.1), 4).reached);
  EXPECT_FALSE(check_goal(sc, pp, ego(90, 1.75, 1.0), 10).reached);
  EXPECT_FALSE(check_goal(sc, pp, ego(80, 1.75, 0.1), 10).reached);

  const Scenario s20 = read_scenario(kData + "/v2020a.xml");
  EXPECT_TRUE(check_goal(s20, s20.planning_problems[0], ego(75, 5), 50).reached);  // lanelet 4
  EXPECT_FALSE(check_goal(s20, s20.planning_problems[0], ego(25, 5), 50).reached);  // lanelet 2
  EXPECT_TRUE(check_goal(s20, s20.planning_problems[1], ego(-500, 0), 50).reached);  // time only
}

TEST(Goal, PlanningGoalCarriesEveryGoalStateShapeAndLanelet) {
  GoalState a;
  a.time_step = {5, 9};
  a.position = GoalPosition{{Rectangle{4.0, 2.0, 0.0, Vec2(50, 2)}, Circle{1.0, Vec2(80, 2)}}, {1}};
  a.velocity = RealInterval{1.0, 3.0};
  a.orientation = RealInterval{-0.2, 0.2};
  GoalState b;
  b.time_step = {20, 30};
  Scenario sc = one_goal(a);
  sc.planning_problems[0].goals.push_back(b);
  const core::PlanningGoal g = planning_goal(sc, sc.planning_problems[0]);
  ASSERT_EQ(g.states.size(), 2u);
  EXPECT_EQ(g.planning_problem_id, 2);
  ASSERT_EQ(g.states[0].areas.size(), 3u);  // rectangle, circle, lanelet 1's outline
  EXPECT_EQ(g.states[0].areas[2].lanelet_id, 1);
  EXPECT_EQ(g.states[0].step_lo, 5);
  EXPECT_EQ(g.states[1].step_hi, 30);
  EXPECT_TRUE(g.states[0].velocity && g.states[0].orientation);
  EXPECT_TRUE(g.states[1].areas.empty());  // time only
  // the check reads the same object: the second goal state holds anywhere at step 25
  EXPECT_EQ(g.check(ego(10, 1), 25).goal_index, 1);
  EXPECT_EQ(check_goal(sc, sc.planning_problems[0], ego(10, 1), 25).goal_index, 1);
}

TEST(Goal, BadGoalsAreRejectedNamingTheElement) {
  GoalState g;
  g.time_step = {0, 10};
  g.position = GoalPosition{{}, {77}};
  Scenario sc = one_goal(g);
  sc.benchmark_id = "ZAM_Test-1";
  try {
    (void)planning_goal(sc, sc.planning_problems[0]);
    FAIL() << "no error for a missing lanelet";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ZAM_Test-1, planning problem 2, goal state 1: <position> references lanelet 77"),
              std::string::npos)
        << e.what();
  }
  sc.planning_problems[0].goals[0].position = GoalPosition{{Circle{-1.0, Vec2(0, 0)}}, {}};
  EXPECT_THROW((void)planning_goal(sc, sc.planning_problems[0]), std::invalid_argument);
  sc.planning_problems[0].goals[0].position.reset();
  sc.planning_problems[0].goals[0].time_step = {10, 5};
  EXPECT_THROW((void)planning_goal(sc, sc.planning_problems[0]), std::invalid_argument);
}

TEST(Goal, Kinds) {
  EXPECT_EQ(goal_kinds(read_scenario(kData + "/v2017a.xml")),
            (std::vector<std::string>{"position", "time", "orientation"}));
  EXPECT_EQ(goal_kinds(read_scenario(kData + "/v2018a.xml")),
            (std::vector<std::string>{"position", "time", "velocity"}));
  EXPECT_EQ(goal_kinds(read_scenario(kData + "/v2020a.xml")), (std::vector<std::string>{"position", "time"}));
  EXPECT_TRUE(goal_kinds(Scenario{}).empty());
}

}  // namespace
}  // namespace uap::scenario
