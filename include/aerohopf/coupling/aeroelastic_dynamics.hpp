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
/// FirstOrder assembles the first-order A_ff instead: the Jacobian of the first-order scheme,
/// for the paper's first-to-second-order switching (a cheaper, more diagonally dominant Hopf
/// problem whose solution starts the exact one).
enum class CoupledProduct { Assembled, MatrixFree, FirstOrder };

struct ShiftedSolveOptions {
  CoupledProduct product = CoupledProduct::Assembled;
  /// Exact level up to this many unknowns: complex sparse LU of the assembled coupled matrix;
  /// above it, GMRES on the exact product with the block preconditioner.
  std::size_t direct_limit = 20000;
  int restart = 60;          ///< Exact level: GMRES(m) on the real 2N form
  int max_iters = 1200;
  double rel_tol = 1e-10;
};

/// Parameters p = {mu, r}: mu the density ratio, r = U / U_ref the free-stream speed relative to
/// the one the structural model was made for (optional, 1 if absent). In flow time L/U the
/// structure's stiffness and damping scale as K / r^2 and C / r at fixed mu, so r traces the
/// flutter speed at a fixed mass ratio (the Isogai case's speed index) and mu the density.
class AeroelasticDynamics : public stability::DynamicalSystem {
 public:
  /// Views `sys` (which must outlive this object).
  explicit AeroelasticDynamics(const AeroelasticSystem& sys, ShiftedSolveOptions o = {}) : sys_(sys), opts_(o) {}

  std::size_t size() const override { return sys_.size(); }
  std::size_t n_params() const override { return 2; }
  std::string param_name(std::size_t k) const override { return k == 0 ? "mu" : "speed_ratio"; }
  /// R(w, mu) of the system with the structural K / r^2 and C / r.
  void rhs(const double* w, const std::vector<double>& p, double* f) const override;
  /// y = A x, exact: the assembled blocks or the central difference (ShiftedSolveOptions).
  void jacobian_times(const double* w, const std::vector<double>& p, const double* x, double* y) const override;
  /// dR/dmu = [0; 0; M^{-1} Q] and dR/dr = [0; 0; M^{-1}(2 K q / r^3 + C qdot / r^2)], analytic.
  void param_derivative(const double* w, const std::vector<double>& p, std::size_t k, double* df) const override;
  /// The assembled coupled Jacobian as a scalar sparse matrix (exact level: second-order A_ff;
  /// approximate: first-order).
  bool sparse_jacobian(const double* w, const std::vector<double>& p, stability::JacobianLevel level,
                       Eigen::SparseMatrix<double>& A) const override;
  std::unique_ptr<stability::ShiftedSolver> shifted_solver(const double* w, const std::vector<double>& p,
                                                           std::complex<double> sigma,
                                                           stability::JacobianLevel level) const override;

  const AeroelasticSystem& system() const { return sys_; }
  /// dR_s/ds of the structure alone at speed ratio r: [[0, I], [-M^{-1} K / r^2, -M^{-1} C / r]].
  Eigen::MatrixXd structure_state_jacobian(double r) const;
  static double speed_ratio(const std::vector<double>& p) { return p.size() > 1 ? p[1] : 1.0; }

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

/// The block-LU preconditioner of (A - sigma I) described above, built at (w, mu); `Js` is the
/// structure's own dR_s/ds (the speed ratio's scaling applied).
std::unique_ptr<stability::ShiftedSolver> coupled_block_preconditioner(const AeroelasticSystem& sys, const double* w,
                                                                       double mu, std::complex<double> sigma,
                                                                       const Eigen::MatrixXd& Js);

}  // namespace aerohopf::coupling
