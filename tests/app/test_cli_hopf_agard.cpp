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

TEST(CliHopfAgard, TinyGridHopfPointIsTheSameWithEachFlowPreconditioner) {
  // The flow block of the Hopf Newton steps' and the p-k table's preconditioner: the multigrid
  // cycle in both, block D-ILU alone in both, and complex block ILU(1) alone in both. A
  // preconditioner moves the iterations, never the point; ILU(1) and the multigrid both need
  // fewer table iterations than D-ILU.
  const char* settings[3] = {
      " --set hopf.flow_preconditioner=\"multigrid\" --set hopf.transfer_preconditioner=\"multigrid\"",
      " --set hopf.flow_preconditioner=\"ilu\" --set hopf.transfer_preconditioner=\"ilu\"",
      " --set hopf.flow_preconditioner=\"ilu\" --set hopf.transfer_preconditioner=\"ilu\" --set hopf.preconditioner_fill=1"};
  const char* names[3] = {"multigrid", "D-ILU", "ILU(1)"};
  std::string out;
  nlohmann::json j[3];
  for (int c = 0; c < 3; ++c) {
    const std::string dir = aerohopf::testing::scratch_dir("cli_hopf_agard_tiny_pc" + std::to_string(c));
    ASSERT_EQ(aerohopf::testing::run_cli("hopf " + aerohopf::testing::source_path("examples/agard445/agard445.toml") +
                                             " --out " + dir + " --set grid.preset=tiny" + settings[c],
                                         &out),
              0)
        << out;
    j[c] = nlohmann::json::parse(std::ifstream(dir + "/hopf.json"));
    ASSERT_TRUE(j[c]["converged"].get<bool>());
  }
  const auto hopf_gmres = [](const nlohmann::json& h) {
    long n = 0;
    for (const auto& l : h["linear_iterations"]) n += l.get<long>();
    return n;
  };
  for (int c = 0; c < 3; ++c)
    std::printf("[ AGARD  ] tiny, %s: p-k table %ld GMRES iterations, Hopf %ld\n", names[c],
                j[c]["start"]["gmres_iterations"].get<long>(), hopf_gmres(j[c]));
  for (int c = 1; c < 3; ++c)
    for (const char* key : {"mu", "omega"})
      EXPECT_NEAR(j[c][key].get<double>(), j[0][key].get<double>(), 1e-8 * j[0][key].get<double>()) << names[c] << " " << key;
  EXPECT_LT(j[2]["start"]["gmres_iterations"].get<long>(), j[1]["start"]["gmres_iterations"].get<long>());
  EXPECT_LT(j[0]["start"]["gmres_iterations"].get<long>(), j[1]["start"]["gmres_iterations"].get<long>());
}
