// The AGARD 445.6 Hopf point on the coarse grid (label `long`): see test_cli_hopf_agard.cpp.
#include "agard_hopf_check.hpp"

TEST(CliHopfAgard, CoarseGridHopfPointNearTheExperiment) {
  aerohopf::testing::check_agard_hopf("coarse", 0.15, 0.15);
}
