// The trace's rules between points (src/app/trace_rules.hpp): the jump test on the AGARD coarse
// boundary's own numbers, and the order in which a later point's steady flow starts.
#include <gtest/gtest.h>

#include <cmath>

#include "../../src/app/trace_rules.hpp"  // internal: the trace command's rules

using aerohopf::app::detail::FlowStart;
using aerohopf::app::detail::is_jump;

TEST(TraceRules, JumpNeedsToDepartFromBothTheLastPointAndTheSecant) {
  // AGARD coarse, mu at M 0.95, 0.98, 1.01, 1.04 (session 9): 0.003548, 0.002948, 0.003214,
  // 0.004437. With trace.max_change = 0.3:
  const double m = 0.3;
  // M 1.01 from 0.98: the secant through 0.95 and 0.98 predicts 0.002348 (the point is 37 %
  // above it) but the point is 9 % above the last: not a jump.
  const double pred_101 = 0.002948 + (0.002948 - 0.003548);
  EXPECT_GT(std::abs(0.003214 - pred_101), m * pred_101);
  EXPECT_FALSE(is_jump(0.003214, 0.002948, pred_101, m));
  // M 1.04 from 1.01: 38 % above the last point, 27 % above the secant (0.003480): not a jump.
  const double pred_104 = 0.003214 + (0.003214 - 0.002948);
  EXPECT_GT(std::abs(0.004437 - 0.003214), m * 0.003214);
  EXPECT_FALSE(is_jump(0.004437, 0.003214, pred_104, m));
  // Another branch: 50 % away from both.
  EXPECT_TRUE(is_jump(1.5, 1.0, 1.0, m));
  EXPECT_TRUE(is_jump(0.5, 1.0, 1.02, m));
  // Exactly at the tolerance is not a jump; just past it on both is.
  EXPECT_FALSE(is_jump(1.25, 1.0, 1.0, 0.25));
  EXPECT_TRUE(is_jump(1.2500001, 1.0, 1.0, 0.25));
}

TEST(TraceRules, FlowStartOnlyMovesDownSecantThenLastFlowThenFreeStream) {
  FlowStart f;
  EXPECT_EQ(f.level, 0);
  f.converged(0);
  EXPECT_EQ(f.level, 0);
  f.stalled(0);  // the secant start stalled: from the last flow from now on
  EXPECT_EQ(f.level, 1);
  f.stalled(1);  // one stalled last-flow start: still tried next time
  EXPECT_EQ(f.level, 1);
  f.converged(1);  // ... and a converged one resets the count
  f.stalled(1);
  EXPECT_EQ(f.level, 1);
  f.stalled(1);  // two in a row: the free stream for every later point
  EXPECT_EQ(f.level, 2);
  f.converged(1);
  f.stalled(0);
  EXPECT_EQ(f.level, 2);
}
