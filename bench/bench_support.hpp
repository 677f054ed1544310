#pragma once
// Shared by the benchmark programs: the best wall time of repeated runs.
#include <algorithm>

#include "aerohopf/core/resources.hpp"

namespace aerohopf::bench {

/// The shortest wall time, in seconds, of `reps` calls of f (the least disturbed by the machine).
template <class F>
double time_best(int reps, const F& f) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    Stopwatch t;
    f();
    best = std::min(best, t.seconds());
  }
  return best;
}

}  // namespace aerohopf::bench
