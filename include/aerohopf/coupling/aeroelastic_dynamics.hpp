#pragma once
// The aeroelastic system as a stability::DynamicalSystem (p = {mu}), with its shifted solver:
// (A - sigma I) for complex sigma by a block LU of [A_ff - sigma, A_fs; A_sf, A_ss - sigma] in
// which A_ff - sigma is approximated by the block ILU(0) of the first-order flow Jacobian
// (5 x 5 blocks for real sigma, the real 10 x 10 form [A - a, b; -b, A - a] for sigma = a + ib,
// stored in float), and the structure enters exactly through its 2n x 2n Schur complement.
// The Exact level wraps that preconditioner in GMRES on the exact matrix-free coupled product.
#include <memory>

#include "aerohopf/coupling/aeroelastic_system.hpp"
#include "aerohopf/stability/dynamical_system.hpp"

namespace aerohopf::coupling {

/// How A x is formed: from the assembled blocks (exact second-order A_ff, A_fs, dQ/dw_f, dQ/ds,
/// assembled once per state w and exactly linear in x), or by the central difference of the
/// whole coupled residual (no storage; for solves whose w changes, like the full Hopf form).
enum class CoupledProduct { Assembled, MatrixFree };

struct ShiftedSolveOptions {
  CoupledProduct product = CoupledProduct::Assembled;
  /// Exact level up to this many unknowns: complex sparse LU of the assembled coupled matrix;
  /// above it, GMRES on the exact product with the block preconditioner.
  std::size_t direct_limit = 20000;
  int restart = 60;          ///< Exact level: GMRES(m) on the real 2N form
  int max_iters = 1200;
  double rel_tol = 1e-10;
};

class AeroelasticDynamics : public stability::DynamicalSystem {
 public:
  /// Views `sys` (which must outlive this object).
  explicit AeroelasticDynamics(const AeroelasticSystem& sys, ShiftedSolveOptions o = {}) : sys_(sys), opts_(o) {}

  std::size_t size() const override { return sys_.size(); }
  std::size_t n_params() const override { return 1; }
  std::string param_name(std::size_t) const override { return "mu"; }
  void rhs(const double* w, const std::vector<double>& p, double* f) const override { sys_.rhs(w, p[0], f); }
  /// y = A x, exact: the assembled blocks or the central difference (ShiftedSolveOptions).
  void jacobian_times(const double* w, const std::vector<double>& p, const double* x, double* y) const override;
  /// dR/dmu = [0; 0; M^{-1} Q], analytic.
  void param_derivative(const double* w, const std::vector<double>& p, std::size_t k, double* df) const override;
  /// The assembled coupled Jacobian as a scalar sparse matrix (exact level: second-order A_ff;
  /// approximate: first-order).
  bool sparse_jacobian(const double* w, const std::vector<double>& p, stability::JacobianLevel level,
                       Eigen::SparseMatrix<double>& A) const override;
  std::unique_ptr<stability::ShiftedSolver> shifted_solver(const double* w, const std::vector<double>& p,
                                                           std::complex<double> sigma,
                                                           stability::JacobianLevel level) const override;

  const AeroelasticSystem& system() const { return sys_; }

 private:
  struct Assembled {
    std::vector<double> w;  ///< the state the blocks belong to
    flow::BlockMatrix J2;
    Eigen::MatrixXd Afs, dQds;
    Eigen::SparseMatrix<double, Eigen::RowMajor> dQdw;
  };
  const Assembled& assembled(const double* w) const;

  const AeroelasticSystem& sys_;
  ShiftedSolveOptions opts_;
  mutable std::unique_ptr<Assembled> cache_;
};

/// The block-LU preconditioner of (A - sigma I) described above, built at (w, mu).
std::unique_ptr<stability::ShiftedSolver> coupled_block_preconditioner(const AeroelasticSystem& sys, const double* w,
                                                                       double mu, std::complex<double> sigma);

}  // namespace aerohopf::coupling
