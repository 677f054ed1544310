// The time-marching flutter search against the Hopf point on AGARD 445.6, coarse grid (label
// `long`): `aerohopf verify` at M 0.96 (the default case: CVODE transients of 5 periods at 0.95
// and 1.05 times the critical density ratio) and at M 0.678 (at 0.98 and 1.02). The damping changes
// sign across the Hopf point, and the neutral density ratio and frequency interpolated from the
// two transients agree with it. Measured: M 0.96, mu -0.45 %, omega -0.12 %; M 0.678, mu -0.042 %,
// omega -0.007 %; about 40-50 minutes per Mach number on one core.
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
  // curved in mu here (-6.96e-3 at 0.95 mu*, +1.02e-2 at 1.05 mu*): over that 10 % bracket the
  // straight line crosses zero at 0.991 mu*, and the frequency, which rises by 0.93 % per 1 % of mu
  // on this branch, comes out 1.1 % low. Over the 4 % bracket used here the interpolation error is
  // below the transients' own: -0.042 % and -0.007 % measured.
  check_verify("verify_agard_068",
               " --set flow.mach=0.678 --set aeroelastic.speed_m_s=231.37 --set 'verify.factors=[0.98,1.02]'", 0.005);
}
