#pragma once
// What the Hopf-continuation tests share (test_hopf_continuation.cpp, the Brusselator branches;
// test_hopf_continuation_fold.cpp, the fold of a normal form): tight Newton options and a one-line
// summary of a branch on stdout.
#include <algorithm>
#include <iostream>

#include "aerohopf/stability/hopf_continuation.hpp"

namespace aerohopf::stability::testing {

inline NewtonOptions tight_newton() {
  NewtonOptions n;
  n.forcing = NewtonOptions::Forcing::Constant;
  n.eta = 1e-10;
  return n;
}

inline void report(const char* name, const HopfBranch& br, double err_mu, double err_om) {
  long steps = 0;
  double ds_lo = 1e300, ds_hi = 0.0;
  for (std::size_t i = 1; i < br.points.size(); ++i) {
    steps += br.points[i].newton_steps;
    ds_lo = std::min(ds_lo, br.points[i].ds);
    ds_hi = std::max(ds_hi, br.points[i].ds);
  }
  std::cout << "[" << name << "] points " << br.points.size() << ", cuts " << br.step_cuts << ", folds " << br.folds
            << ", Newton steps " << steps << ", ds in [" << ds_lo << ", " << ds_hi << "], max |mu err| " << err_mu
            << ", max |omega err| " << err_om << (br.message.empty() ? "" : ", message: ") << br.message << "\n";
}

}  // namespace aerohopf::stability::testing
