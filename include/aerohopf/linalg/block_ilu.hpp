#pragma once
// Block ILU(0): incomplete LU on the block pattern of a BlockSparseMatrix, the preconditioner of
// the Newton-Krylov flow and Hopf solves. L is unit lower (stored as L_ik), U keeps A's upper
// pattern, and the diagonal blocks of U are stored inverted so solve() only multiplies.
// T = float halves the factor's memory; the elimination then runs in single precision, which is
// ample for a preconditioner, while solve() reads and writes double vectors. T = complex<float>
// factors a complex-shifted matrix A - sigma I (factor_shifted) for complex<double> vectors.
#include <type_traits>
#include <utility>
#include <vector>

#include "aerohopf/core/error.hpp"
#include "aerohopf/linalg/block_sparse.hpp"

namespace aerohopf::linalg {

/// A pivot block that is singular or not finite: the message names the block row, and row()
/// gives it, for a caller that can say what the row is (a flow cell: flow::EulerSystem::cell_name).
class SingularPivot : public Error {
 public:
  SingularPivot(const std::string& what, int row) : Error(what), row_(row) {}
  int row() const { return row_; }

 private:
  int row_;
};

/// The block pattern of ILU(level) of a matrix with this pattern (columns of every row,
/// ascending, the diagonal included): the fill entries whose level of fill, lev(i, j) =
/// min over k of lev(i, k) + lev(k, j) + 1 (0 for A's own entries), is at most `level`.
/// BlockIlu0 on a matrix with this pattern (A's values, zeros in the fill) is ILU(level).
std::vector<std::vector<int>> ilu_fill_pattern(const std::vector<std::vector<int>>& pattern, int level);

template <int B, class T = double>
class BlockIlu0 {
 public:
  using Matrix = BlockSparseMatrix<B, T>;
  using Block = typename Matrix::Block;
  using Vector = typename Matrix::Vector;
  using V = typename Vector::Scalar;  ///< double, or complex<double> for complex T

  BlockIlu0() = default;
  explicit BlockIlu0(const Matrix& a) { factor(a); }

  /// L U ~= A on A's block pattern (no fill). Reuses storage when called again with a matrix of
  /// the same size. Throws SingularPivot naming the block row if a pivot block is singular
  /// (relative to its own scale) or not finite.
  void factor(const Matrix& a);
  /// The same from a matrix of the other precision (its values are rounded or widened to T).
  template <class U, class = std::enable_if_t<!std::is_same_v<U, T>>>
  void factor(const BlockSparseMatrix<B, U>& a) {
    lu_.resize(a.nnz_blocks());
    for (int idx = 0; idx < a.nnz_blocks(); ++idx) lu_[idx] = a.block_at(idx).template cast<T>();
    factor_in_storage(a.row_ptr(), a.col_idx(), diagonal_indices(a));
  }
  /// L U ~= A - shift I from a real matrix of either precision (shift may be complex for
  /// complex T), without a shifted copy of A.
  template <class U>
  void factor_shifted(const BlockSparseMatrix<B, U>& a, T shift) {
    lu_.resize(a.nnz_blocks());
    for (int idx = 0; idx < a.nnz_blocks(); ++idx) lu_[idx] = a.block_at(idx).template cast<T>();
    for (int r = 0; r < a.block_rows(); ++r) lu_[a.diagonal_index(r)].diagonal().array() -= shift;
    factor_in_storage(a.row_ptr(), a.col_idx(), diagonal_indices(a));
  }
  /// L U ~= diag(d) - A (d: one value per block row, on its whole diagonal) from a matrix of
  /// either precision, which is left as it is: the pseudo-transient Newton matrix from a kept
  /// Jacobian.
  template <class U>
  void factor_diagonal_minus(const BlockSparseMatrix<B, U>& a, const std::vector<double>& d) {
    lu_.resize(a.nnz_blocks());
    for (int idx = 0; idx < a.nnz_blocks(); ++idx) lu_[idx] = -a.block_at(idx).template cast<T>();
    for (int r = 0; r < a.block_rows(); ++r) lu_[a.diagonal_index(r)].diagonal().array() += static_cast<T>(d[r]);
    factor_in_storage(a.row_ptr(), a.col_idx(), diagonal_indices(a));
  }
  /// The same, factorising in a's own storage, which a gives up (half the memory of a copy).
  void factor(Matrix&& a);
  /// L U ~= A - shift I in a's own storage, which a gives up.
  void factor_shifted(Matrix&& a, T shift) {
    for (int r = 0; r < a.block_rows(); ++r) a.block_at(a.diagonal_index(r)).diagonal().array() -= shift;
    factor(std::move(a));
  }
  /// Frees the factors.
  void release() {
    typename Matrix::BlockStorage().swap(lu_);  // frees the capacity, unlike clear()
    diag_.clear();
  }
  /// z = (L U)^{-1} r, vectors of length B * block_rows(); r and z may be the same array.
  /// Allocation-free.
  void solve(const V* r, V* z) const;

