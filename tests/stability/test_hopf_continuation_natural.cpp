// Natural steps with the equilibrium re-solved at each step (ContinuationOptions::natural_equilibrium),
// on a Hopf normal form whose equilibrium moves with lambda and not with mu, so that the reduced
// form is right only about the re-solved equilibrium: the closed-form Hopf curve, the hook's
// prediction of the next step (which a caller uses to solve the next equilibrium ahead), the
// landing on lambda_end, and the jump check.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "aerohopf/stability/hopf_continuation.hpp"
#include "hopf_continuation_test_support.hpp"

namespace aerohopf::stability {
namespace {

using testing::report;
using testing::tight_newton;

// u = x - lambda, v = y, r^2 = u^2 + v^2, p = {mu, lambda}:
// u' = (mu - g) u - om v - u r^2, v' = om u + (mu - g) v - v r^2, g = 1 + lambda^2, om = 1 + lambda.
// The equilibrium (lambda, 0) for every mu; Hopf points at mu = 1 + lambda^2 with omega = 1 + lambda.
class MovingNormalForm : public DynamicalSystem {
 public:
  std::size_t size() const override { return 2; }
  std::size_t n_params() const override { return 2; }
  std::string param_name(std::size_t k) const override { return k == 0 ? "mu" : "lambda"; }
  void rhs(const double* w, const std::vector<double>& p, double* f) const override {
    const double u = w[0] - p[1], v = w[1], r2 = u * u + v * v, b = p[0] - 1.0 - p[1] * p[1], om = 1.0 + p[1];
    f[0] = b * u - om * v - u * r2;
    f[1] = om * u + b * v - v * r2;
  }
  void jacobian_times(const double* w, const std::vector<double>& p, const double* x, double* y) const override {
    const double u = w[0] - p[1], v = w[1], b = p[0] - 1.0 - p[1] * p[1], om = 1.0 + p[1];
    y[0] = (b - 3.0 * u * u - v * v) * x[0] + (-om - 2.0 * u * v) * x[1];
    y[1] = (om - 2.0 * u * v) * x[0] + (b - u * u - 3.0 * v * v) * x[1];
  }
};

HopfResult start_at(const MovingNormalForm& sys, double lambda) {
  HopfGuess g;
  g.w = {lambda, 0.0};
  g.P1 = {1.0, 0.0};  // eigenvector (1, -i) of i omega
  g.P2 = {0.0, -1.0};
  g.q = g.P2;
  g.mu = 1.05 * (1.0 + lambda * lambda);
  g.omega = 1.1 * (1.0 + lambda);
  HopfOptions h;
  h.k_mu = 0;
  h.newton = tight_newton();
  return solve_hopf(sys, {g.mu, lambda}, g, h);
}

// lambda from 0 to 0.3 in equal steps of 0.02 (15 of them, which sum to 0.3 only to round-off).
ContinuationOptions options() {
  ContinuationOptions o;
  o.method = ContinuationMethod::Natural;
  o.k_mu = 0;
  o.k_lambda = 1;
  o.lambda_end = 0.3;
  o.scale[0] = 1.0;
  o.ds0 = o.ds_min = o.ds_max = 0.02;
  o.hopf.newton = tight_newton();
  return o;
}

TEST(NaturalEquilibrium, TheReducedFormAboutEachEquilibriumFollowsTheClosedFormCurve) {
  const MovingNormalForm sys;
  const HopfResult start = start_at(sys, 0.0);
  ASSERT_TRUE(start.converged) << start.message;
  ContinuationOptions o = options();
  std::vector<double> asked, predicted;
  o.natural_equilibrium = [&](const NaturalStep& step, const std::vector<HopfBranchPoint>& branch,
                              std::vector<double>& w, std::string&) {
    EXPECT_EQ(step.p[1], step.lambda);
    EXPECT_EQ(branch.back().lambda, asked.empty() ? 0.0 : asked.back());
    asked.push_back(step.lambda);
    predicted.push_back(step.lambda_next);
    w = {step.lambda, 0.0};
    return true;
  };
  const HopfBranch br = trace_hopf_branch(sys, {start.mu, 0.0}, start, o);
  double err_mu = 0.0, err_om = 0.0;
  for (const auto& pt : br.points) {
    err_mu = std::max(err_mu, std::abs(pt.mu - (1.0 + pt.lambda * pt.lambda)));
    err_om = std::max(err_om, std::abs(pt.omega - (1.0 + pt.lambda)));
  }
  report("moving normal form, natural with the equilibrium re-solved", br, err_mu, err_om);
  ASSERT_TRUE(br.completed) << br.message;
  ASSERT_EQ(br.points.size(), 16u);  // the start and 15 steps: no 16th step of round-off
  EXPECT_EQ(br.points.back().lambda, 0.3);
  EXPECT_EQ(br.step_cuts, 0);
  EXPECT_LT(err_mu, 1e-10);
  EXPECT_LT(err_om, 1e-10);
  // Every step's prediction of the next is where the next step went (equal steps), and the last
  // one, which reaches lambda_end, predicts none.
  ASSERT_EQ(asked.size(), 15u);
  for (std::size_t i = 0; i + 1 < asked.size(); ++i) EXPECT_EQ(predicted[i], asked[i + 1]) << i;
  EXPECT_EQ(predicted.back(), 0.0);
}

TEST(NaturalEquilibrium, WithoutTheHookTheReducedFormFailsAndAJumpIsRejected) {
  const MovingNormalForm sys;
  const HopfResult start = start_at(sys, 0.0);
  ASSERT_TRUE(start.converged) << start.message;
  // Without the hook the reduced form keeps the start's equilibrium (0, 0), which at lambda = 0.02
  // is none: every step fails and the trace stops with the reason.
  const HopfBranch stuck = trace_hopf_branch(sys, {start.mu, 0.0}, start, options());
  EXPECT_EQ(stuck.stop, BranchStop::step_too_small);
  EXPECT_EQ(stuck.points.size(), 1u);
  EXPECT_NE(stuck.message.find("equilibrium"), std::string::npos) << stuck.message;
  // In the first step, 0 to 0.02, omega moves by 2 % (mu by 0.04 %) from the last point, which is
  // also the predictor there: a jump for a max_jump of 1 %, not for 5 %. (Later steps' secant
  // predicts omega exactly.)
  ContinuationOptions o = options();
  o.natural_equilibrium = [](const NaturalStep& step, const std::vector<HopfBranchPoint>&, std::vector<double>& w,
                             std::string&) {
    w = {step.lambda, 0.0};
    return true;
  };
  o.max_jump = 0.01;
  const HopfBranch jumped = trace_hopf_branch(sys, {start.mu, 0.0}, start, o);
  EXPECT_EQ(jumped.stop, BranchStop::step_too_small);
  EXPECT_NE(jumped.message.find("jumped"), std::string::npos) << jumped.message;
  o.max_jump = 0.05;
  const HopfBranch smooth = trace_hopf_branch(sys, {start.mu, 0.0}, start, o);
  EXPECT_TRUE(smooth.completed) << smooth.message;
}

}  // namespace
}  // namespace aerohopf::stability
