// Reader tests on version-specific fixtures (test/data/v20xx.xml) and the model helpers.
#include "uap_scenario/io.hpp"
#include "uap_scenario/model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace uap::scenario {
namespace {

const std::string kData = UAP_TEST_DATA;

const Obstacle& obstacle(const Scenario& sc, int id) {
  for (const Obstacle& o : sc.obstacles) {
    if (o.id == id) return o;
  }
  throw std::out_of_range("no obstacle " + std::to_string(id));
}

TEST(Reader, Version2017aSecondsBecomeSteps) {
  const Scenario sc = read_scenario(kData + "/v2017a.xml");
  EXPECT_EQ(sc.version, "2017a");
  EXPECT_DOUBLE_EQ(sc.dt, 0.2);
  EXPECT_EQ(sc.benchmark_id, "ZAM_Fixture-1_1_T-1");
  EXPECT_EQ(sc.date, "2017-02-07");
  EXPECT_TRUE(sc.author.empty());
  ASSERT_EQ(sc.lanelets.size(), 2u);
  EXPECT_EQ(sc.lanelet(10).successors, std::vector<int>{11});
  EXPECT_EQ(sc.lanelet(11).predecessors, std::vector<int>{10});
  ASSERT_TRUE(sc.lanelet(10).speed_limit_mps);
  EXPECT_DOUBLE_EQ(*sc.lanelet(10).speed_limit_mps, 13.4112);
  EXPECT_EQ(sc.lanelet(10).right_bound.size(), 3u);

  // the first trajectory state becomes the initial state; t = 0.2 s, 0.4 s -> steps 1, 2
  const Obstacle& car = obstacle(sc, 20);
  EXPECT_EQ(car.role, ObstacleRole::dynamic_obstacle);
  EXPECT_EQ(car.type, core::ObstacleType::car);
  ASSERT_TRUE(car.initial_state);
  EXPECT_EQ(car.initial_state->time_step, 0);
  EXPECT_DOUBLE_EQ(car.initial_state->velocity, 10.0);
  EXPECT_DOUBLE_EQ(car.initial_state->acceleration.value_or(-1), 0.5);
  ASSERT_EQ(car.trajectory.size(), 2u);
  EXPECT_EQ(car.trajectory[0].time_step, 1);
  EXPECT_EQ(car.trajectory[1].time_step, 2);
  EXPECT_FALSE(car.trajectory[0].acceleration);
  EXPECT_EQ(car.last_step(), 2);

  // a static obstacle without any state: the rectangle's placement becomes its state
  const Obstacle& parked = obstacle(sc, 21);
  EXPECT_EQ(parked.role, ObstacleRole::static_obstacle);
  EXPECT_EQ(parked.type, core::ObstacleType::parked_vehicle);
  ASSERT_TRUE(parked.initial_state);
  EXPECT_DOUBLE_EQ(parked.initial_state->position.x(), 80.0);
  EXPECT_DOUBLE_EQ(parked.initial_state->orientation, 0.1);
  const auto& rect = std::get<Rectangle>(parked.shape);
  EXPECT_DOUBLE_EQ(rect.center.norm(), 0.0);
  EXPECT_DOUBLE_EQ(rect.orientation, 0.0);
  EXPECT_EQ(sc.count(ObstacleRole::static_obstacle), 1u);
  EXPECT_EQ(sc.count(ObstacleRole::dynamic_obstacle), 1u);

  // goalRegion/state with its time in seconds: [1 s, 3 s] at dt 0.2 -> steps [5, 15]
  ASSERT_EQ(sc.planning_problems.size(), 1u);
  const PlanningProblem& pp = sc.planning_problems[0];
  EXPECT_EQ(pp.id, 30);
  ASSERT_EQ(pp.goals.size(), 1u);
  EXPECT_EQ(pp.goals[0].time_step.lo, 5);
  EXPECT_EQ(pp.goals[0].time_step.hi, 15);
  ASSERT_TRUE(pp.goals[0].orientation);
  EXPECT_DOUBLE_EQ(pp.goals[0].orientation->lo, -0.5);
  ASSERT_TRUE(pp.goals[0].position);
  ASSERT_EQ(pp.goals[0].position->shapes.size(), 1u);
  EXPECT_DOUBLE_EQ(std::get<Rectangle>(pp.goals[0].position->shapes[0]).center.x(), 90.0);
  EXPECT_FALSE(pp.goals[0].velocity);
}

TEST(Reader, Version2018aCirclePolygonAndGoalStates) {
  const Scenario sc = read_scenario(kData + "/v2018a.xml");
  EXPECT_EQ(sc.author, "A. Author");
  EXPECT_EQ(sc.affiliation, "Some University & Lab");
  EXPECT_EQ(sc.source, "hand-crafted");
  EXPECT_EQ(sc.tags, (std::vector<std::string>{"urban", "intersection"}));
  const Obstacle& bike = obstacle(sc, 2);
  EXPECT_EQ(bike.type, core::ObstacleType::bicycle);
  EXPECT_DOUBLE_EQ(std::get<Circle>(bike.shape).radius, 0.9);
  EXPECT_DOUBLE_EQ(bike.length(), 1.8);
  // t = 0.5 s and 0.6000000000000001 s at dt 0.1 -> steps 5 and 6
  EXPECT_EQ(bike.initial_state->time_step, 5);
  ASSERT_EQ(bike.trajectory.size(), 1u);
  EXPECT_EQ(bike.trajectory[0].time_step, 6);
  EXPECT_FALSE(bike.state_at(4));
  EXPECT_TRUE(bike.state_at(5));
  EXPECT_DOUBLE_EQ(bike.state_at(6)->position.x(), 1.4);

  const Obstacle& unknown = obstacle(sc, 3);
  EXPECT_EQ(unknown.type, core::ObstacleType::unknown);
  EXPECT_EQ(std::get<Polygon>(unknown.shape).points.size(), 4u);
  EXPECT_DOUBLE_EQ(unknown.length(), 2.0);
  EXPECT_DOUBLE_EQ(unknown.width(), 1.0);

  const PlanningProblem& pp = sc.planning_problems.at(0);
  ASSERT_EQ(pp.goals.size(), 2u);
  EXPECT_EQ(pp.goals[0].time_step.lo, 15);
  EXPECT_EQ(pp.goals[0].time_step.hi, 25);
  EXPECT_DOUBLE_EQ(std::get<Circle>(pp.goals[0].position->shapes.at(0)).center.x(), 25.0);
  EXPECT_DOUBLE_EQ(pp.goals[0].velocity->hi, 8.0);
  EXPECT_EQ(std::get<Polygon>(pp.goals[1].position->shapes.at(0)).points.size(), 3u);
  EXPECT_EQ(pp.goals[1].time_step.hi, 50);
}

TEST(Reader, Version2018bStepsIntervalsAndShapePositions) {
  const Scenario sc = read_scenario(kData + "/v2018b.xml");  // no XML declaration
  EXPECT_EQ(sc.version, "2018b");
  // exponent notation
  EXPECT_DOUBLE_EQ(sc.lanelet(100).left_bound[0].x(), -15.0);
  EXPECT_DOUBLE_EQ(sc.lanelet(100).left_bound[1].x(), 150.0);
  ASSERT_TRUE(sc.lanelet(100).adjacent_left);
  EXPECT_EQ(sc.lanelet(100).adjacent_left->ref, 101);
  EXPECT_EQ(sc.lanelet(100).adjacent_left->direction, DrivingDirection::opposite);
  EXPECT_DOUBLE_EQ(*sc.lanelet(100).speed_limit_mps, 22.352);

  const Obstacle& truck = obstacle(sc, 200);
  ASSERT_TRUE(truck.initial_state);
  // position given as a rectangle -> its centre; intervals -> their midpoints
  EXPECT_DOUBLE_EQ(truck.initial_state->position.x(), 10.0);
  EXPECT_DOUBLE_EQ(truck.initial_state->position.y(), 1.8);
  EXPECT_DOUBLE_EQ(truck.initial_state->orientation, 0.1);
  EXPECT_DOUBLE_EQ(truck.initial_state->velocity, 21.0);
  EXPECT_DOUBLE_EQ(*truck.initial_state->acceleration, -6.24152924796e-05);
  ASSERT_EQ(truck.trajectory.size(), 2u);
  EXPECT_EQ(truck.trajectory.front().time_step, 1);
  EXPECT_DOUBLE_EQ(truck.trajectory.front().yaw_rate.value_or(-1), 0.01);
  EXPECT_DOUBLE_EQ(truck.trajectory.front().slip_angle.value_or(-1), 0.0);
  EXPECT_DOUBLE_EQ(truck.length(), 12.0);
  EXPECT_DOUBLE_EQ(truck.width(), 2.5);

  const Obstacle& parked = obstacle(sc, 201);
  EXPECT_EQ(parked.role, ObstacleRole::static_obstacle);
  EXPECT_DOUBLE_EQ(parked.initial_state->velocity, 0.0);  // absent velocity reads as 0
  // static obstacles come first (the writer's and 2020a's order)
  EXPECT_EQ(sc.obstacles.front().id, 201);

  const GoalState& g = sc.planning_problems.at(0).goals.at(0);
  EXPECT_EQ(g.time_step.lo, 30);
  EXPECT_EQ(g.time_step.hi, 31);
  EXPECT_EQ(g.position->lanelets, std::vector<int>{100});
  EXPECT_TRUE(g.position->shapes.empty());
  EXPECT_DOUBLE_EQ(g.velocity->hi, 18.1298);
}

TEST(Reader, Version2020aAllObstacleKindsAndGoals) {
  const Scenario sc = read_scenario(kData + "/v2020a.xml");
  EXPECT_EQ(sc.version, "2020a");
  // scenarioTags and a leftover tags attribute, without duplicates
  EXPECT_EQ(sc.tags, (std::vector<std::string>{"legacy_tag", "urban", "multi_lane"}));
  ASSERT_EQ(sc.lanelets.size(), 4u);
  const Lanelet& l1 = sc.lanelet(1);
  EXPECT_EQ(l1.left_marking, "dashed");
  EXPECT_EQ(l1.right_marking, "solid");
  EXPECT_EQ(l1.types, (std::vector<std::string>{"urban", "mainCarriageWay"}));
  EXPECT_EQ(l1.adjacent_left->ref, 2);
  EXPECT_EQ(l1.adjacent_left->direction, DrivingDirection::same);
  EXPECT_EQ(l1.successors, std::vector<int>{3});  // a forward reference
  // 2020a speed limit: the referenced 274 sign; lanelet 2 references a stop sign only
  ASSERT_TRUE(l1.speed_limit_mps);
  EXPECT_DOUBLE_EQ(*l1.speed_limit_mps, 13.88888888888889);
  EXPECT_FALSE(sc.lanelet(2).speed_limit_mps);
  EXPECT_TRUE(sc.lanelet(2).left_marking.empty());

  EXPECT_EQ(sc.count(ObstacleRole::static_obstacle), 1u);
  EXPECT_EQ(sc.count(ObstacleRole::dynamic_obstacle), 2u);
  EXPECT_EQ(sc.count(ObstacleRole::environment_obstacle), 1u);
  EXPECT_EQ(sc.count(ObstacleRole::phantom_obstacle), 1u);

  const Obstacle& st = obstacle(sc, 80);
  EXPECT_EQ(std::get<Circle>(st.shape).center.x(), 0.5);
  EXPECT_DOUBLE_EQ(st.initial_state->position.x(), 90.0);

  // the trajectory repeats the initial step: that state is dropped (initialState wins)
  const Obstacle& car = obstacle(sc, 81);
  ASSERT_EQ(car.trajectory.size(), 2u);
  EXPECT_EQ(car.trajectory.front().time_step, 1);
  EXPECT_DOUBLE_EQ(car.initial_state->yaw_rate.value_or(-1), 0.0);

  // an occupancy-set obstacle
  const Obstacle& ped = obstacle(sc, 82);
  EXPECT_EQ(ped.type, core::ObstacleType::pedestrian);
  EXPECT_TRUE(ped.trajectory.empty());
  ASSERT_EQ(ped.occupancy_set.size(), 2u);
  EXPECT_EQ(ped.occupancy_set[0].time.lo, 1);
  EXPECT_EQ(ped.occupancy_set[0].time.hi, 1);
  EXPECT_EQ(ped.occupancy_set[1].time.lo, 2);
  EXPECT_EQ(ped.occupancy_set[1].time.hi, 3);
  ASSERT_EQ(ped.occupancy_set[1].shapes.size(), 2u);
  EXPECT_TRUE(std::holds_alternative<Circle>(ped.occupancy_set[1].shapes[0]));
  EXPECT_TRUE(std::holds_alternative<Rectangle>(ped.occupancy_set[1].shapes[1]));
  EXPECT_EQ(ped.last_step(), 3);

  const Obstacle& building = obstacle(sc, 83);
  EXPECT_EQ(building.type, core::ObstacleType::building);
  EXPECT_FALSE(building.initial_state);
  EXPECT_FALSE(building.state_at(0));

  const Obstacle& phantom = obstacle(sc, 84);
  EXPECT_FALSE(phantom.initial_state);
  EXPECT_EQ(phantom.occupancy_set.size(), 1u);
  EXPECT_EQ(phantom.last_step(), 5);

  ASSERT_EQ(sc.planning_problems.size(), 2u);
  // lanelet-only goal with several refs
  const GoalState& lanelet_goal = sc.planning_problems[0].goals.at(0);
  EXPECT_EQ(lanelet_goal.position->lanelets, (std::vector<int>{4, 3}));
  EXPECT_FALSE(lanelet_goal.velocity);
  EXPECT_FALSE(lanelet_goal.orientation);
  // time-only goal
  const GoalState& time_goal = sc.planning_problems[1].goals.at(0);
  EXPECT_FALSE(time_goal.position);
  EXPECT_EQ(time_goal.time_step.lo, 50);
  EXPECT_EQ(time_goal.time_step.hi, 50);
  EXPECT_FALSE(sc.planning_problems[1].initial_state.acceleration);
}

TEST(Reader, UnknownElementsAreSkipped) {
  const std::string xml = R"(<commonRoad commonRoadVersion="2020a" timeStepSize="0.1" benchmarkID="X">
    <comment>anything</comment>
    <futureElement a="1"><nested/></futureElement>
    <lanelet id="1">
      <leftBound><point><x>0</x><y>1</y></point><point><x>1</x><y>1</y></point></leftBound>
      <rightBound><point><x>0</x><y>0</y></point><point><x>1</x><y>0</y></point></rightBound>
      <type>urban</type>
    </lanelet>
  </commonRoad>)";
  const Scenario sc = read_scenario_string(xml, "unknown.xml");
  EXPECT_EQ(sc.lanelets.size(), 1u);
}

