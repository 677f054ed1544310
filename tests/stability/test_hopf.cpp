// Hopf points of the Brusselator by solve_hopf, started from the eigen start, against the closed
// form: reduced form (deviation variables, w0 = 0 for every B) on the ODE and the 1D PDE, full
// form with A as the parameter (the equilibrium x = A, y = B/A moves), quadratic convergence.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "aerohopf/core/error.hpp"
#include "aerohopf/stability/eigen_start.hpp"
#include "aerohopf/stability/hopf_system.hpp"
#include "aerohopf/stability/steady_state.hpp"
#include "brusselator.hpp"
#include "test_support.hpp"

namespace aerohopf::stability {
namespace {

using testing::Brusselator;
using testing::BrusselatorConfig;

// Exact linear solves (constant forcing 1e-10), so the Newton rate itself is measured.
HopfOptions tight(std::size_t k, HopfForm form = HopfForm::Reduced) {
  HopfOptions o;
  o.k_mu = k;
  o.form = form;
  o.newton.forcing = NewtonOptions::Forcing::Constant;
  o.newton.eta = 1e-10;
  return o;
}

using aerohopf::testing::observed_order;

void report(const char* name, const HopfResult& h, double mu_star, double om_star) {
  std::cout << name << ": mu = " << h.mu << " (rel err " << std::abs(h.mu - mu_star) / mu_star
            << "), omega = " << h.omega << " (rel err " << std::abs(h.omega - om_star) / om_star << "), "
            << h.newton_steps << " Newton steps, GMRES";
  for (long l : h.linear_iterations) std::cout << " " << l;
  std::cout << ", residuals";
  for (double r : h.residual_history) std::cout << " " << r;
  std::cout << ", order " << observed_order(h.residual_history) << "\n";
}

// Eigen start at p (shift i omega_shift) and the Hopf guess from the critical pair.
HopfGuess start_from(const Brusselator& sys, const std::vector<double>& w0, const std::vector<double>& p, std::size_t k,
                     double omega_shift) {
  EigenOptions eo;
  if (!sys.config().analytic_products) eo.tol = 1e-7;  // finite-difference A v: ~1e-9 accurate
  const auto cp = find_critical_pair(sys, w0.data(), p, {omega_shift}, eo);
  if (!cp.found) throw Error(cp.message);
  return make_hopf_guess(cp.critical, w0, p[k]);
}

TEST(HopfGuess, NormalisationHoldsExactly) {
  BrusselatorConfig c;
  c.n_interior = 10;
  const Brusselator sys(c);
  const std::vector<double> p{2.0, 5.0};
  const auto g = start_from(sys, sys.equilibrium(p), p, 1, 2.0);
  double q1 = 0.0, q2 = 0.0;
  for (std::size_t i = 0; i < g.q.size(); ++i) {
    q1 += g.q[i] * g.P1[i];
    q2 += g.q[i] * g.P2[i];
  }
  EXPECT_NEAR(q1, 0.0, 1e-14);
  EXPECT_NEAR(q2, 1.0, 1e-14);
}

class ReducedHopf : public ::testing::TestWithParam<int> {};

TEST_P(ReducedHopf, MatchesClosedFormWithQuadraticConvergence) {
  BrusselatorConfig c;
  c.n_interior = GetParam();
  c.deviation = true;
  const Brusselator sys(c);
  const double a = 2.0;
  const auto [b_star, om_star] = sys.hopf_in_b(a);
  const std::vector<double> p{a, b_star - 0.2};
  const auto guess = start_from(sys, sys.equilibrium(p), p, 1, 1.5);
  const auto h = solve_hopf(sys, p, guess, tight(1));
  report(GetParam() == 0 ? "reduced ODE" : "reduced PDE", h, b_star, om_star);
  ASSERT_TRUE(h.converged) << h.message;
  EXPECT_EQ(h.attempts, 1);
  EXPECT_LT(std::abs(h.mu - b_star), 1e-8 * b_star);
  EXPECT_LT(std::abs(h.omega - om_star), 1e-8 * om_star);
  EXPECT_LE(h.newton_steps, 7);
  EXPECT_GE(observed_order(h.residual_history), 1.8);
  EXPECT_LE(h.residual_history.back(), 1e-10);
  EXPECT_EQ(h.linear_iterations.size(), static_cast<std::size_t>(h.newton_steps));
}

INSTANTIATE_TEST_SUITE_P(OdeAndPde, ReducedHopf, ::testing::Values(0, 20));

TEST(ReducedHopfDefaults, FiniteDifferenceProductsAndDenseLuStillGiveTheHopfPoint) {
  BrusselatorConfig c;
  c.n_interior = 20;
  c.deviation = true;
  c.analytic_products = false;
  c.assembled = false;
  const Brusselator sys(c);
  const auto [b_star, om_star] = sys.hopf_in_b(2.0);
  const std::vector<double> p{2.0, b_star + 0.1};
  HopfOptions o;
  o.k_mu = 1;
  // A v by central differences is accurate to ~1e-9 here (the O(1) equilibrium is added to the
  // deviation state inside rhs), which is also the floor of the Hopf residual.
  o.newton.ftol = 1e-8;
  o.newton.step_tol = 1e-8;
  const auto h = solve_hopf(sys, p, start_from(sys, sys.equilibrium(p), p, 1, 2.0), o);
  report("reduced PDE, default products", h, b_star, om_star);
  ASSERT_TRUE(h.converged) << h.message;
  EXPECT_LT(std::abs(h.mu - b_star), 1e-8 * b_star);
  EXPECT_LT(std::abs(h.omega - om_star), 1e-8 * om_star);
}

class FullHopf : public ::testing::TestWithParam<int> {};

TEST_P(FullHopf, MovingEquilibriumMatchesClosedForm) {
  BrusselatorConfig c;
  c.n_interior = GetParam();
  const Brusselator sys(c);
  const double b = 5.5;
  const auto [a_star, om_star] = sys.hopf_in_a(b);
  const std::vector<double> p{0.97 * a_star, b};
  // Equilibrium at the start parameter by KINSOL from a perturbed state, then the eigen start.
  std::vector<double> w0 = sys.equilibrium(p);
  for (std::size_t i = 0; i < w0.size(); ++i) w0[i] *= 1.0 + 0.05 * std::sin(static_cast<double>(i));
  const auto steady = solve_steady_state(sys, w0, p);
  ASSERT_TRUE(steady.converged) << steady.message;
  const auto h = solve_hopf(sys, p, start_from(sys, steady.w, p, 0, om_star), tight(0, HopfForm::Full));
  report(GetParam() == 0 ? "full ODE in A" : "full PDE in A", h, a_star, om_star);
  ASSERT_TRUE(h.converged) << h.message;
  EXPECT_LT(std::abs(h.mu - a_star), 1e-8 * a_star);
  EXPECT_LT(std::abs(h.omega - om_star), 1e-8 * om_star);
  const auto w_star = sys.equilibrium({h.mu, b});
  for (std::size_t i = 0; i < w_star.size(); ++i) EXPECT_NEAR(h.w[i], w_star[i], 1e-8) << i;
  EXPECT_GE(observed_order(h.residual_history), 1.8);
  EXPECT_LE(h.newton_steps, 8);
}

INSTANTIATE_TEST_SUITE_P(OdeAndPde, FullHopf, ::testing::Values(0, 20));

}  // namespace
}  // namespace aerohopf::stability
