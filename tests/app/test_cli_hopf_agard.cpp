// `aerohopf hopf` on the AGARD 445.6 default case (examples/agard445, M 0.96) on the tiny grid:
// the p-k start's crossing (H(i omega) from direct flow solves at the end) against the Hopf point
// of the whole coupled system, and FSI and frequency ratio next to the experiment's 0.3095 and
// 0.3673 (Yates 1987, METHOD.md section 5). The coarse grid is the `long` test
// test_cli_hopf_agard_coarse.cpp.
#include "agard_hopf_check.hpp"

TEST(CliHopfAgard, TinyGridHopfPointMatchesTheReducedStructuralEigenproblem) {
  // Tiny (2,688 cells) is far too coarse for the transonic dip: measured FSI 0.369 and frequency
  // ratio 0.421, 19 % and 15 % above the experiment; the bound catches a wrong branch or scale.
  aerohopf::testing::check_agard_hopf("tiny", 0.25, 0.25);
}

TEST(CliHopfAgard, TinyGridHopfPointIsTheSameWithTheFilledIluPreconditioner) {
  // hopf.preconditioner_fill = 1: complex block ILU(1) instead of D-ILU in the Hopf Newton steps
  // and the p-k table. A preconditioner moves the iterations, never the point.
  std::string out;
  nlohmann::json j[2];
  for (int fill = 0; fill < 2; ++fill) {
    const std::string dir = aerohopf::testing::scratch_dir("cli_hopf_agard_tiny_fill" + std::to_string(fill));
    ASSERT_EQ(aerohopf::testing::run_cli("hopf " + aerohopf::testing::source_path("examples/agard445/agard445.toml") +
                                             " --out " + dir + " --set grid.preset=tiny --set hopf.preconditioner_fill=" +
                                             std::to_string(fill),
                                         &out),
              0)
        << out;
    j[fill] = nlohmann::json::parse(std::ifstream(dir + "/hopf.json"));
    ASSERT_TRUE(j[fill]["converged"].get<bool>());
  }
  const auto hopf_gmres = [](const nlohmann::json& h) {
    long n = 0;
    for (const auto& l : h["linear_iterations"]) n += l.get<long>();
    return n;
  };
  std::printf("[ AGARD  ] tiny: p-k table %ld / %ld GMRES iterations, Hopf %ld / %ld (D-ILU / ILU(1))\n",
              j[0]["start"]["gmres_iterations"].get<long>(), j[1]["start"]["gmres_iterations"].get<long>(),
              hopf_gmres(j[0]), hopf_gmres(j[1]));
  for (const char* key : {"mu", "omega"})
    EXPECT_NEAR(j[1][key].get<double>(), j[0][key].get<double>(), 1e-8 * j[0][key].get<double>()) << key;
  EXPECT_LT(j[1]["start"]["gmres_iterations"].get<long>(), j[0]["start"]["gmres_iterations"].get<long>());
}