TEST(Reader, PointMassStateVelocityComponents) {
  const std::string xml = R"(<commonRoad commonRoadVersion="2018b" timeStepSize="0.1" benchmarkID="X">
    <lanelet id="1">
      <leftBound><point><x>0</x><y>3</y></point><point><x>10</x><y>3</y></point></leftBound>
      <rightBound><point><x>0</x><y>0</y></point><point><x>10</x><y>0</y></point></rightBound>
    </lanelet>
    <obstacle id="1"><role>dynamic</role><type>car</type>
      <shape><rectangle><length>4</length><width>2</width></rectangle></shape>
      <initialState><position><point><x>0</x><y>0</y></point></position><orientation><exact>0</exact></orientation>
        <time><exact>0</exact></time><velocity><exact>3</exact></velocity></initialState>
      <trajectory>
        <state><position><point><x>0.3</x><y>0.4</y></point></position><time><exact>1</exact></time>
          <velocity><exact>3</exact></velocity><velocityY><exact>4</exact></velocityY></state>
        <state><distance><exact>1</exact></distance><time><exact>2</exact></time></state>
      </trajectory>
    </obstacle></commonRoad>)";
  const Scenario sc = read_scenario_string(xml, "pm.xml");
  const Obstacle& o = sc.obstacles.at(0);
  // the curvilinear (`distance`) state has no position: skipped on purpose
  ASSERT_EQ(o.trajectory.size(), 1u);
  EXPECT_DOUBLE_EQ(o.trajectory[0].velocity, 5.0);
  EXPECT_DOUBLE_EQ(o.trajectory[0].orientation, std::atan2(4.0, 3.0));
}

