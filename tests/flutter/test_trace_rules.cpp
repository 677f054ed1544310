// The trace's rules between points: the continuation's jump test (stability::is_jump) on cases whose
// answer follows from the rule's statement and on the AGARD coarse boundary's own numbers, and
// the order in which a later point's steady flow starts, on sequences of stalled and converged
// starts whose levels follow from the rule's statement.
#include <gtest/gtest.h>

#include <cmath>

#include "aerohopf/flutter/trace_rules.hpp"
#include "aerohopf/stability/hopf_continuation.hpp"

using aerohopf::flutter::detail::FlowStart;
using aerohopf::stability::is_jump;

namespace {

/// Departs by more than `m`, relative, from `ref`: is_jump with the last point and the
/// prediction both at `ref`, i.e. the test of a rule that looked at one of the two only.
bool departs(double x, double ref, double m) { return is_jump(x, ref, ref, m); }

}  // namespace

TEST(TraceRules, JumpNeedsToDepartFromBothTheLastPointAndTheSecant) {
  // Each case's answer follows from the rule's statement alone: a jump departs by more than
  // max_change, relative, from the last point and from the prediction both.
  struct Case {
    double x, last, predicted, max_change;
    bool jump;
  };
  const Case cases[] = {
      {1.5, 1.0, 1.0, 0.3, true},     // 50 % from both
      {0.5, 1.0, 1.02, 0.3, true},    // 50 % and 51 % below both
      {1.2, 1.0, 1.0, 0.3, false},    // 20 % from both
      {1.5, 1.0, 1.4, 0.3, false},    // 50 % from the last point, 7 % from the prediction
      {1.5, 1.4, 1.0, 0.3, false},    // the same with the two swapped
      {-1.5, -1.0, -1.0, 0.3, true},  // relative to |last| and |predicted|: negative values
      {-1.2, -1.0, -1.0, 0.3, false},    {1.25, 1.0, 1.0, 0.25, false},  // exactly at the tolerance is not a jump ...
      {1.2500001, 1.0, 1.0, 0.25, true},                                 // ... just past it on both is
  };
  for (const Case& c : cases)
    EXPECT_EQ(is_jump(c.x, c.last, c.predicted, c.max_change), c.jump)
        << "x " << c.x << ", last " << c.last << ", predicted " << c.predicted << ", max_change " << c.max_change;
  // Relative: scaling all three values by a factor leaves the answer.
  for (const Case& c : cases)
    for (const double k : {0.0078125, 8.0, -2.0})  // powers of two: exact
      EXPECT_EQ(is_jump(k * c.x, k * c.last, k * c.predicted, c.max_change), c.jump) << "x " << c.x << " scaled " << k;

  // Two points that a trace of the AGARD coarse boundary accepted (trace.max_jump = 0.3; density
  // ratio mu at M 0.95, 0.98, 1.01, 1.04 in steps of 0.03: 0.003548, 0.002948, 0.003214,
  // 0.004437) that a rule on either reference alone would reject. The secant through the last two
  // points, at equal steps in Mach, predicts 2 x last - previous.
  const double m = 0.3;
  const double mu095 = 0.003548, mu098 = 0.002948, mu101 = 0.003214, mu104 = 0.004437;
  // M 1.01 past the dip's minimum: 37 % above the secant's 0.002348, 9 % above the last point.
  const double pred101 = 2.0 * mu098 - mu095;
  EXPECT_TRUE(departs(mu101, pred101, m));
  EXPECT_FALSE(departs(mu101, mu098, m));
  EXPECT_FALSE(is_jump(mu101, mu098, pred101, m));
  // M 1.04 on the steep rise: 38 % above the last point, 27 % above the secant's 0.003480.
  const double pred104 = 2.0 * mu101 - mu098;
  EXPECT_TRUE(departs(mu104, mu101, m));
  EXPECT_FALSE(departs(mu104, pred104, m));
  EXPECT_FALSE(is_jump(mu104, mu101, pred104, m));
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
  f.stalled(2);  // the free stream is the last resort: nothing below it
  EXPECT_EQ(f.level, 2);

  // Only the secant's own stall leaves it; stalls from the free stream count for nothing.
  FlowStart g;
  g.stalled(2);
  g.stalled(2);
  EXPECT_EQ(g.level, 0);
  g.stalled(0);
  g.stalled(0);
  EXPECT_EQ(g.level, 1);
}
