// Road-boundary check: the family / enclosing-box search finds exactly the first off-road step
// that one query per footprint finds, on curved roads, narrowings and at several speeds.
#include "uap_sampling_planner/road_boundary.hpp"
#include "uap_sampling_planner/sampling_planner.hpp"

#include "test_doubles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace uap::planning {

namespace {

/// A two-lane arc of radius R (ego lane centre), inner lane to the left, as in the benchmark.
core::DrivableArea arc_road(double R, double sweep) {
  std::vector<core::Vec2> left, right;
  for (int i = 0; i <= 120; ++i) {
    const double a = sweep * i / 120;
    left.emplace_back((R - 5.25) * std::cos(a), (R - 5.25) * std::sin(a));
    right.emplace_back((R + 1.75) * std::cos(a), (R + 1.75) * std::sin(a));
  }
  return core::DrivableArea({core::lanelet_polygon(left, right)});
}

/// Compares every checked candidate of the planner's last cycle with the per-step reference.
void expect_same_as_per_step(const SamplingPlanner& planner, const core::PlanResult& plan,
                             const core::VehicleParameters& vehicle, const core::DrivableArea& area, int& off_road,
                             int& inside) {
  const auto& info = planner.last_details().info;
  ASSERT_EQ(info.size(), plan.candidates.size());
  for (std::size_t i = 0; i < info.size(); ++i) {
    if (plan.candidates[i].tier == core::CandidateTier::infeasible) continue;
    const int want = first_off_road_step_per_step(plan.candidates[i].trajectory, vehicle, area);
    EXPECT_EQ(info[i].off_road_step, want) << "candidate " << i;
    EXPECT_EQ(plan.candidates[i].tier == core::CandidateTier::off_road, want >= 0) << "candidate " << i;
    (want >= 0 ? off_road : inside) += 1;
  }
}

}  // namespace

TEST(RoadBoundary, PerStepReferenceFindsTheFirstStepOutside) {
  const core::DrivableArea area = testing::rectangle_area(-10.0, 100.0, -2.0, 2.0);
  const core::VehicleParameters veh;
  core::Trajectory tr;
  for (int k = 0; k <= 30; ++k) {
    core::State s;
    s.x = k * 1.0;
    s.y = k < 12 ? 0.0 : 0.1 * (k - 12);  // drifts left from step 12; |y| + w/2 > 2 from y > 1.195
    tr.states.push_back(s);
  }
  EXPECT_EQ(first_off_road_step_per_step(tr, veh, area), 24);
  tr.states.resize(20);
  EXPECT_EQ(first_off_road_step_per_step(tr, veh, area), -1);
}

TEST(RoadBoundary, FamiliesAgreeWithOneQueryPerFootprintOnACurvedRoad) {
  const double R = 150.0;
  const core::ReferencePath ref = testing::circle_path(R, 1.2);
  const core::DrivableArea area = arc_road(R, 1.2);
  int off_road = 0, inside = 0;
  for (const int group : {1, 8, 30}) {
    SamplingPlannerConfig cfg;
    cfg.checks.boundary_group_steps = group;
    SamplingPlanner planner(cfg);
    for (const double v : {1.5, 10.0, 25.0}) {
      for (const double d0 : {0.0, 1.0, 3.5}) {
        const double a = 0.2;
        core::State ego;
        ego.x = (R - d0) * std::cos(a);
        ego.y = (R - d0) * std::sin(a);
        ego.yaw = a + std::numbers::pi / 2;
        ego.v = v;
        ego.curvature = 1.0 / (R - d0);
        core::PlanningContext ctx;
        ctx.ego = ego;
        ctx.reference = &ref;
        ctx.drivable = &area;
        const core::PlanResult plan = planner.plan(ctx);
        expect_same_as_per_step(planner, plan, ctx.vehicle, area, off_road, inside);
      }
    }
  }
  EXPECT_GT(off_road, 500);  // both kinds occur, or the comparison says little
  EXPECT_GT(inside, 500);
}

TEST(RoadBoundary, FamiliesAgreeWithOneQueryPerFootprintAtANarrowing) {
  // Two lanes that narrow to one 40 m ahead: a notch the enclosing boxes must not jump over.
  const core::ReferencePath ref = testing::straight_path(-20.0, 300.0);
  const core::DrivableArea area({{core::Vec2(-30, -1.75), core::Vec2(300, -1.75), core::Vec2(300, 1.75), core::Vec2(-30, 1.75)},
                                 {core::Vec2(-30, 1.0), core::Vec2(40, 1.0), core::Vec2(40, 5.25), core::Vec2(-30, 5.25)}});
  SamplingPlanner planner;
  int off_road = 0, inside = 0;
  for (const double v : {2.0, 12.0, 20.0}) {
    for (const double y : {0.0, 3.5}) {
      core::PlanningContext ctx;
      ctx.ego.x = 10.0;
      ctx.ego.y = y;
      ctx.ego.v = v;
      ctx.reference = &ref;
      ctx.drivable = &area;
      const core::PlanResult plan = planner.plan(ctx);
      expect_same_as_per_step(planner, plan, ctx.vehicle, area, off_road, inside);
    }
  }
  EXPECT_GT(off_road, 100);
  EXPECT_GT(inside, 100);
}

TEST(RoadBoundary, AFamilyInsideCostsFewerQueriesThanItsFootprints) {
  const core::ReferencePath ref = testing::straight_path(-20.0, 300.0);
  const core::DrivableArea area = testing::rectangle_area(-30.0, 300.0, -6.0, 6.0);
  SamplingPlannerConfig cfg;
  CandidateGenerator gen(cfg);
  core::State ego;
  ego.v = 10.0;
  std::vector<core::Candidate> cands;
  std::vector<CandidateInfo> info;
  std::vector<core::Vec2> headings;
  const core::VehicleParameters veh;
  gen.generate(ref, FrenetStart::from(ref.to_frenet(ego)), ego, veh, {}, cands, info, nullptr, &headings);
  // Lane-keeping candidates (d = 0) at every end velocity: one family.
  std::vector<int> family;
  for (int j = 0; j < 15; ++j) family.push_back(7 * 15 + j);
  std::vector<int> off(cands.size(), -2);
  const RoadBoundaryCheck check(area, veh, 8);
  check.run(cands, headings, 31, family, off);
  for (int j = 0; j < 15; ++j) EXPECT_EQ(off[static_cast<std::size_t>(7 * 15 + j)], -1);
  EXPECT_LE(check.queries(), 4 * 2);  // 4 runs of steps, about one query each (vs 15 x 30 footprints)
  EXPECT_EQ(off[0], -2);              // candidates outside the family are left alone
}

}  // namespace uap::planning