TEST(Model, CenterLineAveragesBounds) {
  Lanelet l;
  l.left_bound = {Vec2(0, 2), Vec2(10, 2)};
  l.right_bound = {Vec2(0, 0), Vec2(5, 0), Vec2(10, 0)};
  const auto c = l.center_line();
  ASSERT_EQ(c.size(), 3u);
  EXPECT_DOUBLE_EQ(c[0].y(), 1.0);
  EXPECT_DOUBLE_EQ(c[1].x(), 5.0);
  EXPECT_DOUBLE_EQ(c[1].y(), 1.0);
  EXPECT_DOUBLE_EQ(c[2].x(), 10.0);

  l.right_bound = {Vec2(0, 0), Vec2(10, 0)};
  const auto d = l.center_line();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_DOUBLE_EQ(d[1].y(), 1.0);
}

TEST(Model, ShapePolygonPlacesAndRotates) {
  const Shape rect = Rectangle{4.0, 2.0, 0.0, Vec2::Zero()};
  const auto p = shape_polygon(rect, Vec2(10, 5), M_PI / 2);
  ASSERT_EQ(p.size(), 4u);
  // rotated by 90 deg: the length runs along y
  double max_y = -1e9;
  double max_x = -1e9;
  for (const Vec2& v : p) {
    max_y = std::max(max_y, v.y());
    max_x = std::max(max_x, v.x());
  }
  EXPECT_NEAR(max_y, 7.0, 1e-12);
  EXPECT_NEAR(max_x, 11.0, 1e-12);
  EXPECT_GT(core::signed_area(p), 0.0);

  const Shape circle = Circle{1.0, Vec2(1, 0)};
  const auto c = shape_polygon(circle, Vec2(0, 0), M_PI);
  EXPECT_EQ(c.size(), 16u);
  Vec2 m = Vec2::Zero();
  for (const Vec2& v : c) m += v;
  m /= 16.0;
  EXPECT_NEAR(m.x(), -1.0, 1e-12);  // the offset centre turns with the obstacle

  // a clockwise, closed polygon comes back counter-clockwise and open
  const Shape poly = Polygon{{Vec2(0, 0), Vec2(0, 1), Vec2(1, 1), Vec2(1, 0), Vec2(0, 0)}};
  const auto q = shape_polygon(poly, Vec2::Zero(), 0.0);
  EXPECT_EQ(q.size(), 4u);
  EXPECT_GT(core::signed_area(q), 0.0);
}

