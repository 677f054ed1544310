// The time-marching flutter search against the Hopf point on AGARD 445.6, coarse grid (label
// `long`): `aerohopf verify` at M 0.96 (the default case) and at M 0.678, CVODE transients of 5
// periods at 0.95 and 1.05 times the critical density ratio. The damping changes sign across the
// Hopf point, and the neutral density ratio and frequency interpolated from the two transients
// agree with it within 1 %. Measured at M 0.96: mu -0.45 %, omega -0.12 %; about 50 minutes
// per Mach number on one core.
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

void check_verify(const std::string& name, const std::string& settings) {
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
  EXPECT_LT(std::abs(j["rel_diff_mu"].get<double>()), 0.01);
  EXPECT_LT(std::abs(j["rel_diff_omega"].get<double>()), 0.01);
}

}  // namespace

TEST(CliVerifyAgard, CoarseTransonicNeutralPointMatchesTheHopfPoint) { check_verify("verify_agard_096", ""); }

TEST(CliVerifyAgard, CoarseSubsonicNeutralPointMatchesTheHopfPoint) {
  // M 0.678 at the tunnel's speed there (a = 341.25 m/s, METHOD.md section 5).
  check_verify("verify_agard_068", " --set flow.mach=0.678 --set aeroelastic.speed_m_s=231.37");
}
