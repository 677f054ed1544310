// The pseudo_transient driver on scalar problems solved by hand:
//  - R(w) = -(w - 1) with exact steps (1/dt + 1) dw = R and the SER law dt_{k+1} = dt_k |R_k| / |R_{k+1}|:
//    each step divides the error by 1 + dt_k, so dt runs through 1, 2, 6, 42, 1806 (dt_{k+1} =
//    dt_k (1 + dt_k)) and the error falls by 2, 3, 7, 43, 1807 (Sylvester's sequence): 6 orders
//    of drop take 5 steps (log10(2 3 7 43 1807) = 6.51, after 4 steps 3.26);
//  - R(w) = 1/w - 1 from w = 3, with w > 0 admissible: at dt = 100 and 10 the step overshoots
//    to w < 0, so dt is cut twice and the first accepted step, at dt = 1, lands on
//    3 - (2/3) / (1 + 1/9) = 2.4; with one retry allowed the solve fails and says so;
//  - a trial whose residual grew beyond max_residual_growth is rejected like an inadmissible one;
//  - a stage hook that switches the residual spends a step number and raises residual0.
#include <gtest/gtest.h>

#include <cmath>

#include "aerohopf/stability/pseudo_transient.hpp"

namespace aerohopf::stability {
namespace {

PtcNorm abs_norm(const std::vector<double>& r) { return PtcNorm{std::abs(r[0]), 0}; }

double ser(const PtcAccepted& a) { return a.size * a.residual_old / std::max(a.residual_new, 1e-300); }

/// dw/dt = f(w) with f' known: the exact solve of (1/dt - f'(w)) dw = f(w).
PseudoTransientProblem scalar_problem(double (*f)(double), double (*df)(double)) {
  PseudoTransientProblem pb;
  pb.residual = [f](const std::vector<double>& w, std::vector<double>& r) { r[0] = f(w[0]); };
  pb.norm = abs_norm;
  pb.solve = [f, df](const std::vector<double>& w, const std::vector<double>& r, const PtcStepInfo& info,
                     std::vector<double>& dw) {
    EXPECT_EQ(r[0], f(w[0]));
    dw[0] = r[0] / (1.0 / info.size - df(w[0]));
    return PtcLinearResult{true, 1, 0.0, {}};
  };
  pb.next_size = ser;
  return pb;
}

double linear(double w) { return -(w - 1.0); }
double linear_slope(double) { return -1.0; }
double inverse(double w) { return 1.0 / w - 1.0; }
double inverse_slope(double w) { return -1.0 / (w * w); }

TEST(PseudoTransient, SerLawOnALinearScalarProblemTakesSylvesterSteps) {
  const PseudoTransientProblem pb = scalar_problem(linear, linear_slope);
  PseudoTransientOptions o;
  o.size_start = 1.0;
  o.drop_orders = 6.0;
  std::vector<double> w{11.0};  // error 10
  const PseudoTransientResult r = pseudo_transient(pb, w, o);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.status, PtcStatus::Converged);
  ASSERT_EQ(r.steps, 5);
  ASSERT_EQ(r.history.size(), 5u);
  const double dt[] = {1.0, 2.0, 6.0, 42.0, 1806.0};
  double error = 10.0;
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(r.history[k].step, k + 1);
    EXPECT_NEAR(r.history[k].size, dt[k], 1e-12 * dt[k]) << k;
    EXPECT_NEAR(r.history[k].residual, error, 1e-12 * error) << k;
    error /= 1.0 + dt[k];
  }
  EXPECT_NEAR(w[0] - 1.0, 10.0 / (2.0 * 3.0 * 7.0 * 43.0 * 1807.0), 1e-9 * error);
  EXPECT_NEAR(r.drop_orders, std::log10(2.0 * 3.0 * 7.0 * 43.0 * 1807.0), 1e-9);
  EXPECT_NEAR(r.size, 1806.0 * 1807.0, 1e-9 * 1806.0 * 1807.0);  // w - 1 ~ 3e-6: 1e-10 relative
  EXPECT_EQ(r.linear_iterations, 5);
}

TEST(PseudoTransient, StepLimitIsReportedWithTheDropReached) {
  const PseudoTransientProblem pb = scalar_problem(linear, linear_slope);
  PseudoTransientOptions o;
  o.max_steps = 3;
  std::vector<double> w{11.0};
  const PseudoTransientResult r = pseudo_transient(pb, w, o);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, PtcStatus::MaxSteps);
  EXPECT_EQ(r.steps, 3);
  EXPECT_NE(r.message.find("not converged in 3 steps: residual dropped 1.62 of 10.0 orders"), std::string::npos)
      << r.message;
}

