// The time-marching flutter search against the Hopf point on AGARD 445.6, coarse grid (label
// `long`): `aerohopf verify` at M 0.96 (the default case) and at M 0.678, CVODE transients of 5
// periods at 0.95 and 1.05 times the critical density ratio. The damping changes sign across the
// Hopf point, and the neutral density ratio and frequency interpolated from the two transients
// agree with it. Measured: M 0.96, mu -0.45 %, omega -0.12 %; M 0.678, mu -0.94 %, omega -1.08 %;
// about 50 minutes per Mach number on one core.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.hpp"

using aerohopf::testing::run_cli;
using aerohopf::testing::scratch_dir;
using aerohopf::testing::source_path;

namespace {

void check_verify(const std::string& name, const std::string& settings, double tol) {
  const std::string dir = scratch_dir(name);
  std::string out;
  ASSERT_EQ(run_cli("verify " + source_path("examples/agard445/agard445.toml") + " --out " + dir + settings, &out), 0)
      << out;
  std::ifstream in(dir + "/verify.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto sigma = j["growth_rates"].get<std::vector<double>>();
  ASSERT_EQ(sigma.size(), 2u);
  std::printf("[ verify ] M %.3f: mu Hopf %.8g, time marching %.8g (%+.3f %%); omega %+.3f %%; growth %.4e, %.4e\n",
              j["mach"].get<double>(), j["mu_hopf"].get<double>(), j["mu_tm"].get<double>(),
              100.0 * j["rel_diff_mu"].get<double>(), 100.0 * j["rel_diff_omega"].get<double>(), sigma[0], sigma[1]);
  EXPECT_LT(sigma[0], 0.0);
  EXPECT_GT(sigma[1], 0.0);
  EXPECT_LT(std::abs(j["rel_diff_mu"].get<double>()), tol);
  EXPECT_LT(std::abs(j["rel_diff_omega"].get<double>()), tol);
}

}  // namespace

TEST(CliVerifyAgard, CoarseTransonicNeutralPointMatchesTheHopfPoint) { check_verify("verify_agard_096", "", 0.01); }

TEST(CliVerifyAgard, CoarseSubsonicNeutralPointMatchesTheHopfPoint) {
  // M 0.678 at the tunnel's speed there (a = 341.25 m/s, METHOD.md section 5). The growth rate is
  // curved in mu here (-6.96e-3 at 0.95 mu*, +1.02e-2 at 1.05 mu*), so the straight line through
  // the two runs crosses zero at 0.991 mu*, and the frequency taken with the same weight is 1.1 %
  // low; at the midpoint weight it would be 0.2 % low. That is the linear interpolation's error
  // over the 10 % bracket, not a disagreement of the two routes.
  check_verify("verify_agard_068", " --set flow.mach=0.678 --set aeroelastic.speed_m_s=231.37", 0.015);
}