ObstacleState at(int t, double x) {
  ObstacleState s;
  s.time_step = t;
  s.position = Vec2(x, 0);
  s.velocity = 1.0;
  return s;
}

TEST(Model, StateAtAndLastStep) {
  Obstacle o;
  o.initial_state = at(3, 0);
  for (int t = 4; t <= 6; ++t) o.trajectory.push_back(at(t, t));
  EXPECT_FALSE(o.state_at(2));
  EXPECT_EQ(o.state_at(3)->time_step, 3);
  EXPECT_DOUBLE_EQ(o.state_at(5)->position.x(), 5.0);
  EXPECT_FALSE(o.state_at(7));
  EXPECT_EQ(o.last_step(), 6);
  // a gap in the trajectory: found by search
  o.trajectory.erase(o.trajectory.begin());
  EXPECT_DOUBLE_EQ(o.state_at(6)->position.x(), 6.0);
  EXPECT_FALSE(o.state_at(4));
}

TEST(Model, ToStateCopiesTheRecordedStateAtTheGivenTime) {
  ObstacleState st;
  st.time_step = 7;
  st.position = Vec2(3.0, -4.0);
  st.orientation = 0.3;
  st.velocity = 12.5;
  const core::State a = to_state(st, 0.9);
  EXPECT_DOUBLE_EQ(a.t_s, 0.9);
  EXPECT_DOUBLE_EQ(a.x, 3.0);
  EXPECT_DOUBLE_EQ(a.y, -4.0);
  EXPECT_DOUBLE_EQ(a.yaw, 0.3);
  EXPECT_DOUBLE_EQ(a.v, 12.5);
  EXPECT_DOUBLE_EQ(a.a, 0.0);  // no recorded acceleration
  st.acceleration = -2.0;
  EXPECT_DOUBLE_EQ(to_state(st, 0.0).a, -2.0);
}

TEST(Model, LaneletLookupNamesTheId) {
  Scenario sc;
  try {
    (void)sc.lanelet(42);
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("42"), std::string::npos);
  }
}

}  // namespace
}  // namespace uap::scenario
