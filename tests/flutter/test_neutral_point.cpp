// The neutral point of a verification by transients (flutter::neutral_point): where the growth
// rate crosses zero, on growth rates that are exactly linear in the parameter, so that the
// interpolation (and the extrapolation when no pair changes sign) is exact.
#include <gtest/gtest.h>

#include <vector>

#include "aerohopf/core/error.hpp"
#include "aerohopf/flutter/transient_run.hpp"

using aerohopf::flutter::neutral_point;

namespace {

// sigma(v) = 2 (v - 1), omega(v) = 0.3 + (v - 0.9): the neutral point v = 1, omega = 0.4.
double sigma(double v) { return 2.0 * (v - 1.0); }
double omega(double v) { return 0.3 + (v - 0.9); }

std::vector<double> map(const std::vector<double>& v, double (*f)(double)) {
  std::vector<double> y;
  y.reserve(v.size());
  for (double x : v) y.push_back(f(x));
  return y;
}

}  // namespace

TEST(NeutralPoint, APairAcrossZeroGivesTheLinearCrossing) {
  const std::vector<double> v{0.95, 1.05};
  const auto np = neutral_point(v, map(v, sigma), map(v, omega));
  EXPECT_TRUE(np.sign_change);
  EXPECT_NEAR(np.value, 1.0, 1e-14);
  EXPECT_NEAR(np.omega, 0.4, 1e-14);
}

TEST(NeutralPoint, TheFirstPairThatChangesSignIsTheOneInterpolated) {
  // Three runs below the crossing and one above: only the last pair changes sign.
  const std::vector<double> v{0.7, 0.8, 0.9, 1.2};
  const auto np = neutral_point(v, map(v, sigma), map(v, omega));
  EXPECT_TRUE(np.sign_change);
  EXPECT_NEAR(np.value, 1.0, 1e-14);
  EXPECT_NEAR(np.omega, 0.4, 1e-14);
}

TEST(NeutralPoint, WithoutASignChangeThePairNearestZeroIsExtrapolated) {
  // All decaying: the pair (0.8, 0.9) has the smallest |sigma| sum, and a linear sigma
  // extrapolates exactly to v = 1.
  const std::vector<double> v{0.6, 0.8, 0.9};
  const auto np = neutral_point(v, map(v, sigma), map(v, omega));
  EXPECT_FALSE(np.sign_change);
  EXPECT_NEAR(np.value, 1.0, 1e-13);
  EXPECT_NEAR(np.omega, 0.4, 1e-13);
}

TEST(NeutralPoint, MismatchedOrTooFewRunsAreRefused) {
  EXPECT_THROW(neutral_point({1.0}, {0.1}, {0.3}), aerohopf::Error);
  EXPECT_THROW(neutral_point({0.9, 1.1}, {0.1}, {0.3, 0.4}), aerohopf::Error);
}
