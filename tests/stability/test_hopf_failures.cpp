// solve_hopf failures must be reported, with the reason, and never as a Hopf point: the reduced
// form on a moving equilibrium, a parameter that does not move the eigenvalues (singular
// bordered system), a guess far away with few iterations, and a guess at omega = 0.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "aerohopf/stability/hopf_system.hpp"
#include "brusselator.hpp"

namespace aerohopf::stability {
namespace {

using testing::Brusselator;
using testing::BrusselatorConfig;

bool contains(const std::string& s, const char* what) { return s.find(what) != std::string::npos; }

bool all_finite(const HopfResult& h) {
  bool ok = std::isfinite(h.mu) && std::isfinite(h.omega);
  for (const auto* v : {&h.P1, &h.P2, &h.w, &h.residual_history})
    for (double x : *v) ok = ok && std::isfinite(x);
  return ok;
}

// The ODE's exact eigenvector guess at (A, B) for the eigenvalue with Im > 0.
HopfGuess ode_guess(const Brusselator& sys, const std::vector<double>& p, std::size_t k, double omega) {
  HopfGuess g;
  g.w = sys.equilibrium(p);
  g.q = {0.0, 1.0};
  g.P1 = {1.0, 0.0};
  g.P2 = {0.0, 1.0};
  g.mu = p[k];
  g.omega = omega;
  return g;
}

TEST(HopfFailure, ReducedFormOnMovingEquilibriumIsRefused) {
  const Brusselator sys(BrusselatorConfig{});  // y = B/A moves with B
  const std::vector<double> p{2.0, 4.8};
  HopfOptions o;
  o.k_mu = 1;
  const auto h = solve_hopf(sys, p, ode_guess(sys, p, 1, 2.0), o);
  std::cout << h.message << "\n";
  EXPECT_FALSE(h.converged);
  EXPECT_TRUE(contains(h.message, "HopfForm::Full")) << h.message;
  EXPECT_TRUE(all_finite(h));
}

TEST(HopfFailure, StartOffEquilibriumInReducedFormIsRefused) {
  BrusselatorConfig c;
  c.deviation = true;
  const Brusselator sys(c);
  const std::vector<double> p{2.0, 4.8};
  auto g = ode_guess(sys, p, 1, 2.0);
  g.w = {0.1, 0.0};
  HopfOptions o;
  o.k_mu = 1;
  const auto h = solve_hopf(sys, p, g, o);
  EXPECT_FALSE(h.converged);
  EXPECT_EQ(h.attempts, 0);
  EXPECT_TRUE(contains(h.message, "equilibrium")) << h.message;
}

// dw/dt = [[-0.1, 1], [-1, -0.1]] w: eigenvalues -0.1 +- i for every value of the one
// parameter, which is not in R at all, so no Hopf point and a singular bordered system.
class ParameterFree : public DynamicalSystem {
 public:
  std::size_t size() const override { return 2; }
  std::size_t n_params() const override { return 1; }
  void rhs(const double* w, const std::vector<double>& /*p*/, double* f) const override {
    f[0] = -0.1 * w[0] + w[1];
    f[1] = -w[0] - 0.1 * w[1];
  }
};

TEST(HopfFailure, ParameterThatMovesNothingIsSingular) {
  const ParameterFree sys;
  HopfGuess g;
  g.w = {0.0, 0.0};
  g.q = {0.0, 1.0};
  g.P1 = {1.0, 0.0};
  g.P2 = {0.0, 1.0};
  g.mu = 1.0;
  g.omega = 1.0;
  const auto h = solve_hopf(sys, {1.0}, g);
  std::cout << h.message << "\n";
  EXPECT_FALSE(h.converged);
  EXPECT_EQ(h.attempts, 2);  // the retry is tried, and fails for the same reason
  EXPECT_TRUE(contains(h.message, "singular")) << h.message;
  EXPECT_TRUE(contains(h.message, "p0 does not move the critical eigenvalue")) << h.message;
  EXPECT_TRUE(all_finite(h));
}

TEST(HopfFailure, FarGuessWithFewIterationsReportsKinsolFlag) {
  BrusselatorConfig c;
  c.deviation = true;
  const Brusselator sys(c);
  const std::vector<double> p{2.0, 40.0};  // B* = 5, omega* = 2
  auto g = ode_guess(sys, p, 1, 9.0);
  HopfOptions o;
  o.k_mu = 1;
  o.newton.max_iters = 3;
  const auto h = solve_hopf(sys, p, g, o);
  std::cout << h.message << "\n";
  EXPECT_FALSE(h.converged);
  EXPECT_TRUE(contains(h.message, "attempt 1 (full Newton steps): KIN_")) << h.message;
  EXPECT_TRUE(contains(h.message, "attempt 2 (line search")) << h.message;
  EXPECT_TRUE(all_finite(h));
}

}  // namespace
}  // namespace aerohopf::stability
