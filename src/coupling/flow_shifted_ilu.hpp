#pragma once
// Internal to the coupling module: the float block ILU(0) of the shifted first-order flow
// Jacobian A_ff - sigma I, real (5 x 5 blocks) or complex (the real 10 x 10 form per cell).
#include <algorithm>
#include <complex>
#include <vector>

#include "aerohopf/flow/jacobian.hpp"
#include "aerohopf/linalg/block_ilu.hpp"

namespace aerohopf::coupling::detail {

/// (A_ff - sigma I)^{-1} approximately, on complex vectors as (re, im) arrays.
class FlowShiftedIlu {
  static constexpr int kNv = flow::kNumVars;
  using Complex = std::complex<double>;

 public:
  FlowShiftedIlu(const flow::BlockMatrix& A, Complex sigma) : complex_(sigma.imag() != 0.0) {
    if (!complex_) {
      auto P = linalg::BlockSparseMatrix<kNv, float>::same_pattern(A);
      for (int idx = 0; idx < A.nnz_blocks(); ++idx) P.block_at(idx) = A.block_at(idx).cast<float>();
      P.add_to_diagonal(std::vector<double>(static_cast<std::size_t>(A.block_rows()), -sigma.real()));
      real_.factor(std::move(P));
      return;
    }
    // Real form of A - (a + ib) I per cell: [[A - a, b], [-b, A - a]] on (re, im).
    std::vector<std::vector<int>> cols(static_cast<std::size_t>(A.block_rows()));
    for (int r = 0; r < A.block_rows(); ++r)
      cols[static_cast<std::size_t>(r)].assign(A.col_idx().begin() + A.row_ptr()[r], A.col_idx().begin() + A.row_ptr()[r + 1]);
    linalg::BlockSparseMatrix<2 * kNv, float> P(cols);
    for (int idx = 0; idx < A.nnz_blocks(); ++idx) {
      auto& b = P.block_at(idx);
      const Eigen::Matrix<float, kNv, kNv> a = A.block_at(idx).cast<float>();
      b.template topLeftCorner<kNv, kNv>() = a;
      b.template bottomRightCorner<kNv, kNv>() = a;
    }
    for (int r = 0; r < A.block_rows(); ++r) {
      auto& d = P.block_at(P.diagonal_index(r));
      for (int v = 0; v < kNv; ++v) {
        d(v, v) -= static_cast<float>(sigma.real());
        d(kNv + v, kNv + v) -= static_cast<float>(sigma.real());
        d(v, kNv + v) += static_cast<float>(sigma.imag());
        d(kNv + v, v) -= static_cast<float>(sigma.imag());
      }
    }
    complex_ilu_.factor(std::move(P));
    work_.resize(2 * static_cast<std::size_t>(A.rows()));
  }

  void solve(const double* r_re, const double* r_im, double* z_re, double* z_im) const {
    const std::size_t n = work_.size() / 2;
    if (!complex_) {
      real_.solve(r_re, z_re);
      if (r_im) real_.solve(r_im, z_im);
      else std::fill(z_im, z_im + n_real(), 0.0);
      return;
    }
    for (std::size_t c = 0; c < n / kNv; ++c)
      for (int v = 0; v < kNv; ++v) {
        work_[2 * kNv * c + v] = r_re[kNv * c + v];
        work_[2 * kNv * c + kNv + v] = r_im ? r_im[kNv * c + v] : 0.0;
      }
    complex_ilu_.solve(work_.data(), work_.data());
    for (std::size_t c = 0; c < n / kNv; ++c)
      for (int v = 0; v < kNv; ++v) {
        z_re[kNv * c + v] = work_[2 * kNv * c + v];
        z_im[kNv * c + v] = work_[2 * kNv * c + kNv + v];
      }
  }

 private:
  std::size_t n_real() const { return static_cast<std::size_t>(kNv) * static_cast<std::size_t>(real_.block_rows()); }
  bool complex_;
  linalg::BlockIlu0<kNv, float> real_;
  linalg::BlockIlu0<2 * kNv, float> complex_ilu_;
  mutable std::vector<double> work_;
};

}  // namespace aerohopf::coupling::detail
