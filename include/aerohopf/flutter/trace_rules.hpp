#pragma once
// The rules a natural-parameter trace applies between points, apart so that tests can check them
// without a flow solve.
#include <algorithm>
#include <cmath>

namespace aerohopf::flutter::detail {

/// A traced point is a jump to another branch (or past a fold in Mach) if it departs by more
/// than max_jump, relative, from both the last point's value and the secant prediction. The
/// secant alone overshoots at a sharp minimum (AGARD's dip at M 0.98); the last point alone
/// rejects a steep but smooth rise (AGARD beyond M 1).
inline bool is_jump(double x, double last, double predicted, double max_jump) {
  return std::abs(x - last) > max_jump * std::abs(last) && std::abs(x - predicted) > max_jump * std::abs(predicted);
}

/// Where a later point's steady flow starts: 0, the secant through the last two flows; 1, the
/// last flow; 2, the free stream. It only moves down: to 1 once a secant start stalls (AGARD
/// coarse at M 1.01: the residual cycles between two values near 1e-2, where the last flow
/// converges), to 2 after two consecutive stalled starts from the last flow (beyond M 1.05 they
/// stalled at every point tried, 8 of 8 in two traces, and a converged one saves 2 s where a
/// stalled one costs 7 s).
struct FlowStart {
  int level = 0;
  int warm_stalls = 0;  ///< consecutive stalled starts from the last flow

  void stalled(int from) {
    if (from == 0) level = std::max(level, 1);
    if (from == 1 && ++warm_stalls >= 2) level = 2;
  }
  void converged(int from) {
    if (from == 1) warm_stalls = 0;
  }
};

}  // namespace aerohopf::flutter::detail
