// Routing on a small synthetic map: two lanes of three 50 m lanelets, with a lane change.
#include "uap_scenario/routing.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace uap::scenario {
namespace {

constexpr double kLane = 3.5;

Lanelet straight(int id, double x0, double x1, double y_right) {
  Lanelet l;
  l.id = id;
  const double dir = x1 > x0 ? 1.0 : -1.0;
  // the left bound is on the left of the driving direction
  const double y_left = y_right + dir * kLane;
  l.left_bound = {Vec2(x0, y_left), Vec2(0.5 * (x0 + x1), y_left), Vec2(x1, y_left)};
  l.right_bound = {Vec2(x0, y_right), Vec2(0.5 * (x0 + x1), y_right), Vec2(x1, y_right)};
  return l;
}

void chain(Scenario& sc, int a, int b) {
  sc.lanelets.at(a).successors.push_back(b);
  sc.lanelets.at(b).predecessors.push_back(a);
}

void side_by_side(Scenario& sc, int right, int left) {
  sc.lanelets.at(right).adjacent_left = Adjacency{left, DrivingDirection::same};
  sc.lanelets.at(left).adjacent_right = Adjacency{right, DrivingDirection::same};
}

// Right lane 1 -> 2 -> 3 (y 0..3.5), left lane 11 -> 12 -> 13 (y 3.5..7), both driving +x.
Scenario two_lanes() {
  Scenario sc;
  sc.benchmark_id = "ZAM_Routing-1_1_T-1";
  for (int i = 0; i < 3; ++i) {
    sc.lanelets[1 + i] = straight(1 + i, 50.0 * i, 50.0 * (i + 1), 0.0);
    sc.lanelets[11 + i] = straight(11 + i, 50.0 * i, 50.0 * (i + 1), kLane);
  }
  chain(sc, 1, 2);
  chain(sc, 2, 3);
  chain(sc, 11, 12);
  chain(sc, 12, 13);
  for (int i = 0; i < 3; ++i) side_by_side(sc, 1 + i, 11 + i);
  return sc;
}

PlanningProblem problem(Vec2 start, std::vector<GoalState> goals) {
  PlanningProblem pp;
  pp.id = 100;
  pp.initial_state.position = start;
  pp.initial_state.velocity = 10.0;
  pp.goals = std::move(goals);
  return pp;
}

GoalState lanelet_goal(std::vector<int> ids) {
  GoalState g;
  g.time_step = {0, 100};
  g.position = GoalPosition{{}, std::move(ids)};
  return g;
}

int lane_changes(const Scenario& sc, const Route& r) {
  int n = 0;
  for (std::size_t i = 1; i < r.lanelets.size(); ++i) {
    const auto& s = sc.lanelet(r.lanelets[i - 1]).successors;
    if (std::find(s.begin(), s.end(), r.lanelets[i]) == s.end()) ++n;
  }
  return n;
}

TEST(Routing, LaneletsAtUsesThePolygons) {
  const Scenario sc = two_lanes();
  EXPECT_EQ(lanelets_at(sc, Vec2(25, 1.75)), std::vector<int>{1});
  EXPECT_EQ(lanelets_at(sc, Vec2(125, 5)), std::vector<int>{13});
  EXPECT_EQ(lanelets_at(sc, Vec2(50, 1.75)), (std::vector<int>{1, 2}));  // on the shared edge
  EXPECT_EQ(lanelets_at(sc, Vec2(25, kLane)), (std::vector<int>{1, 11}));
  EXPECT_TRUE(lanelets_at(sc, Vec2(25, -0.1)).empty());
  EXPECT_TRUE(lanelets_at(sc, Vec2(151, 1)).empty());
}

TEST(Routing, SameLaneNeedsNoLaneChange) {
  const Scenario sc = two_lanes();
  const auto r = find_route(sc, problem(Vec2(5, 1.75), {lanelet_goal({3})}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->lanelets, (std::vector<int>{1, 2, 3}));
  EXPECT_NEAR(r->length_m, 150.0, 1e-9);
  EXPECT_NEAR(r->center_line.front().y(), 1.75, 1e-12);
  EXPECT_NEAR(r->center_line.back().x(), 150.0, 1e-12);
  // consecutive lanelets share their end points: no duplicates in the centre line
  for (std::size_t i = 1; i < r->center_line.size(); ++i) {
    EXPECT_GT((r->center_line[i] - r->center_line[i - 1]).norm(), 1e-6);
  }
}

TEST(Routing, ALaneChangeIsMovedToTheStartWhereTheTargetLaneRunsBesideTheRoute) {
  // The target lane runs beside the whole route: the reference runs in it from the start and the
  // planner's lateral candidates choose when to change.
  const Scenario sc = two_lanes();
  RoutingOptions early;
  early.early_lane_change = true;
  const auto r = find_route(sc, problem(Vec2(5, 1.75), {lanelet_goal({13})}), early);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->lanelets, (std::vector<int>{11, 12, 13}));
  EXPECT_EQ(lane_changes(sc, *r), 0);
  EXPECT_NEAR(r->center_line.front().y(), 1.75 + kLane, 1e-12);
}

TEST(Routing, LaneChangeIsBlendedOverTheLanelet) {
  const Scenario sc = two_lanes();
  RoutingOptions opt;
  opt.early_lane_change = false;
  const auto r = find_route(sc, problem(Vec2(5, 1.75), {lanelet_goal({13})}), opt);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->lanelets.size(), 4u);
  EXPECT_EQ(r->lanelets.front(), 1);
  EXPECT_EQ(r->lanelets.back(), 13);
  EXPECT_EQ(lane_changes(sc, *r), 1);
  EXPECT_NEAR(r->center_line.front().y(), 1.75, 1e-12);
  EXPECT_NEAR(r->center_line.back().y(), 1.75 + kLane, 1e-12);
  // the blend moves monotonically to the left, without a jump
  for (std::size_t i = 1; i < r->center_line.size(); ++i) {
    EXPECT_GE(r->center_line[i].y(), r->center_line[i - 1].y() - 1e-12);
    EXPECT_GT(r->center_line[i].x(), r->center_line[i - 1].x());
    EXPECT_LT(r->center_line[i].y() - r->center_line[i - 1].y(), 0.5);
  }
  EXPECT_GT(r->length_m, 150.0);
  EXPECT_LT(r->length_m, 151.0);
  const core::ReferencePath path = reference_path(*r);
  EXPECT_GT(path.length(), 140.0);
}

