#pragma once
// Where a natural-parameter trace starts each steady flow, apart so that tests can check the rule
// without a flow solve. (Its jump rule is the continuation's: stability::is_jump.)
#include <algorithm>

namespace aerohopf::flutter::detail {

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
