// RefinerNlp: Ipopt's derivative checker (first and second order) on random instances with obstacles.
#include "scenes.hpp"
#include "uap_refiner/nlp.hpp"

#include <gtest/gtest.h>

#include <coin/IpJournalist.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

namespace uap::refiner {
namespace {

// Collects everything Ipopt prints at or below its level, for the derivative checker's verdict.
class CaptureJournal : public Ipopt::Journal {
 public:
  CaptureJournal() : Ipopt::Journal("capture", Ipopt::J_SUMMARY) {}
  std::string text;

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) override { text += str; }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* pformat, va_list ap) override {
    char buf[4096];
    std::vsnprintf(buf, sizeof buf, pformat, ap);
    text += buf;
  }
  void FlushBufferImpl() override {}
};

RefinerProblem random_problem(unsigned seed, const core::ReferencePath& ref, core::PredictionSet& preds, int N = 30) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uv(3.0, 15.0), un(-0.4, 0.4), ua(-2.0, 2.0), uk(-0.02, 0.02);
  preds = test::random_predictions(rng, 4, 30);
  const double v0 = uv(rng);
  core::PlanningContext ctx = test::context(ref, &preds, v0, un(rng));
  ctx.ego.a = ua(rng);
  ctx.ego.curvature = uk(rng);
  core::Trajectory warm = test::straight_warm_start(v0, 30, ctx.ego.y);
  for (std::size_t k = 1; k < warm.states.size(); ++k) {
    warm.states[k].y += un(rng);
    warm.states[k].yaw = un(rng) * 0.5;
    warm.states[k].v += un(rng);
    warm.states[k].a = ua(rng);
    warm.states[k].curvature = uk(rng);
  }
  RefinerConfig cfg;
  cfg.risk.cutoff_m = 1e3;  // keep every term: the checker should see them all
  cfg.horizon_steps = N;
  cfg.weights.steering_rate_abs = 3.0;  // off by default: the checker must see it
  cfg.weights.steering_rate_abs_eps = 0.05;
  return build_problem(ctx, warm, uv(rng), cfg);
}

class DerivativeCheck : public ::testing::TestWithParam<unsigned> {};

TEST_P(DerivativeCheck, FirstAndSecondOrderAgreeWithFiniteDifferences) {
  const core::ReferencePath ref = test::straight_path();
  core::PredictionSet preds;
  // 15 steps: the second-order checker's cost grows with variables x constraints
  RefinerProblem problem = random_problem(GetParam(), ref, preds, 15);
  ASSERT_GT(problem.risk.size(), 100U);
  RefinerConfig cfg;  // built-in options (an options file's values could not be overridden below)
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = make_ipopt_application(cfg);
  app->Options()->SetStringValue("derivative_test", "second-order");
  app->Options()->SetNumericValue("derivative_test_tol", 1e-4);
  app->Options()->SetNumericValue("derivative_test_perturbation", 1e-7);
  app->Options()->SetNumericValue("point_perturbation_radius", 0.5);
  Ipopt::SmartPtr<CaptureJournal> journal = new CaptureJournal();
  ASSERT_TRUE(app->Jnlst()->AddJournal(Ipopt::GetRawPtr(journal)));
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new RefinerNlp(std::move(problem));
  ASSERT_TRUE(app->Options()->SetIntegerValue("max_iter", 0));  // check only, no solve
  (void)app->OptimizeTNLP(nlp);
  EXPECT_NE(journal->text.find("Starting derivative checker for second derivatives"), std::string::npos)
      << journal->text;
  EXPECT_NE(journal->text.find("No errors detected by derivative checker"), std::string::npos) << journal->text;
  EXPECT_EQ(journal->text.find("Derivative checker detected"), std::string::npos) << journal->text;
}

INSTANTIATE_TEST_SUITE_P(RandomInstances, DerivativeCheck, ::testing::Values(1U, 2U, 3U));

TEST(RefinerNlp, ShiftingAPointByOneStepMovesEveryStepsValuesForward) {
  const int N = 4;
  const int n = RefinerNlp::kVarsPerStep * N + 5, m = 7 * N + 1;
  NlpPoint p;
  for (int i = 0; i < n; ++i) {
    p.x.push_back(i);
    p.z_l.push_back(1000 + i);
    p.z_u.push_back(2000 + i);
  }
  for (int j = 0; j < m; ++j) p.lambda.push_back(3000 + j);
  const int V = 6;  // per step: x, y, yaw, v, a, kappa
  p.x[V * N + 3] = 10.0;  // the last speed, for the Euler step
  const NlpPoint q = shifted_by_one_step(p, N, 0.1);
  ASSERT_EQ(q.x.size(), p.x.size());
  for (int k = 0; k < N; ++k) {
    for (int s = 0; s < 4; ++s) EXPECT_EQ(q.x[V * k + s], p.x[V * (k + 1) + s]) << k << " " << s;  // states
    for (int s = 4; s < 6; ++s) {  // inputs: from the next step, the last ones repeated
      EXPECT_EQ(q.x[V * k + s], p.x[V * std::min(k + 1, N - 1) + s]) << k << " " << s;
      EXPECT_EQ(q.z_l[V * k + s], p.z_l[V * std::min(k + 1, N - 1) + s]);
    }
  }
  // the last state: one Euler step on from the previous last one (x += dt v cos yaw, v += dt a)
  const double yaw = p.x[V * N + 2], a = p.x[V * (N - 1) + 4];
  EXPECT_DOUBLE_EQ(q.x[V * N + 0], p.x[V * N + 0] + 0.1 * 10.0 * std::cos(yaw));
  EXPECT_DOUBLE_EQ(q.x[V * N + 3], 10.0 + 0.1 * a);
  EXPECT_EQ(q.x[n - 1], p.x[n - 1]);  // the mean speed stays
  for (int k = 0; k + 1 < N; ++k) {
    for (int r = 0; r < 7; ++r) EXPECT_EQ(q.lambda[7 * k + r], p.lambda[7 * (k + 1) + r]);
  }
  EXPECT_EQ(q.lambda[7 * (N - 1)], p.lambda[7 * (N - 1)]);  // the last rows repeat
  EXPECT_EQ(q.lambda[m - 1], p.lambda[m - 1]);
  // a point of another size is no start
  EXPECT_TRUE(shifted_by_one_step(p, N + 1, 0.1).empty());
  p.lambda.pop_back();
  EXPECT_TRUE(shifted_by_one_step(p, N, 0.1).empty());
}

TEST(RefinerNlp, SizesMatchTheLayout) {
  const core::ReferencePath ref = test::straight_path();
  core::PredictionSet preds;
  RefinerNlp nlp(random_problem(7, ref, preds));
  Ipopt::Index n = 0, m = 0, nj = 0, nh = 0;
  Ipopt::TNLP::IndexStyleEnum style{};
  ASSERT_TRUE(nlp.get_nlp_info(n, m, nj, nh, style));
  EXPECT_EQ(n, 6 * 30 + 4 + 1);         // states 0..N, inputs 0..N-1, the mean speed
  EXPECT_EQ(m, 7 * 30 + 1);             // 7 rows per step, the mean-speed row
  EXPECT_EQ(nj, 21 * 30 + 30 + 1);
  EXPECT_EQ(nh, 21 * 30 + 10 + 2 * 29 + 1);
}

}  // namespace
}  // namespace uap::refiner
