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
