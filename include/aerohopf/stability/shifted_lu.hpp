#pragma once
// The default shifted solvers behind DynamicalSystem::shifted_solver(): exact complex LU
// factorisations of A - sigma I, sparse (UMFPACK) or dense.
// Both refuse an exactly singular shift with an aerohopf::Error instead of dividing by zero.
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <complex>
#include <memory>

#include "aerohopf/stability/dynamical_system.hpp"

namespace aerohopf::stability {

/// Complex sparse LU (UMFPACK) of A - sigma I.
class SparseShiftedLu final : public ShiftedSolver {
 public:
  /// Factors A - sigma I; throws aerohopf::Error if A is not square or the factorisation fails.
  SparseShiftedLu(const Eigen::SparseMatrix<double>& a, std::complex<double> sigma);
  ~SparseShiftedLu() override;
  /// z = (A - sigma I)^{-1} r.
  void solve(const double* r_re, const double* r_im, double* z_re, double* z_im) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Dense complex LU with partial pivoting of A - sigma I.
class DenseShiftedLu final : public ShiftedSolver {
 public:
  /// Factors A - sigma I; throws aerohopf::Error for a zero pivot (exactly singular shift).
  DenseShiftedLu(const Eigen::MatrixXd& a, std::complex<double> sigma);
  /// z = (A - sigma I)^{-1} r.
  void solve(const double* r_re, const double* r_im, double* z_re, double* z_im) override;

 private:
  Eigen::PartialPivLU<Eigen::MatrixXcd> lu_;
  Eigen::VectorXcd work_;
};

}  // namespace aerohopf::stability
