#pragma once
// Pseudo-transient continuation (PTC) towards a steady state R(w) = 0: the loop of steps
// (S(h) - A) dw = R with a pseudo-time step h (a global dt, or a CFL number from which the problem
// forms local time steps), each trial w + alpha dw accepted only if it is admissible and its
// residual has not blown up (else h is cut and the step retried), h following a step-size law,
// stopped on convergence (orders of drop or a target residual), on a stall or after a step limit.
// The problem supplies the residual, its norm (the one reduction over the state), the shifted
// linear solve, the relaxation, the admissibility test and the step-size law as hooks.
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "aerohopf/core/resources.hpp"

namespace aerohopf::stability {

/// A residual's norm and the entry of largest magnitude (named in messages by the problem).
struct PtcNorm {
  double value = 0.0;
  std::size_t worst = 0;
};

/// What the linear solve of one step reports.
struct PtcLinearResult {
  bool converged = true;
  int iterations = 0;
  double drop = 0.0;    ///< achieved residual reduction of the iterative solver
  std::string message;  ///< the solver's, if it missed its tolerance
};

/// The step being taken: its number (counting retries and residual changes), the pseudo-time step
/// h, and whether the previous trial was rejected (h has just been cut).
struct PtcStepInfo {
  int step = 0;
  double size = 0.0;
  bool retry = false;
};

/// An accepted step, as the step-size law sees it.
struct PtcAccepted {
  double size = 0.0;          ///< h of the step
  double residual_old = 0.0;  ///< norm before the step
  double residual_new = 0.0;  ///< norm after it
  double relaxation = 1.0;
  const PtcLinearResult* linear = nullptr;
};

/// Where the residual stands at the top of a step (PseudoTransientProblem::stage).
enum class PtcStage {
  Final,     ///< the residual to converge: the convergence test applies
  Startup,   ///< a provisional residual (e.g. first order): no convergence test yet
  Switched,  ///< the hook has just changed the residual: it is evaluated again, the step number spent
};

struct PseudoTransientProblem {
  /// r = R(w).
  std::function<void(const std::vector<double>& w, std::vector<double>& r)> residual;
  /// The norm of r that every test of the loop uses: the single reduction over the state.
  std::function<PtcNorm(const std::vector<double>& r)> norm;
  /// Solves the shifted system of step `info` at the state w with residual r for dw (which
  /// arrives zeroed: the initial guess). May throw aerohopf::Error.
  std::function<PtcLinearResult(const std::vector<double>& w, const std::vector<double>& r, const PtcStepInfo& info,
                                std::vector<double>& dw)>
      solve;
  /// The next h after an accepted step.
  std::function<double(const PtcAccepted&)> next_size;
  /// Optional: the fraction alpha of dw to apply (default 1).
  std::function<double(const std::vector<double>& w, const std::vector<double>& dw)> relaxation;
  /// Optional: whether a trial state may be used at all (its residual is not evaluated otherwise).
  std::function<bool(const std::vector<double>& w)> admissible;
  /// Optional: called at the top of every step with the orders of drop so far; may change the
  /// residual (returning Switched) and then sets h for the new residual. Default: Final.
  std::function<PtcStage(double drop_orders, double& size)> stage;
  /// Optional: where the residual r with norm n is largest, for messages.
  std::function<std::string(const std::vector<double>& r, const PtcNorm& n)> describe;
};

struct PseudoTransientOptions {
  double size_start = 1.0;  ///< first h
  int max_steps = 200;
  double drop_orders = 10.0;     ///< converged once log10(|R0| / |R|) reaches this
  double target_residual = 0.0;  ///< ... or |R| this level (0: off)
  /// A trial whose norm is not below this times the current one is rejected (as a non-finite one).
  double max_residual_growth = std::numeric_limits<double>::infinity();
  int max_retries = 6;      ///< consecutive cuts of h after rejected trials before the loop gives up
  double cut = 0.1;         ///< h *= cut after a rejected trial
  int stall_steps = 0;      ///< stop after this many counted steps without a new minimum (0: off)
  double stall_size = 0.0;  ///< steps count towards a stall from this h on ...
  /// ... and at any h for steps whose linear solve left more than this fraction of its initial residual.
  double stall_linear_drop = 0.9;
  std::string size_name = "h";  ///< h's name in messages (CFL, dt)
  std::string linear_name = "linear solve";
  const Stopwatch* clock = nullptr;  ///< the steps' wall_s are read from this (default: from the call)
};

struct PtcStep {
  int step = 0;
  int stage = 0;          ///< residual changes (PtcStage::Switched) before this step
  double residual = 0.0;  ///< norm before the step
  double size = 0.0;
  int linear_iterations = 0;
  double linear_drop = 0.0;
  double relaxation = 1.0;
  double wall_s = 0.0;
};

enum class PtcStatus { Converged, MaxSteps, Stalled, Failed };

struct PseudoTransientResult {
  PtcStatus status = PtcStatus::Failed;
  bool converged = false;
  double residual0 = 0.0;     ///< initial norm (the larger after a residual change)
  double residual = 0.0;      ///< final norm
  double drop_orders = 0.0;   ///< log10(residual0 / residual)
  double size = 0.0;          ///< the final h
  int steps = 0;              ///< number of the last accepted step
  int linear_iterations = 0;  ///< over all linear solves, rejected trials' included
  std::vector<PtcStep> history;
  std::string message;
};

/// Runs PTC from w, overwriting it with the last accepted state; `progress` is called after every
/// accepted step. Exceptions of the hooks propagate.
PseudoTransientResult pseudo_transient(const PseudoTransientProblem& problem, std::vector<double>& w,
                                       const PseudoTransientOptions& options,
                                       const std::function<void(const PtcStep&)>& progress = {});

}  // namespace aerohopf::stability