TEST(PseudoTransient, InadmissibleTrialsCutTheStep) {
  PseudoTransientProblem pb = scalar_problem(inverse, inverse_slope);
  int residuals = 0;
  const auto f = pb.residual;
  pb.residual = [&](const std::vector<double>& w, std::vector<double>& r) {
    ++residuals;
    f(w, r);
  };
  pb.admissible = [](const std::vector<double>& w) { return w[0] > 0.0; };
  PseudoTransientOptions o;
  o.size_start = 100.0;
  o.drop_orders = 8.0;
  std::vector<double> w{3.0};
  std::vector<double> first;
  const PseudoTransientResult r = pseudo_transient(pb, w, o, [&](const PtcStep& s) {
    if (s.step == 3) first = w;  // w is the caller's vector: the accepted state
  });
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(w[0], 1.0, 1e-7);
  ASSERT_GE(r.history.size(), 1u);
  EXPECT_EQ(r.history[0].step, 3);  // steps 1 and 2 were rejected
  EXPECT_NEAR(r.history[0].size, 1.0, 1e-14);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_NEAR(first[0], 2.4, 1e-14);
  // The rejected trials' residuals were never evaluated: one for w0, one per accepted step.
  EXPECT_EQ(residuals, 1 + static_cast<int>(r.history.size()));

  o.max_retries = 1;
  std::vector<double> w2{3.0};
  const PseudoTransientResult failed = pseudo_transient(pb, w2, o);
  EXPECT_EQ(failed.status, PtcStatus::Failed);
  EXPECT_EQ(w2[0], 3.0);
  EXPECT_NE(failed.message.find("step 2 failed at h 10 after 1 h cuts"), std::string::npos) << failed.message;
}

TEST(PseudoTransient, ResidualBlowUpIsRejected) {
  PseudoTransientProblem pb = scalar_problem(linear, linear_slope);
  int solves = 0;
  const auto exact = pb.solve;
  // The first solve returns a step 100 times too long: the trial's residual is 99 times larger.
  pb.solve = [&](const std::vector<double>& w, const std::vector<double>& r, const PtcStepInfo& info,
                 std::vector<double>& dw) {
    PtcLinearResult lin = exact(w, r, info, dw);
    EXPECT_EQ(info.retry, solves == 1);
    if (solves++ == 0) dw[0] = 100.0 * r[0];
    return lin;
  };
  PseudoTransientOptions o;
  o.size_start = 1e6;
  o.max_residual_growth = 10.0;
  std::vector<double> w{2.0};
  const PseudoTransientResult r = pseudo_transient(pb, w, o);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.history[0].step, 2);
  EXPECT_NEAR(r.history[0].size, 1e5, 1e-6);
}

TEST(PseudoTransient, StageSwitchSpendsAStepAndRaisesResidual0) {
  // Start-up residual -(w - 1); once it has dropped 1 order the final one, -10 (w - 1).
  PseudoTransientProblem pb = scalar_problem(linear, linear_slope);
  double scale = 1.0;
  pb.residual = [&](const std::vector<double>& w, std::vector<double>& r) { r[0] = -scale * (w[0] - 1.0); };
  pb.solve = [&](const std::vector<double>&, const std::vector<double>& r, const PtcStepInfo& info,
                 std::vector<double>& dw) {
    dw[0] = r[0] / (1.0 / info.size + scale);
    return PtcLinearResult{};
  };
  pb.stage = [&](double drop, double& size) {
    if (scale > 1.0) return PtcStage::Final;
    if (drop < 1.0) return PtcStage::Startup;
    scale = 10.0;
    size = 1.0;
    return PtcStage::Switched;
  };
  PseudoTransientOptions o;
  o.drop_orders = 6.0;
  std::vector<double> w{11.0};
  const PseudoTransientResult r = pseudo_transient(pb, w, o);
  ASSERT_TRUE(r.converged) << r.message;
  // Start-up: errors 10, 5, 5/3, 5/21 (dropped 1.62 orders), then the switch (step 4).
  ASSERT_GE(r.history.size(), 4u);
  EXPECT_EQ(r.history[2].stage, 0);
  EXPECT_EQ(r.history[3].step, 5);
  EXPECT_EQ(r.history[3].stage, 1);
  EXPECT_NEAR(r.history[3].size, 1.0, 1e-15);
  EXPECT_NEAR(r.history[3].residual, 50.0 / 21.0, 1e-12);
  EXPECT_NEAR(r.residual0, 10.0, 1e-12);  // max(10, 50/21)
  EXPECT_GE(r.drop_orders, 6.0);
}

}  // namespace
}  // namespace aerohopf::stability
