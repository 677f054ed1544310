#pragma once
// Continuation of Hopf points in a second parameter: the curve R_A(w, P1, P2, mu, omega; lambda) = 0
// of hopf_system.hpp traced in (lambda, mu), e.g. the flutter speed index mu against the Mach
// number lambda. Pseudo-arclength (Keller) with secant predictor, adaptive steps and folds in
// lambda followed, or natural-parameter stepping in lambda (re-solve the Hopf point, the paper's way).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "aerohopf/stability/hopf_system.hpp"

namespace aerohopf::stability {

enum class ContinuationMethod {
  PseudoArclength,  ///< Keller's arclength constraint in the scaled (lambda, mu, omega); passes folds in lambda
  /// The same constraint and predictor, with a sequenced corrector: at each Newton step the
  /// equilibrium is solved first (ContinuationOptions::equilibrium) at the current (lambda, mu),
  /// then the reduced Hopf rows and the constraint take one Newton step about it, their
  /// parameter columns the total derivatives along the equilibrium (dw/dp = -A^{-1} R_p by GMRES,
  /// or by a difference of two equilibria where GMRES stalls), with a backtracking line search.
  /// hopf.form is ignored (the reduced form about each equilibrium).
  Sequenced,
  Natural  ///< step lambda, solve_hopf from the previous point; stops at a fold in lambda
};

/// Solves R(w, p) = 0 for w from the guess in w (overwritten); false with the reason in why when it
/// fails. step: the corrector step (0: w is the branch predictor's; later: the last equilibrium
/// moved along its tangent, usually much closer). For ContinuationMethod::Sequenced; empty:
/// solve_steady_state with its defaults.
using EquilibriumSolver =
    std::function<bool(std::vector<double>& w, const std::vector<double>& p, int step, std::string& why)>;

/// Moves w, the predictor's equilibrium part, to the equilibrium at the predictor's parameters p,
/// or near it; false with the reason in why when it fails. w is the blend sum_i c_i w(lambda_i)
/// of the branch points' equilibria, given as the pairs (lambda_i, c_i) (sum c_i = 1), e.g. to
/// move what depends on lambda exactly (the free stream in every cell) before an iterative solve.
/// For ContinuationMethod::PseudoArclength (ContinuationOptions::predict_equilibrium).
using PredictorEquilibrium =
    std::function<bool(std::vector<double>& w, const std::vector<std::pair<double, double>>& blend,
                       const std::vector<double>& p, std::string& why)>;

/// One converged Hopf point of the branch. P = P1 + i P2 is normalised by the q of its corrector
/// (the previous point's, see ContinuationOptions): q^T P1 = 0, q^T P2 = 1.
struct HopfBranchPoint {
  double lambda = 0.0, mu = 0.0, omega = 0.0;
  std::vector<double> w, P1, P2;  ///< w: the equilibrium (reduced form: the fixed w0)
  long newton_steps = 0;          ///< of the successful corrector (0 for the start point)
  long linear_iterations = 0;     ///< Krylov iterations of the successful corrector
  double ds = 0.0;       ///< the step that reached this point (scaled arclength, or scaled dlambda for Natural)
  double ds_next = 0.0;  ///< the step the next corrector will try (after adaptation)
  int cuts = 0;          ///< failed correctors (step halvings) before this point was reached
  bool fold = false;     ///< d lambda / ds changed sign between the previous step and this one
  bool landed = false;   ///< lambda was put exactly on lambda_end by a final corrector
  double wall_s = 0.0;   ///< wall time spent on this point, failed attempts included
};

/// A Natural step about to be solved, for ContinuationOptions::natural_equilibrium.
struct NaturalStep {
  double lambda = 0.0;    ///< where the step goes
  std::vector<double> p;  ///< the parameters there (p[k_mu]: the predictor's)
  /// Where the step after this one will most likely go: the step as adapted after a point that
  /// takes as many Newton steps as the last one did (natural_lambda), or 0 when this step
  /// reaches lambda_end. E.g. to start the next equilibrium while this point's Hopf solve runs.
  double lambda_next = 0.0;
};

/// Natural: solves the equilibrium at step.p before the reduced Hopf solve, from the guess in w
/// (the secant through the last two points' equilibria, or the last one's), overwritten; false
/// with the reason in why when it fails (the step is then halved). branch: the points so far,
/// the step starting from the last.
using NaturalEquilibrium = std::function<bool(const NaturalStep& step, const std::vector<HopfBranchPoint>& branch,
                                              std::vector<double>& w, std::string& why)>;

struct ContinuationOptions {
  ContinuationMethod method = ContinuationMethod::PseudoArclength;
  std::size_t k_mu = 0;      ///< the parameter solved for at each point (hopf.k_mu is ignored)
  std::size_t k_lambda = 1;  ///< the continuation parameter
  /// The trace completes when lambda reaches or passes lambda_end (the last point is then put
  /// on lambda_end exactly when the final corrector converges).
  double lambda_end = 0.0;
  /// Sign of d lambda at the start: 0 = towards lambda_end, +1 / -1 = increasing / decreasing
  /// lambda (e.g. to go away from lambda_end, round a fold, and come back).
  int direction = 0;
  /// Steps, in the scaled arclength ds^2 = (dlambda/s_l)^2 + (dmu/s_mu)^2 + (domega/s_om)^2
  /// (Natural: ds = |dlambda| / s_l). The scales are relative changes: s_c = |c0| at the first
  /// point, floored at 0.1 max(|lambda0|, |mu0|, |omega0|), unless given in `scale` (> 0).
  double ds0 = 0.05, ds_min = 1e-6, ds_max = 0.5;
  double scale[3] = {0.0, 0.0, 0.0};  ///< s_lambda, s_mu, s_omega; 0 = automatic
  int target_newton_steps = 4;        ///< ds *= clamp(target / steps, 0.5, 2) after each converged point (next_ds)
  int max_points = 100;               ///< branch length cap, the start (and previous) points included
  /// Pseudo-arclength: a corrector whose secant turns by more than this from the predictor
  /// direction (in the scaled (lambda, mu, omega)) jumped, e.g. to another branch; it is rejected.
  double max_turn_deg = 30.0;
  HopfOptions hopf;  ///< form, Newton tolerances, preconditioner level, min_omega, equilibrium_tol
  /// Sequenced: the equilibrium solver, and the GMRES tolerance of its tangents dw/dp.
  EquilibriumSolver equilibrium;
  double tangent_tol = 1e-4;  ///< a Newton matrix column: 1e-4 costs a digit per step at most
  /// PseudoArclength: re-solves the predictor's equilibrium before each corrector, which starts from
  /// the result (from the predictor as it is if the hook fails; the first step's predictor is then
  /// the last point itself, not the tangent). Empty: the predictor as it is. A Newton
  /// corrector on the whole system cannot follow a large change of the equilibrium from a distant
  /// guess (AGARD coarse at 1 deg, the flow's change from M 0.60 to 0.62: the first step's GMRES
  /// took the residual from 0.292 to 0.290 in 150 iterations); a steady solver's pseudo-time can.
  PredictorEquilibrium predict_equilibrium;
  /// Natural: the equilibrium at each step's parameters, solved before the reduced Hopf solve,
  /// which then starts from the last point itself (no tangent) and allows w0 the residual the
  /// hook left (twice its max norm, if above hopf.equilibrium_tol). Empty: hopf.form as given.
  NaturalEquilibrium natural_equilibrium;
  /// Natural: a converged point whose mu or omega departs by more than this, relative, from both
  /// the last point's and the predictor's value jumped (to another branch, or past a fold in
  /// lambda); it is rejected and the step halved. The secant alone overshoots at a sharp minimum,
  /// the last point alone rejects a steep but smooth rise. 0: no check.
  double max_jump = 0.0;
  /// false: only the last two points (the secant) keep their w, P1 and P2 once on_point has
  /// seen them; the older ones' are released (a CFD branch's states are large).
  bool keep_states = true;
  /// Called after every failed corrector (progress output on long traces), the tries to step over
  /// a corner included, so it can be called more often than HopfBranch::step_cuts counts: the step
  /// tried, the point it started from, the seconds the corrector took, and why it failed.
  std::function<void(double ds, const HopfBranchPoint& from, double wall_s, const std::string& why)> on_failure;
};

/// Why a trace of the branch stopped.
enum class BranchStop {
  completed,       ///< lambda_end was reached
  max_points,      ///< HopfContinuationOptions::max_points points were traced first
  callback,        ///< the BranchCallback returned false
  step_too_small,  ///< a failed corrector could not be retried: the step would fall below ds_min
};

/// "completed", "max_points", "callback" or "step_too_small".
inline const char* to_string(BranchStop s) {
  switch (s) {
    case BranchStop::completed:
      return "completed";
    case BranchStop::max_points:
      return "max_points";
    case BranchStop::callback:
      return "callback";
    case BranchStop::step_too_small:
      return "step_too_small";
  }
  return "";
}

struct HopfBranch {
  std::vector<HopfBranchPoint> points;      ///< previous (or start) points, then the new ones
  bool completed = false;                   ///< lambda_end was reached
  BranchStop stop = BranchStop::completed;  ///< why the trace stopped (message says it in words)
  int step_cuts = 0;                        ///< failed correctors of this call (each halved ds)
  int folds = 0;                            ///< points of this call with fold = true
  std::string message;                      ///< why the trace stopped when not completed; else empty
};

/// Called after every new converged point (progress, checkpoints); returning false stops the trace.
using BranchCallback = std::function<bool(const HopfBranchPoint&)>;

/// The step after a point reached with step ds in newton_steps Newton steps:
/// ds clamp(target_newton_steps / newton_steps, 0.5, 2), within [ds_min, ds_max].
double next_ds(const ContinuationOptions& o, double ds, long newton_steps);

/// Where a Natural step of dlambda from lambda goes: lambda + dlambda, or lambda_end exactly when
/// that reaches or passes it (to within 1e-9 of the step).
double natural_lambda(const ContinuationOptions& o, double lambda, double dlambda);

/// Whether x jumped (ContinuationOptions::max_jump): it departs by more than max_jump, relative,
/// from both last and predicted.
bool is_jump(double x, double last, double predicted, double max_jump);

/// Traces the Hopf branch from a converged Hopf point `start` at p (mu = start.mu, lambda =
/// p[k_lambda]); p supplies the other parameters. Never throws for a failed step: ds is halved
/// and the step retried from the last point; below ds_min the arclength methods first try two
/// steps over a corner of the branch (4 and 16 times the last step, twice max_turn_deg), then the
/// trace stops with the reason in message. Throws aerohopf::Error for bad input (sizes, k_mu == k_lambda, ds_min > ds0,
/// ...).
HopfBranch trace_hopf_branch(const DynamicalSystem& sys, std::vector<double> p, const HopfResult& start,
                             const ContinuationOptions& o, const BranchCallback& on_point = {});

/// The start point of a branch from a converged Hopf point at lambda, with ds0 as the step to
/// try first: what trace_hopf_branch starts from.
HopfBranchPoint branch_start(const HopfResult& start, double lambda, double ds0);

/// Continues a branch from its converged points (>= 1; the last two give the secant, the last
/// one's ds_next the step), e.g. a checkpoint of trace_hopf_branch: given all the points of a
/// trace and the same options, the continuation is the one the uninterrupted trace would compute.
/// The automatic scales come from previous.front().
HopfBranch continue_hopf_branch(const DynamicalSystem& sys, std::vector<double> p,
                                std::vector<HopfBranchPoint> previous, const ContinuationOptions& o,
                                const BranchCallback& on_point = {});

}  // namespace aerohopf::stability
