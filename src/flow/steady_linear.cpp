// SteadyLinearSolver: the shifted linear solve of a steady pseudo-time step (steady_linear.hpp).
#include "steady_linear.hpp"

#include <algorithm>
#include <type_traits>

#include "aerohopf/core/error.hpp"
#include "aerohopf/flow/multigrid_levels.hpp"

namespace aerohopf::flow::detail {

template <class T>
SteadyLinearSolver<T>::SteadyLinearSolver(EulerSystem& sys, const SteadyOptions& opts)
    : sys_(sys), opts_(opts), keep_a1_(opts.op == NewtonOperator::FirstOrder) {
  const bool multigrid = opts.multigrid.used_for(sys.n_cells());
  if (keep_a1_)
    a1_ = BlockMatrix(jacobian_pattern(sys, 1));
  else
    // (The multigrid's D-ILU smoothers work on the Jacobian's own pattern: no fill.)
    p_ = linalg::BlockSparseMatrix<kNumVars, T>(
        linalg::ilu_fill_pattern(jacobian_pattern(sys, 1), multigrid ? 0 : opts.preconditioner_fill));
  if (opts.op == NewtonOperator::Exact) j2_ = std::make_unique<BlockMatrix>(jacobian_pattern(sys, 2));
  if constexpr (std::is_same_v<T, float>) {
    if (multigrid && !keep_a1_)
      mg_ = std::make_unique<linalg::AggregationMultigrid<kNumVars>>(multigrid_levels(sys, opts.multigrid),
                                                                     opts.multigrid.cycle);
  }
  sundials::KrylovOptions ko;
  ko.restart = opts.krylov_restart;
  ko.max_iters = opts.krylov_max_iters;
  ko.rel_tol = opts.krylov_tol;
  if (sys.n_cells() >= opts.float_basis_cells) ko.method = sundials::KrylovOptions::Method::FloatGmres;
  gmres_ = std::make_unique<sundials::KrylovSolver>(ctx_, static_cast<sundials::index>(sys.size()), ko);
}

/// M = diag(1/dt) - J (A = dR/dw has negative eigenvalues for a stable state).
template <class T>
template <class J>
void SteadyLinearSolver<T>::shift_in_place(J& jac, const std::vector<double>& shift) const {
  for (int idx = 0; idx < jac.nnz_blocks(); ++idx) jac.block_at(idx) *= -1;
  jac.add_to_diagonal(shift);
}

/// A kept Jacobian is reassembled every `interval` steps, and after an order switch, a CFL cut or
/// a failed linear solve.
template <class T>
template <class J>
void SteadyLinearSolver<T>::update(J& jac, const double* w, int interval) {
  if (++since_jacobian_ >= interval || refresh_jacobian_) {
    assemble_jacobian(sys_, w, 1, jac);
    ++jacobian_updates;
    since_jacobian_ = 0;
    refresh_jacobian_ = false;
  }
  jacobian_s += t_.seconds();
  t_.reset();
}

/// The preconditioner of the step: the first-order Jacobian (reassembled as update() says),
/// shifted by diag(1/dt) and factorised.
template <class T>
void SteadyLinearSolver<T>::factor(const double* w, const std::vector<double>& shift,
                                   const stability::PtcStepInfo& info) {
  try {
    if (keep_a1_) {
      // A1 is also the operator; M is formed in place for the factorisation and undone afterwards.
      update(a1_, w, opts_.jacobian_interval);
      shift_in_place(a1_, shift);
      ilu_.factor(a1_);
      shift_in_place(a1_, shift);  // -(S - A1) + S = A1 again
    } else if (mg_) {
      if constexpr (std::is_same_v<T, float>) {
        update(p_, w, opts_.preconditioner_interval);
        if (opts_.preconditioner_interval > 1) {
          m_ = p_;
          shift_in_place(m_, shift);
          mg_->factor(m_);
        } else {
          shift_in_place(p_, shift);  // reassembled at the next step
          mg_->factor(p_);
        }
      }
    } else if (opts_.preconditioner_interval > 1) {
      // Near convergence the Jacobian hardly moves (a trace's warm start, AGARD coarse: 0.5 s an
      // assembly, a third of a step).
      update(p_, w, opts_.preconditioner_interval);
      ilu_.factor_diagonal_minus(p_, shift);
    } else {
      // The preconditioner is factorised in the Jacobian's own storage: one block matrix in
      // memory, not two (the Jacobian is assembled afresh every step).
      ilu_.release();
      update(p_, w, 1);
      shift_in_place(p_, shift);
      ilu_.factor(std::move(p_));
    }
  } catch (const linalg::SingularPivot& e) {
    if (mg_ && mg_->failed_level() > 0)
      fail("steady step {} (CFL {:.3g}): {} of the multigrid preconditioner's coarse level {} ({} aggregated cells)",
           info.step, info.size, e.what(), mg_->failed_level(), mg_->level_rows(mg_->failed_level()));
    fail("steady step {} (CFL {:.3g}): {}, at {}", info.step, info.size, e.what(),
         sys_.cell_name(static_cast<std::size_t>(e.row())));
  }
}

template <class T>
stability::PtcLinearResult SteadyLinearSolver<T>::solve(const double* w, const double* r,
                                                        const stability::PtcStepInfo& info, double* dw) {
  if (info.retry) refresh_jacobian_ = true;  // the CFL was cut
  const double cfl = info.size;
  const std::vector<double> lam = spectral_radius(sys_, w);
  std::vector<double> shift(sys_.n_cells());
  for (std::size_t c = 0; c < sys_.n_cells(); ++c) shift[c] = lam[c] / (cfl * sys_.volume(c));  // 1/dt
  t_.reset();
  factor(w, shift, info);
  ilu_s += t_.seconds();
  const bool exact_assembled = j2_ && sys_.options().order == 2;
  if (exact_assembled) {
    t_.reset();
    assemble_jacobian(sys_, w, 2, *j2_);
    jacobian_s += t_.seconds();
  }
  const auto apply = [&](const double* x, double* y) {
    if (keep_a1_) {
      a1_.multiply(x, y);
    } else if (exact_assembled) {
      j2_->multiply(x, y);
    } else {
      matrix_free_product(sys_, w, x, y, scratch_);
    }
    for (std::size_t c = 0; c < sys_.n_cells(); ++c)
      for (int v = 0; v < kNumVars; ++v) y[kNumVars * c + v] = shift[c] * x[kNumVars * c + v] - y[kNumVars * c + v];
  };
  const auto precond = [&](const double* x, double* y) {
    if (mg_)
      mg_->solve(x, y);
    else
      ilu_.solve(x, y);
  };
  t_.reset();
  const sundials::KrylovResult kr = gmres_->solve(apply, precond, r, dw);
  krylov_s += t_.seconds();
  // A solve that missed its tolerance means the CFL outran the preconditioner: a fresh Jacobian.
  if (!kr.converged) refresh_jacobian_ = true;
  return {kr.converged, kr.iterations, kr.initial_residual > 0 ? kr.final_residual / kr.initial_residual : 0.0,
          kr.message};
}

template class SteadyLinearSolver<float>;
template class SteadyLinearSolver<double>;

}  // namespace aerohopf::flow::detail
