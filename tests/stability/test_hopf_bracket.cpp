// bracket_hopf on the 2-variable Brusselator (Hopf at B = 1 + A^2, omega = A): the sweep in B
// brackets the crossing, the interpolated guess converges in solve_hopf to the closed form, a
// sweep that stays on one side says so, and a sweep that regains stability is bracketed too.
#include <gtest/gtest.h>

#include <cmath>

#include "aerohopf/stability/hopf_bracket.hpp"
#include "brusselator.hpp"

using namespace aerohopf::stability;
using aerohopf::stability::testing::Brusselator;
using aerohopf::stability::testing::BrusselatorConfig;

namespace {

Brusselator ode() {
  BrusselatorConfig c;
  c.deviation = true;  // w0 = 0 is an equilibrium for every B
  return Brusselator(c);
}

}  // namespace

TEST(HopfBracket, BracketsTheCrossingAndItsGuessConverges) {
  const Brusselator sys = ode();
  const double A = 2.0, B_star = 1.0 + A * A;
  std::vector<double> Bs;
  for (int i = 0; i <= 8; ++i) Bs.push_back(3.0 + 0.6 * i);
  EigenOptions eig;
  eig.n_wanted = 2;
  const HopfBracket br = bracket_hopf(sys, {0.0, 0.0}, {A, 0.0}, 1, Bs, {A}, eig);
  ASSERT_TRUE(br.found) << br.message;
  // The crossing lies between the last two values evaluated, and Re lambda = (B - 1 - A^2) / 2
  // is linear in B, so the interpolated guess is already exact.
  ASSERT_GE(br.sweep.size(), 2u);
  EXPECT_LT(br.sweep[br.sweep.size() - 2].mu, B_star);
  EXPECT_GE(br.sweep.back().mu, B_star);
  EXPECT_NEAR(br.guess.mu, B_star, 1e-9 * B_star);
  HopfOptions ho;
  ho.k_mu = 1;
  const HopfResult h = solve_hopf(sys, {A, 0.0}, br.guess, ho);
  ASSERT_TRUE(h.converged) << h.message;
  EXPECT_NEAR(h.mu, B_star, 1e-10 * B_star);
  EXPECT_NEAR(h.omega, A, 1e-10 * A);
}

TEST(HopfBracket, RegainedStabilityIsAlsoACrossing) {
  const Brusselator sys = ode();
  const double A = 2.0;
  const HopfBracket br = bracket_hopf(sys, {0.0, 0.0}, {A, 0.0}, 1, {6.0, 5.5, 4.7}, {A}, EigenOptions{});
  ASSERT_TRUE(br.found) << br.message;
  EXPECT_NEAR(br.guess.mu, 1.0 + A * A, 1e-9);
}

TEST(HopfBracket, NoCrossingIsReportedWithTheRange) {
  const Brusselator sys = ode();
  const HopfBracket br = bracket_hopf(sys, {0.0, 0.0}, {2.0, 0.0}, 1, {3.0, 3.5, 4.0}, {2.0}, EigenOptions{});
  EXPECT_FALSE(br.found);
  EXPECT_NE(br.message.find("does not cross"), std::string::npos) << br.message;
  EXPECT_EQ(br.sweep.size(), 3u);
  for (const auto& s : br.sweep) EXPECT_NEAR(s.critical.real(), 0.5 * (s.mu - 5.0), 1e-9);
}