TEST(Routing, TheRouteRunsOnPastTheGoalLanelet) {
  const Scenario sc = two_lanes();
  const auto r = find_route(sc, problem(Vec2(5, 1.75), {lanelet_goal({2})}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->lanelets, (std::vector<int>{1, 2, 3}));  // 3 follows the goal lanelet 2
  RoutingOptions opt;
  opt.extend_beyond_goal_m = 0.0;
  EXPECT_EQ(find_route(sc, problem(Vec2(5, 1.75), {lanelet_goal({2})}), opt)->lanelets, (std::vector<int>{1, 2}));
}

TEST(Routing, PenaltyAndOptions) {
  const Scenario sc = two_lanes();
  // the goal is reachable on either lane: staying in lane avoids the penalty
  const auto r = find_route(sc, problem(Vec2(5, 1.75), {lanelet_goal({3, 13})}));
  ASSERT_TRUE(r);
  EXPECT_EQ(lane_changes(sc, *r), 0);
  // a goal on the neighbour lanelet: one lane change, no travel
  // (the route then runs on past the goal lanelet: 11, 12, 13)
  RoutingOptions early;
  early.early_lane_change = true;
  const auto side = find_route(sc, problem(Vec2(5, 1.75), {lanelet_goal({11})}), early);
  ASSERT_TRUE(side);
  EXPECT_EQ(side->lanelets.front(), 11);
  RoutingOptions opt;
  opt.early_lane_change = false;
  opt.extend_beyond_goal_m = 0.0;
  const auto blended = find_route(sc, problem(Vec2(5, 1.75), {lanelet_goal({11})}), opt);
  ASSERT_TRUE(blended);
  EXPECT_EQ(blended->lanelets, (std::vector<int>{1, 11}));
}

TEST(Routing, OppositeDirectionNeighboursAreNoLaneChange) {
  Scenario sc;
  sc.lanelets[1] = straight(1, 0, 50, 0.0);
  sc.lanelets[2] = straight(2, 50, 0, 2 * kLane);  // driving -x, its right bound at y = 7
  sc.lanelets[1].adjacent_left = Adjacency{2, DrivingDirection::opposite};
  sc.lanelets[2].adjacent_left = Adjacency{1, DrivingDirection::opposite};
  EXPECT_FALSE(find_route(sc, problem(Vec2(5, 1.75), {lanelet_goal({2})})));
  EXPECT_TRUE(find_route(sc, problem(Vec2(5, 1.75), {lanelet_goal({1})})));
}

TEST(Routing, SharedBoundCountsAsNeighbourWhenAdjacencyIsMissing) {
  Scenario sc = two_lanes();
  for (auto& [id, l] : sc.lanelets) {
    l.adjacent_left.reset();
    l.adjacent_right.reset();
  }
  const PlanningProblem pp = problem(Vec2(5, 1.75), {lanelet_goal({13})});
  RoutingOptions blended;
  blended.early_lane_change = false;
  const auto r = find_route(sc, pp, blended);
  ASSERT_TRUE(r);
  EXPECT_EQ(lane_changes(sc, *r), 1);
  RoutingOptions strict;
  strict.shared_bound_tolerance_m = 0.0;
  EXPECT_FALSE(find_route(sc, pp, strict));
}

TEST(Routing, ShapeGoalsMapToLanelets) {
  const Scenario sc = two_lanes();
  GoalState inside;
  inside.time_step = {0, 50};
  inside.position = GoalPosition{{Rectangle{10, 3, 0, Vec2(140, 5.25)}}, {}};
  EXPECT_EQ(goal_lanelets(sc, inside), std::vector<int>{13});
  // centre off the road, shape overlapping lanelet 13 only
  GoalState overlap;
  overlap.time_step = {0, 50};
  overlap.position = GoalPosition{{Rectangle{10, 5, 0, Vec2(140, 9)}}, {}};
  EXPECT_EQ(goal_lanelets(sc, overlap), std::vector<int>{13});
  GoalState circle;
  circle.time_step = {0, 50};
  circle.position = GoalPosition{{Circle{1.0, Vec2(75, 1.75)}}, {}};
  EXPECT_EQ(goal_lanelets(sc, circle), std::vector<int>{2});
  const auto r = find_route(sc, problem(Vec2(5, 1.75), {overlap}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->lanelets.back(), 13);
  GoalState nowhere;
  nowhere.time_step = {0, 50};
  nowhere.position = GoalPosition{{Circle{1.0, Vec2(75, 40)}}, {}};
  EXPECT_TRUE(goal_lanelets(sc, nowhere).empty());
  EXPECT_FALSE(find_route(sc, problem(Vec2(5, 1.75), {nowhere})));
}

TEST(Routing, TimeOnlyGoalFollowsTheLongestSuccessorChain) {
  Scenario sc = two_lanes();
  sc.lanelets[4] = straight(4, 100, 110, -kLane);  // a short branch off lanelet 2
  chain(sc, 2, 4);
  chain(sc, 3, 1);  // and a loop back, which the search must not follow forever
  GoalState t;
  t.time_step = {40, 50};
  const auto r = find_route(sc, problem(Vec2(5, 1.75), {t}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->lanelets, (std::vector<int>{1, 2, 3}));
  // a problem without any goal state routes the same way
  EXPECT_EQ(find_route(sc, problem(Vec2(5, 1.75), {}))->lanelets, (std::vector<int>{1, 2, 3}));
}

TEST(Routing, StartSnapsToANearbyLaneletOnly) {
  const Scenario sc = two_lanes();
  EXPECT_TRUE(find_route(sc, problem(Vec2(5, -1.0), {lanelet_goal({3})})));
  EXPECT_FALSE(find_route(sc, problem(Vec2(5, -10.0), {lanelet_goal({3})})));
  EXPECT_FALSE(find_route(Scenario{}, problem(Vec2(0, 0), {lanelet_goal({3})})));
}

TEST(Routing, StartPrefersLaneletsHeadingTheSameWay) {
  Scenario sc = two_lanes();
  // an overlapping lanelet running the other way over lanelet 1
  sc.lanelets[50] = straight(50, 50, 0, kLane);
  GoalState t;
  t.time_step = {0, 10};
  const auto r = find_route(sc, problem(Vec2(25, 1.75), {t}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->lanelets.front(), 1);
}

TEST(Routing, DrivableAreaIsTheUnionOfLanelets) {
  const Scenario sc = two_lanes();
  const core::DrivableArea area = drivable_area(sc);
  EXPECT_FALSE(area.empty());
  EXPECT_NEAR(area.area(), 150.0 * 2 * kLane, 1e-6);
}

// Neighbours whose bounds miss each other by a few centimetres (as in the shared real files): the
// seam closes for lanelets that say they are adjacent / connected, and only for them.
TEST(Routing, DrivableAreaClosesSeamsBetweenConnectedLanelets) {
  Scenario sc = two_lanes();
  for (int id : {11, 12, 13}) {
    for (auto* b : {&sc.lanelets.at(id).left_bound, &sc.lanelets.at(id).right_bound}) {
      for (Vec2& p : *b) p.y() += 0.04;  // a 4 cm slit between the two lanes
    }
  }
  for (Vec2& p : sc.lanelets.at(2).left_bound) p.x() += p.x() < 75.0 ? 0.05 : 0.0;  // and 5 cm between 1 and 2
  for (Vec2& p : sc.lanelets.at(2).right_bound) p.x() += p.x() < 75.0 ? 0.05 : 0.0;
  const core::OrientedBox changing_lanes{Vec2(25.0, kLane), 0.2, 4.5, 1.8};
  const core::OrientedBox across_the_joint{Vec2(50.0, 1.75), 0.0, 4.5, 1.8};
  const core::OrientedBox over_the_outer_edge{Vec2(25.0, 2 * kLane + 0.04 - 0.9 + 0.05), 0.0, 4.5, 1.8};  // 5 cm out
  const core::DrivableArea area = drivable_area(sc);
  EXPECT_TRUE(area.contains(changing_lanes));
  EXPECT_TRUE(area.contains(across_the_joint));
  EXPECT_FALSE(area.contains(over_the_outer_edge));  // the outer edge is not widened

  for (auto& [id, l] : sc.lanelets) {
    l.adjacent_left.reset();
    l.adjacent_right.reset();
    l.successors.clear();
    l.predecessors.clear();
  }
  const core::DrivableArea unconnected = drivable_area(sc);
  EXPECT_FALSE(unconnected.contains(changing_lanes));
  EXPECT_FALSE(unconnected.contains(across_the_joint));
}


// A start straddling the map's first edge (the DEU_test_* files put the ego's centre on it): the
// lanelet it enters gets an apron behind its entry edge, the other entries and every other edge
// stay where the map puts them.
TEST(Routing, AStartOnTheMapsEntryEdgeGetsAnApronBehindIt) {
  const Scenario sc = two_lanes();
  const core::OrientedBox start{Vec2(0.0, 1.75), 0.0, 4.5, 1.8};
  const core::OrientedBox beside{Vec2(0.0, kLane + 1.75), 0.0, 4.5, 1.8};  // the other lane's entry
  const core::OrientedBox far_behind{Vec2(-6.0, 1.75), 0.0, 4.5, 1.8};   // beyond the apron
  const core::OrientedBox off_the_side{Vec2(0.0, -0.5), 0.0, 4.5, 1.8};  // 1.4 m over the right edge
  const core::DrivableArea plain = drivable_area(sc);
  EXPECT_FALSE(plain.contains(start));
  const core::DrivableArea with_start = drivable_area(sc, &start);
  EXPECT_TRUE(with_start.contains(start));
  EXPECT_FALSE(with_start.contains(beside));
  EXPECT_FALSE(with_start.contains(far_behind));
  EXPECT_FALSE(with_start.contains(off_the_side));
  EXPECT_NEAR(with_start.area(), plain.area() + 4.5 * kLane, 1e-6);
  // A start inside the map adds nothing.
  const core::OrientedBox inside{Vec2(25.0, 1.75), 0.0, 4.5, 1.8};
  EXPECT_NEAR(drivable_area(sc, &inside).area(), plain.area(), 1e-9);
}

}  // namespace
}  // namespace uap::scenario
