#pragma once
// Steady state R(w, p) = 0 of a DynamicalSystem: KINSOL Newton-Krylov with line search,
// right-preconditioned by the system's shifted solver at sigma = 0, optionally preceded by
// pseudo-transient continuation (I/dt - A) dw = R with a growing time step (SER), the loop of
// stability/pseudo_transient.hpp.
#include <string>
#include <vector>

#include "aerohopf/stability/dynamical_system.hpp"
#include "aerohopf/stability/newton_krylov.hpp"

namespace aerohopf::stability {

struct SteadyStateOptions {
  NewtonOptions newton = [] {
    NewtonOptions o;
    o.line_search = true;
    return o;
  }();
  JacobianLevel preconditioner_level = JacobianLevel::Approximate;
  bool pseudo_transient = false;  ///< PTC steps before Newton
  double dt_start = 0.1;          ///< first pseudo-time step
  double dt_max = 1e12;
  int max_ptc_steps = 200;
  /// Hand over to Newton once ||R||_inf has fallen by this factor from ||R(w0)||_inf (the loop's
  /// -log10(ptc_drop) orders) or below newton.ftol.
  double ptc_drop = 1e-4;
};

struct SteadyStateResult {
  bool converged = false;
  std::vector<double> w;
  int ptc_steps = 0;
  NewtonResult newton;
  std::string message;
};

/// Solves R(w, p) = 0 from w0. PTC step: (A - I/dt) dw = -R with dt_{k+1} = dt_k ||R_{k-1}|| / ||R_k||
/// (the shifted solver at sigma = 1/dt), then Newton A dw = -R by KINSOL.
SteadyStateResult solve_steady_state(const DynamicalSystem& sys, std::vector<double> w0, const std::vector<double>& p,
                                     const SteadyStateOptions& options = {});

}  // namespace aerohopf::stability
