#pragma once
// The Hopf point of dw/dt = R(w, p) solved directly (METHOD.md section 2, Eq. 17-20): Newton by
// KINSOL on R_A = [R(w, mu); A P1 + omega P2; A P2 - omega P1; q^T P1; q^T P2 - 1], in the
// reduced form [P1, P2, mu, omega] (w0 fixed, an equilibrium for every mu) or the full form
// [w, P1, P2, mu, omega]; mu = p[k_mu].
#include <functional>
#include <string>
#include <vector>

#include "aerohopf/stability/dynamical_system.hpp"
#include "aerohopf/stability/eigen_start.hpp"
#include "aerohopf/stability/newton_krylov.hpp"

namespace aerohopf::stability {

enum class HopfForm { Reduced, Full };

/// Initial guess for the Hopf system, P = P1 + i P2 the eigenvector of +i omega.
struct HopfGuess {
  std::vector<double> w, P1, P2;
  std::vector<double> q;  ///< fixed normalisation vector: q^T P1 = 0, q^T P2 = 1
  double mu = 0.0, omega = 0.0;
};

/// Guess from an eigenpair lambda ~ i omega (Im lambda > 0) of A(w, mu): v is rotated by e^{i theta} so
/// that ||Im v|| is largest (then Re v is orthogonal to Im v), q = Im v / ||Im v||, and P = v / ||Im v||,
/// so q^T P1 = 0 and q^T P2 = 1 hold exactly; omega = Im lambda.
HopfGuess make_hopf_guess(const RitzPair& pair, std::vector<double> w, double mu);

/// An approximation of the equilibrium's dw/dp_k at (w, p), written to dw (the state's length);
/// false: none (HopfOptions::equilibrium_direction).
using EquilibriumDirection = std::function<bool(const std::vector<double>& w, const std::vector<double>& p,
                                                std::size_t k, std::vector<double>& dw)>;

struct HopfOptions {
  HopfForm form = HopfForm::Reduced;
  std::size_t k_mu = 0;  ///< which parameter is mu
  NewtonOptions newton;  ///< tolerances, Krylov method; the first attempt uses full Newton steps
  /// Called as each Newton step of an attempt starts (NewtonProblem::on_step). May be empty.
  std::function<void(long step, double residual, long gmres)> progress;
  /// Jacobian of the shifted solver used as preconditioner in the first attempt.
  JacobianLevel preconditioner_level = JacobianLevel::Approximate;
  /// After a failed attempt, retry from the guess with line search and the preconditioner
  /// refreshed at the current (w, mu, omega) every step, at retry_level.
  bool retry = true;
  /// Exact needs a shifted solver that stays usable as A - i omega I becomes singular at the
  /// Hopf point (a sparse LU: its huge solution along the null vector is what the bordering
  /// removes). An iterative "exact" solve cannot give that solution: GMRES stalls at the
  /// right-hand side's null-vector component (AGARD tiny with the iterative exact solver:
  /// 1.0 of ||r|| after 2400 iterations). Use Approximate for systems without a direct solver.
  JacobianLevel retry_level = JacobianLevel::Exact;
  double equilibrium_tol = 1e-8;  ///< reduced form: ||R(w0, mu)||_inf allowed at the start and the end
  double min_omega = 1e-8;        ///< |omega| below this is a real eigenvalue (a fold), not a Hopf point
  /// The full form: an approximation of the equilibrium's dw/dp_k (EquilibriumDirection). The preconditioner's
  /// parameter columns (the Hopf operator's mu column, a continuation's border column) then solve for the remainder
  /// only, R_p + A dw, and add dw back. Where p_k changes a boundary condition (the Mach number: the free stream),
  /// A^{-1} R_p by the block ILU alone is far off: the operator is nearly singular on the uniform
  /// offset that makes most of dw/dp (flow::shift_state), the ILU is not (AGARD coarse at 1 deg,
  /// the trace's secant correctors, M the Hopf operator's parameter: GMRES took the residual from
  /// 0.068 to 0.073 in 150 iterations without it, and the corrector converged in 6 steps with it).
  /// Empty: A^{-1} R_p.
  EquilibriumDirection equilibrium_direction;
};

struct HopfResult {
  bool converged = false;
  double mu = 0.0, omega = 0.0;
  std::vector<double> P1, P2, w;
  int attempts = 0;
  long newton_steps = 0;                 ///< of the last attempt
  std::vector<long> linear_iterations;   ///< Krylov iterations per Newton step (last attempt)
  std::vector<double> residual_history;  ///< ||R_A||_inf per Newton iterate (last attempt)
  std::string message;                   ///< empty when converged; else every attempt's reason
  std::string earlier_attempts;          ///< when converged on a retry: why the earlier attempts failed
};

/// Solves R_A(w_A) = 0 from the guess; p supplies the fixed parameters (p[k_mu] is replaced by mu).
/// Never throws for a failed solve: the reason (KINSOL flag name, singular preconditioner, ...)
/// is in the result. Throws aerohopf::Error for inconsistent input sizes.
HopfResult solve_hopf(const DynamicalSystem& sys, const std::vector<double>& p, const HopfGuess& guess,
                      const HopfOptions& options = {});

}  // namespace aerohopf::stability
