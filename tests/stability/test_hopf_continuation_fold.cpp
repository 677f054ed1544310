// Hopf-branch continuation round a fold: a Hopf normal form whose Hopf curve lambda^2 + mu^2 = 1
// folds in lambda (reduced and full form, pseudo-arclength and sequenced; natural steps stop at
// it); step cuts from a far too large first step; an interrupted trace resumed; bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "aerohopf/core/error.hpp"
#include "aerohopf/stability/hopf_continuation.hpp"
#include "hopf_continuation_test_support.hpp"

namespace aerohopf::stability {
namespace {

using testing::report;
using testing::tight_newton;

// x' = beta x - w0 y - x r^2, y' = w0 x + beta y - y r^2, beta = lambda^2 + mu^2 - 1, p = {mu, lambda}:
// Hopf points on the unit circle in (lambda, mu), omega = w0, equilibrium 0 for every p. The circle
// folds in lambda at (1, 0), where d beta / d mu = 0.
class CircleNormalForm : public DynamicalSystem {
 public:
  static constexpr double w0 = 2.0;
  std::size_t size() const override { return 2; }
  std::size_t n_params() const override { return 2; }
  std::string param_name(std::size_t k) const override { return k == 0 ? "mu" : "lambda"; }
  static double beta(const std::vector<double>& p) { return p[1] * p[1] + p[0] * p[0] - 1.0; }
  void rhs(const double* w, const std::vector<double>& p, double* f) const override {
    const double r2 = w[0] * w[0] + w[1] * w[1], b = beta(p);
    f[0] = b * w[0] - w0 * w[1] - w[0] * r2;
    f[1] = w0 * w[0] + b * w[1] - w[1] * r2;
  }
  void jacobian_times(const double* w, const std::vector<double>& p, const double* x, double* y) const override {
    const double b = beta(p), u = w[0], v = w[1];
    y[0] = (b - 3.0 * u * u - v * v) * x[0] + (-w0 - 2.0 * u * v) * x[1];
    y[1] = (w0 - 2.0 * u * v) * x[0] + (b - u * u - 3.0 * v * v) * x[1];
  }
};

HopfResult circle_start(const CircleNormalForm& sys, HopfForm form, double lambda) {
  HopfGuess g;
  g.w = {0.0, 0.0};
  g.P1 = {1.0, 0.0};  // eigenvector (1, -i) of i w0
  g.P2 = {0.0, -1.0};
  g.q = g.P2;
  g.mu = 0.9 * std::sqrt(1.0 - lambda * lambda);
  g.omega = 1.1 * CircleNormalForm::w0;
  HopfOptions h;
  h.k_mu = 0;
  h.form = form;
  h.newton = tight_newton();
  return solve_hopf(sys, {g.mu, lambda}, g, h);
}

// From (0.6, 0.8) with lambda increasing, round the fold at (1, 0) and stop at lambda = 0.5, mu < 0.
ContinuationOptions circle_options(HopfForm form) {
  ContinuationOptions o;
  o.k_mu = 0;
  o.k_lambda = 1;
  o.lambda_end = 0.5;
  o.direction = +1;
  o.ds0 = 0.05;
  o.ds_max = 0.3;
  o.hopf.form = form;
  o.hopf.newton = tight_newton();
  return o;
}

double circle_error(const HopfBranch& br, double* err_omega = nullptr) {
  double e = 0.0, eo = 0.0;
  for (const auto& pt : br.points) {
    e = std::max(e, std::abs(std::hypot(pt.lambda, pt.mu) - 1.0));
    eo = std::max(eo, std::abs(pt.omega - CircleNormalForm::w0));
  }
  if (err_omega != nullptr) *err_omega = eo;
  return e;
}

void expect_rounds_the_fold(const HopfBranch& br) {
  ASSERT_TRUE(br.completed) << br.message;
  double eo = 0.0;
  EXPECT_LT(circle_error(br, &eo), 1e-8);
  EXPECT_LT(eo, 1e-8);
  EXPECT_EQ(br.folds, 1);
  EXPECT_EQ(std::count_if(br.points.begin(), br.points.end(), [](const auto& pt) { return pt.fold; }), 1);
  double lambda_max = 0.0;
  for (const auto& pt : br.points) lambda_max = std::max(lambda_max, pt.lambda);
  EXPECT_GT(lambda_max, 0.99);  // went round the fold, not across
  EXPECT_EQ(br.points.back().lambda, 0.5);
  EXPECT_NEAR(br.points.back().mu, -std::sqrt(0.75), 1e-8);
  for (const auto& pt : br.points) {
    if (pt.fold) {
      EXPECT_LT(std::abs(pt.mu), 0.5);  // flagged at the fold, not elsewhere
    }
  }
}

class CircleBranch : public ::testing::TestWithParam<HopfForm> {};

TEST_P(CircleBranch, PseudoArclengthFollowsTheFoldInLambda) {
  const CircleNormalForm sys;
  const HopfResult start = circle_start(sys, GetParam(), 0.6);
  ASSERT_TRUE(start.converged) << start.message;
  ASSERT_NEAR(start.mu, 0.8, 1e-10);
  const HopfBranch br = trace_hopf_branch(sys, {start.mu, 0.6}, start, circle_options(GetParam()));
  report(GetParam() == HopfForm::Full ? "circle, full" : "circle, reduced", br, circle_error(br), 0.0);
  expect_rounds_the_fold(br);
}

INSTANTIATE_TEST_SUITE_P(Forms, CircleBranch, ::testing::Values(HopfForm::Reduced, HopfForm::Full));

TEST(CircleBranchSequenced, FollowsTheFoldInLambda) {
  const CircleNormalForm sys;
  const HopfResult start = circle_start(sys, HopfForm::Reduced, 0.6);
  ASSERT_TRUE(start.converged) << start.message;
  ContinuationOptions o = circle_options(HopfForm::Full);  // ignored: sequenced is reduced about each equilibrium
  o.method = ContinuationMethod::Sequenced;
  const HopfBranch br = trace_hopf_branch(sys, {start.mu, 0.6}, start, o);
  report("circle, sequenced", br, circle_error(br), 0.0);
  expect_rounds_the_fold(br);
}

TEST(CircleBranchNatural, StopsAtTheFoldWithAClearMessage) {
  const CircleNormalForm sys;
  const HopfResult start = circle_start(sys, HopfForm::Reduced, 0.6);
  ASSERT_TRUE(start.converged) << start.message;
  ContinuationOptions o = circle_options(HopfForm::Reduced);
  o.method = ContinuationMethod::Natural;
  o.ds_min = 1e-4;
  o.max_points = 1000;  // so that the fold, not the cap, stops it
  const HopfBranch br = trace_hopf_branch(sys, {start.mu, 0.6}, start, o);
  report("circle, natural", br, circle_error(br), 0.0);
  EXPECT_FALSE(br.completed);
  EXPECT_EQ(br.stop, BranchStop::step_too_small) << br.message;
  EXPECT_NE(br.message.find("ds_min"), std::string::npos) << br.message;
  EXPECT_GT(br.step_cuts, 0);
  EXPECT_LT(circle_error(br), 1e-8);
  EXPECT_GT(br.points.back().lambda, 0.99);  // got close to the fold before stopping
  EXPECT_LE(br.points.back().lambda, 1.0);
}

TEST(CircleBranchRecovery, FarTooLargeStepsAreCutAndTheTraceCompletes) {
  const CircleNormalForm sys;
  const HopfResult start = circle_start(sys, HopfForm::Reduced, 0.6);
  ASSERT_TRUE(start.converged) << start.message;
  ContinuationOptions o = circle_options(HopfForm::Reduced);
  o.ds0 = o.ds_max = 2.0;  // the first step asks for lambda = 1.8: no Hopf point there
  std::vector<double> failed_ds;
  std::vector<std::string> failed_why;
  o.on_failure = [&](double ds, const HopfBranchPoint& from, double wall_s, const std::string& why) {
    failed_ds.push_back(ds);
    failed_why.push_back(why);
    EXPECT_GE(wall_s, 0.0);
    EXPECT_GT(from.lambda, 0.0);
  };
  const HopfBranch br = trace_hopf_branch(sys, {start.mu, 0.6}, start, o);
  report("circle, ds0 = 2", br, circle_error(br), 0.0);
  EXPECT_GE(br.step_cuts, 2);
  EXPECT_GE(br.points.at(1).cuts, 2);
  // Every cut was reported, the first at the step asked for, each with its reason; the first
  // point's cuts halved the step each time.
  ASSERT_EQ(static_cast<int>(failed_ds.size()), br.step_cuts);
  EXPECT_DOUBLE_EQ(failed_ds.front(), 2.0);
  EXPECT_DOUBLE_EQ(failed_ds.at(1), 1.0);
  for (const auto& w : failed_why) EXPECT_FALSE(w.empty());
  expect_rounds_the_fold(br);
}

TEST(CircleBranchResume, ACheckpointedTraceContinuesIdentically) {
  const CircleNormalForm sys;
  const HopfResult start = circle_start(sys, HopfForm::Full, 0.6);
  ASSERT_TRUE(start.converged) << start.message;
  const ContinuationOptions o = circle_options(HopfForm::Full);
  const HopfBranch whole = trace_hopf_branch(sys, {start.mu, 0.6}, start, o);
  ASSERT_TRUE(whole.completed) << whole.message;
  int seen = 0;
  const HopfBranch part =
      trace_hopf_branch(sys, {start.mu, 0.6}, start, o, [&](const HopfBranchPoint&) { return ++seen < 4; });
  ASSERT_FALSE(part.completed);
  ASSERT_EQ(part.points.size(), 5u);
  EXPECT_NE(part.message.find("on_point"), std::string::npos);
  const HopfBranch rest = continue_hopf_branch(sys, {start.mu, 0.6}, part.points, o);
  ASSERT_TRUE(rest.completed) << rest.message;
  ASSERT_EQ(rest.points.size(), whole.points.size());
  for (std::size_t i = 0; i < whole.points.size(); ++i) {
    EXPECT_EQ(rest.points[i].lambda, whole.points[i].lambda) << i;
    EXPECT_EQ(rest.points[i].mu, whole.points[i].mu) << i;
    EXPECT_EQ(rest.points[i].fold, whole.points[i].fold) << i;
  }
}

void expect_one_line_error(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no aerohopf::Error for: " << needle;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(HopfContinuationInput, BadOptionsAreOneLineErrors) {
  const CircleNormalForm sys;
  const HopfResult start = circle_start(sys, HopfForm::Reduced, 0.6);
  ASSERT_TRUE(start.converged) << start.message;
  const std::vector<double> p{start.mu, 0.6};
  const auto run = [&](const ContinuationOptions& o) {
    return [&sys, &start, p, o] { trace_hopf_branch(sys, p, start, o); };
  };
  ContinuationOptions o = circle_options(HopfForm::Reduced);
  o.k_mu = o.k_lambda = 1;
  expect_one_line_error(run(o), "k_mu and k_lambda are both 1");
  o = circle_options(HopfForm::Reduced);
  o.ds_min = 0.1;
  expect_one_line_error(run(o), "ds_min <= ds0 <= ds_max");
  o = circle_options(HopfForm::Reduced);
  o.k_lambda = 2;
  expect_one_line_error(run(o), "out of range");
  o = circle_options(HopfForm::Reduced);
  o.direction = 0;
  o.lambda_end = 0.6;
  expect_one_line_error(run(o), "set direction");
  HopfResult bad = start;
  bad.converged = false;
  expect_one_line_error([&] { trace_hopf_branch(sys, p, bad, circle_options(HopfForm::Reduced)); }, "not a converged");
  expect_one_line_error([&] { continue_hopf_branch(sys, p, {}, circle_options(HopfForm::Reduced)); },
                        "no previous point");
}

}  // namespace
}  // namespace aerohopf::stability
