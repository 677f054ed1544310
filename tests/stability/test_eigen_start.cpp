// Shift-invert Arnoldi on the 1D Brusselator against its analytic spectrum (one 2x2 problem per
// Laplacian mode), below and above the Hopf point, and the critical-pair pick.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "aerohopf/stability/eigen_start.hpp"
#include "brusselator.hpp"

namespace aerohopf::stability {
namespace {

using testing::Brusselator;
using testing::BrusselatorConfig;

// Distance from z to the nearest analytic eigenvalue of the N-point Brusselator.
double distance_to_spectrum(const Brusselator& sys, const std::vector<double>& p, std::complex<double> z) {
  double d = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= sys.points(); ++k) {
    const auto [l1, l2] = sys.mode_eigenvalues(k, p);
    d = std::min({d, std::abs(z - l1), std::abs(z - l2)});
  }
  return d;
}

class EigenStart : public ::testing::TestWithParam<double> {};

TEST_P(EigenStart, RitzValuesAreAnalyticAndCriticalPairIsModeOne) {
  BrusselatorConfig c;
  c.n_interior = 20;
  const Brusselator sys(c);
  const double a = 2.0;
  const auto [b_star, omega_star] = sys.hopf_in_b(a);
  const std::vector<double> p{a, b_star + GetParam()};
  const auto w = sys.equilibrium(p);

  EigenOptions opts;
  opts.n_wanted = 4;
  const auto one = eigenvalues_near(sys, w.data(), p, {0.0, omega_star}, opts);
  ASSERT_TRUE(one.converged) << one.message;
  ASSERT_EQ(one.pairs.size(), 4u);
  for (const auto& r : one.pairs) {
    EXPECT_LT(distance_to_spectrum(sys, p, r.value), 1e-9 * std::abs(r.value)) << r.value;
    EXPECT_LT(r.residual, 1e-10 * std::abs(r.value));
    EXPECT_NEAR(r.vector.norm(), 1.0, 1e-12);
  }

  // Shifts at omega* and 3 omega* (two "structural frequencies"): the critical pair is mode 1's
  // eigenvalue with Im > 0, Re < 0 below B* and Re > 0 above.
  const auto cp = find_critical_pair(sys, w.data(), p, {omega_star, 3.0 * omega_star}, opts);
  ASSERT_TRUE(cp.found) << cp.message;
  const auto [m1, m1c] = sys.mode_eigenvalues(1, p);
  const auto expected = m1.imag() > 0 ? m1 : m1c;
  EXPECT_LT(std::abs(cp.critical.value - expected), 1e-9 * std::abs(expected));
  EXPECT_EQ(cp.critical.value.real() > 0.0, GetParam() > 0.0);
  EXPECT_NEAR(cp.critical.value.real(), expected.real(), 1e-9);
  EXPECT_GE(cp.spectrum.size(), 5u);  // the two shifts found different eigenvalues, merged
  for (std::size_t i = 1; i < cp.spectrum.size(); ++i) {
    EXPECT_LE(std::abs(cp.spectrum[i - 1].value.real()), std::abs(cp.spectrum[i].value.real()));
  }
}

INSTANTIATE_TEST_SUITE_P(BelowAndAboveCritical, EigenStart, ::testing::Values(-0.05, 0.05));

TEST(EigenStartOde, TwoByTwoIsExactInOneCycle) {
  const Brusselator sys(BrusselatorConfig{});
  const std::vector<double> p{1.5, 3.0};
  const auto w = sys.equilibrium(p);
  const auto res = eigenvalues_near(sys, w.data(), p, {0.0, 1.5});
  ASSERT_TRUE(res.converged) << res.message;
  EXPECT_EQ(res.cycles, 1);
  ASSERT_EQ(res.pairs.size(), 2u);
  const auto [l1, l2] = sys.mode_eigenvalues(1, p);
  const auto expected = l1.imag() > 0 ? l1 : l2;
  EXPECT_LT(std::abs(res.pairs[0].value - expected), 1e-12);
}

}  // namespace
}  // namespace aerohopf::stability
