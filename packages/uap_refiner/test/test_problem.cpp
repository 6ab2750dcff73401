// build_problem: the risk terms' harm is uap_risk's ignore-angle injury model of the same encounter.
#include "scenes.hpp"
#include "uap_refiner/problem.hpp"

#include "uap_risk/harm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace uap::refiner {
namespace {

// The refiner keeps its own copy of the coefficients (DESIGN §3: no planner depends on uap_risk);
// this test is what keeps the copy equal to the model the rest of the system uses.
TEST(RefinerProblem, RiskTermHarmIsUapRisksIgnoreAngleInjuryOfTheEncounter) {
  struct Encounter {
    double v_ego, v_obs, yaw_obs;
  };
  const double pi = std::numbers::pi;
  // dv 0 (the floor holds), 10, 20 head-on, 22.4 crossing, 30 head-on
  const Encounter encounters[] = {{10.0, 10.0, 0.0}, {10.0, 0.0, 0.0}, {15.0, 5.0, pi}, {20.0, 10.0, pi / 2.0},
                                  {25.0, 5.0, pi}};
  const core::ReferencePath ref = test::straight_path();
  RefinerConfig shipped = load_refiner_config(UAP_REFINER_CONFIG);
  RefinerConfig defaults;
  for (RefinerConfig* cfg : {&shipped, &defaults}) {
    cfg->risk.cutoff_m = 1e3;  // keep every term
    for (const Encounter& e : encounters) {
      const int steps = 30;
      core::ObstaclePrediction o(1, core::ObstacleType::car, 4.5, 1.8, 1, 1, steps);
      o.set_weight(0, 0, 1.0);
      o.set_initial_speed(e.v_obs);
      o.set_initial_heading(e.yaw_obs);
      const core::Vec2 vel = e.v_obs * core::Vec2(std::cos(e.yaw_obs), std::sin(e.yaw_obs));
      for (int t = 0; t < steps; ++t) {
        o.at(0, 0, t).mean = core::Vec2(20.0, 3.0) + (t + 1) * 0.1 * vel;
        o.at(0, 0, t).cov = 0.1 * core::Mat2::Identity();
      }
      core::PredictionSet preds;
      preds.dt_s = 0.1;
      preds.obstacles.push_back(o);
      const core::PlanningContext ctx = test::context(ref, &preds, e.v_ego);
      const RefinerProblem p = build_problem(ctx, test::straight_warm_start(e.v_ego, steps), e.v_ego, *cfg);
      ASSERT_EQ(p.risk.size(), static_cast<std::size_t>(steps));

      const double dv = risk::relative_speed(e.v_ego, 0.0, e.v_obs, e.yaw_obs);
      const double injury = risk::occupant_injury(dv, risk::ImpactArea::front, risk::HarmModel::ignore_angle);
      const double expected = std::max(cfg->risk.harm_min, injury);
      for (const RiskTerm& term : p.risk) {
        // one member, one mode: coeff = w_r * h
        EXPECT_NEAR(term.coeff / cfg->weights.risk, expected, 1e-12) << "dv " << dv << " step " << term.step;
      }
      if (dv == 0.0) {
        EXPECT_LT(injury, cfg->risk.harm_min);  // the floor is the refiner's own (uap_risk has none)
      } else {
        EXPECT_GT(injury, cfg->risk.harm_min) << "dv " << dv;  // these compare the logistics themselves
      }
    }
  }
}

}  // namespace
}  // namespace uap::refiner