  /// True after a factor() that succeeded (a failed one leaves the object unfactored).
  bool factored() const { return !diag_.empty(); }
  /// Number of block rows of the factored matrix.
  int block_rows() const { return static_cast<int>(diag_.size()); }

 private:
  template <class M>
  static std::vector<int> diagonal_indices(const M& a) {
    std::vector<int> d(a.block_rows());
    for (int r = 0; r < a.block_rows(); ++r) d[r] = a.diagonal_index(r);
    return d;
  }
  // lu_ holds the matrix values on entry
  void factor_in_storage(const std::vector<int>& row_ptr, const std::vector<int>& col_idx, std::vector<int> diag);
  std::vector<int> row_ptr_;
  std::vector<int> col_idx_;
  std::vector<int> diag_;
  typename Matrix::BlockStorage lu_;
  std::vector<int> position_;  // factor() scratch: column -> storage index in the current row
};

/// Block D-ILU of a real matrix shifted by a complex sigma: M = (D + L) D^{-1} (D + U), where L
/// and U are A's own off-diagonal blocks (kept in float) and only the pivots
/// D_i = A_ii - sigma I - sum_{k < i} A_ik D_k^{-1} A_ki are computed (stored inverted, in
/// float: the real part in A's diagonal slot, the imaginary part beside). On a pattern where
/// ILU(0) updates no off-diagonal block (the face-neighbour stencil of a structured grid: its
/// cell graph has no triangles), M is ILU(0) of A - sigma I, in 4 (nnz + n) block entries
/// instead of 8 nnz: 800 against 1400 bytes per cell for a 7-point 5 x 5 stencil. Requires a
/// structurally symmetric pattern (a_ik stored => a_ki stored).
template <int B>
class ShiftedBlockDilu {
 public:
  using Matrix = BlockSparseMatrix<B, float>;
  using Block = typename Matrix::Block;

  /// Throws SingularPivot naming the block row if a pivot is singular or not finite, and
  /// aerohopf::Error if the pattern is not structurally symmetric.
  template <class U>
  void factor(const BlockSparseMatrix<B, U>& a, std::complex<double> sigma);
  /// The same in a's own storage, which a gives up: no copy of the matrix exists at any time.
  void factor(Matrix&& a, std::complex<double> sigma);
  /// The same viewing a (which must stay alive and unchanged while this object is used): only
  /// the pivots are stored (2 blocks per row, 1 for a real sigma), for a caller that keeps A
  /// anyway (a multigrid cycle's defects).
  void factor_viewing(const Matrix& a, std::complex<double> sigma);
  /// z = M^{-1} r for a real sigma on real vectors (one part of the work of solve()); z may be r.
  void solve_real(const double* r, double* z) const;
  /// z = M^{-1} r on split complex vectors (r_im null: zero) of length B * block_rows(); z may
  /// be r. Allocation-free.
  void solve(const double* r_re, const double* r_im, double* z_re, double* z_im) const;
  int block_rows() const { return static_cast<int>(diag_.size()); }

 private:
  template <class M>
  void copy_pattern(const M& a);
  // blocks_ holds the matrix values on entry
  void factor_in_storage(std::complex<double> sigma);
  std::vector<int> row_ptr_, col_idx_, diag_;  // A's pattern; diag_[i]: row i's diagonal slot
  typename Matrix::BlockStorage blocks_;       // A's off-diagonal blocks; Re D_i^{-1} in the diagonal slots
  typename Matrix::BlockStorage pivot_im_;     // Im D_i^{-1}
  const Matrix* view_ = nullptr;               // factor_viewing: A's blocks are read here ...
  typename Matrix::BlockStorage pivot_re_;     // ... and Re D_i^{-1} kept here
  const Block& block(int idx) const { return view_ ? view_->block_at(idx) : blocks_[idx]; }
  const Block& pivot_re(int i) const { return view_ ? pivot_re_[i] : blocks_[diag_[i]]; }
};

extern template class ShiftedBlockDilu<2>;
extern template class ShiftedBlockDilu<5>;
extern template void ShiftedBlockDilu<5>::factor(const BlockSparseMatrix<5, double>&, std::complex<double>);
extern template void ShiftedBlockDilu<5>::factor(const BlockSparseMatrix<5, float>&, std::complex<double>);

/// In-place inverse of a small dense block by Gauss-Jordan elimination with partial pivoting.
/// Returns false (block partly overwritten) if a pivot falls below B * eps * max|a_ij|, so a
/// singular block is reported rather than divided by.
template <int B, class T>
bool invert_block(Eigen::Matrix<T, B, B, Eigen::RowMajor>& a);

extern template class BlockIlu0<2>;
extern template class BlockIlu0<3>;
extern template class BlockIlu0<4>;
extern template class BlockIlu0<5>;
extern template class BlockIlu0<2, float>;
extern template class BlockIlu0<5, float>;
extern template class BlockIlu0<10>;
extern template class BlockIlu0<10, float>;
extern template class BlockIlu0<5, std::complex<float>>;

}  // namespace aerohopf::linalg
