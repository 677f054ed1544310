#pragma once
// The linear solve of one pseudo-time step of the steady flow solver: local time steps from the
// CFL number (1/dt = spectral radius / (CFL V) per cell), the first-order Jacobian assembled and
// shifted, its block ILU or multigrid cycle as preconditioner, and GMRES on
// (diag(1/dt) - A) dw = R with the step's operator (first order, matrix-free or assembled exact).
#include <memory>
#include <vector>

#include "aerohopf/flow/euler_system.hpp"
#include "aerohopf/flow/jacobian.hpp"
#include "aerohopf/flow/steady_solver.hpp"
#include "aerohopf/linalg/block_ilu.hpp"
#include "aerohopf/linalg/multigrid.hpp"
#include "aerohopf/stability/pseudo_transient.hpp"
#include "aerohopf/sundials/krylov.hpp"

namespace aerohopf::flow::detail {

/// The shifted solve with the block ILU (or multigrid) preconditioner stored as T.
template <class T>
class SteadyLinearSolver {
 public:
  SteadyLinearSolver(EulerSystem& sys, const SteadyOptions& opts);

  /// dw for the state w with residual r at the CFL number info.size, with the residual order
  /// that sys has now. Throws aerohopf::Error on a singular pivot of the preconditioner.
  stability::PtcLinearResult solve(const double* w, const double* r, const stability::PtcStepInfo& info, double* dw);
  /// Has the kept Jacobian reassembled at the next step (after a change of the residual's order).
  void refresh() { refresh_jacobian_ = true; }

  double jacobian_s = 0.0, ilu_s = 0.0, krylov_s = 0.0;  ///< time spent, summed over steps
  int jacobian_updates = 0;

 private:
  void factor(const double* w, const std::vector<double>& shift, const stability::PtcStepInfo& info);
  template <class J>
  void update(J& jac, const double* w, int interval);
  template <class J>
  void shift_in_place(J& jac, const std::vector<double>& shift) const;

  EulerSystem& sys_;
  const SteadyOptions& opts_;
  const bool keep_a1_;                        // the first-order Jacobian is also the Newton operator
  BlockMatrix a1_;                            // ... then kept in double
  linalg::BlockSparseMatrix<kNumVars, T> p_;  // otherwise only the preconditioner's matrix, in T
  std::unique_ptr<BlockMatrix> j2_;
  linalg::BlockIlu0<kNumVars, T> ilu_;
  // Multigrid (float only): its V-cycle multiplies by the Newton matrix, so that matrix is kept
  // (in p_ itself, or in m_ when p_ is kept between assemblies) beside the smoothers' factors.
  std::unique_ptr<linalg::AggregationMultigrid<kNumVars>> mg_;
  linalg::BlockSparseMatrix<kNumVars, T> m_;
  sundials::Context ctx_;
  std::unique_ptr<sundials::KrylovSolver> gmres_;
  std::vector<double> scratch_;
  Stopwatch t_;
  int since_jacobian_ = 0;
  bool refresh_jacobian_ = true;
};

extern template class SteadyLinearSolver<float>;
extern template class SteadyLinearSolver<double>;

}  // namespace aerohopf::flow::detail
