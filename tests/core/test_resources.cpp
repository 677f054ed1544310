// Stage peaks of resident memory: a 64 MiB block touched and freed shows in the peak until the
// peak is reset, and not after (the Hopf command reports each stage's peak this way).
#include <gtest/gtest.h>

#include <malloc.h>

#include <cstring>
#include <memory>

#include "aerohopf/core/resources.hpp"

TEST(Resources, PhasePeakSeesATouchedBlockAndForgetsItAfterReset) {
  if (aerohopf::phase_peak_rss_mb() < 0.0 || !aerohopf::reset_phase_peak())
    GTEST_SKIP() << "this kernel provides no resettable VmHWM";
  mallopt(M_MMAP_THRESHOLD, 1 << 20);  // the block is mapped on its own and unmapped when freed
  const double base = aerohopf::phase_peak_rss_mb();
  constexpr std::size_t kBytes = std::size_t{64} << 20;
  {
    std::unique_ptr<char[]> block(new char[kBytes]);
    std::memset(block.get(), 1, kBytes);
    EXPECT_GE(aerohopf::phase_peak_rss_mb(), base + 60.0);
  }
  EXPECT_GE(aerohopf::phase_peak_rss_mb(), base + 60.0);  // freed, but it was the peak
  ASSERT_TRUE(aerohopf::reset_phase_peak());
  EXPECT_LT(aerohopf::phase_peak_rss_mb(), base + 20.0);
}
