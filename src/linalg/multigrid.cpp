// Aggregation multigrid: Galerkin coarse operators and the V(s, s) cycle with block ILU(0)
// smoothing.
#include "aerohopf/linalg/multigrid.hpp"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <mutex>

#include "aerohopf/core/error.hpp"

namespace aerohopf::linalg {

void check_aggregation(const Aggregation& a, int n) {
  AEROHOPF_CHECK(static_cast<int>(a.coarse.size()) == n && static_cast<int>(a.weight.size()) == n,
                 "an aggregation of {} rows for {} fine rows", a.coarse.size(), n);
  AEROHOPF_CHECK(a.n_coarse >= 1 && a.n_coarse <= n, "{} aggregates of {} rows", a.n_coarse, n);
  std::vector<double> sum(a.n_coarse, 0.0);
  for (int i = 0; i < n; ++i) {
    AEROHOPF_CHECK(a.coarse[i] >= 0 && a.coarse[i] < a.n_coarse, "row {} in aggregate {} of {}", i, a.coarse[i],
                   a.n_coarse);
    AEROHOPF_CHECK(a.weight[i] > 0.0 && std::isfinite(a.weight[i]), "row {} has weight {}", i, a.weight[i]);
    sum[a.coarse[i]] += a.weight[i];
  }
  for (int c = 0; c < a.n_coarse; ++c)
    AEROHOPF_CHECK(std::abs(sum[c] - 1.0) <= 1e-9, "the weights of aggregate {} sum to {}, not 1", c, sum[c]);
}

template <int B>
BlockSparseMatrix<B, float> galerkin_product(const BlockSparseMatrix<B, float>& a, const Aggregation& agg) {
  const int n = a.block_rows();
  std::vector<std::vector<int>> cols(agg.n_coarse);
  for (int i = 0; i < n; ++i) {
    auto& row = cols[agg.coarse[i]];
    for (int idx = a.row_ptr()[i]; idx < a.row_ptr()[i + 1]; ++idx) row.push_back(agg.coarse[a.col_idx()[idx]]);
  }
  for (int c = 0; c < agg.n_coarse; ++c) {
    auto& row = cols[c];
    row.push_back(c);  // every row keeps a diagonal block
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
  }
  BlockSparseMatrix<B, float> ac(cols);
  for (int i = 0; i < n; ++i) {
    const int ci = agg.coarse[i];
    const float w = static_cast<float>(agg.weight[i]);
    for (int idx = a.row_ptr()[i]; idx < a.row_ptr()[i + 1]; ++idx)
      ac.block_at(ac.find(ci, agg.coarse[a.col_idx()[idx]])) += w * a.block_at(idx);
  }
  return ac;
}

namespace {

/// coarse = R fine: each aggregate's weighted average of its rows (B values per row).
template <int B>
void restrict_rows(const Aggregation& agg, const double* fine, std::vector<double>& coarse) {
  std::fill(coarse.begin(), coarse.end(), 0.0);
  for (std::size_t i = 0; i < agg.coarse.size(); ++i) {
    const double w = agg.weight[i];
    double* c = coarse.data() + static_cast<std::size_t>(B) * static_cast<std::size_t>(agg.coarse[i]);
    const double* f = fine + static_cast<std::size_t>(B) * i;
    for (int v = 0; v < B; ++v) c[v] += w * f[v];
  }
}

/// fine += scale P coarse: each aggregate's value added to its rows.
template <int B>
void prolong_add(const Aggregation& agg, double scale, const std::vector<double>& coarse, double* fine) {
  for (std::size_t i = 0; i < agg.coarse.size(); ++i) {
    const double* c = coarse.data() + static_cast<std::size_t>(B) * static_cast<std::size_t>(agg.coarse[i]);
    double* f = fine + static_cast<std::size_t>(B) * i;
    for (int v = 0; v < B; ++v) f[v] += scale * c[v];
  }
}

}  // namespace

template <int B>
struct AggregationMultigrid<B>::Level {
  Matrix own;               // the coarse operator (levels past the fine one)
  ShiftedBlockDilu<B> ilu;  // smoother (D-ILU viewing the level's matrix), or the coarsest solve when not direct
  SparseLu direct;          // the coarsest solve, when small enough
  bool is_direct = false;
  mutable std::vector<double> r, z, d;  // this level's right-hand side, solution, defect
};

template <int B>
AggregationMultigrid<B>::AggregationMultigrid(std::vector<Aggregation> levels, MultigridOptions o)
    : aggregations_(std::move(levels)), opts_(o) {
  AEROHOPF_CHECK(opts_.smoothing >= 1, "multigrid: {} smoothing steps (at least 1)", opts_.smoothing);
  for (std::size_t l = 0; l + 1 < aggregations_.size(); ++l)
    AEROHOPF_CHECK(static_cast<int>(aggregations_[l + 1].coarse.size()) == aggregations_[l].n_coarse,
                   "multigrid: level {} has {} rows, its coarsening {}", l + 1, aggregations_[l].n_coarse,
                   aggregations_[l + 1].coarse.size());
}

template <int B>
AggregationMultigrid<B>::~AggregationMultigrid() = default;
template <int B>
AggregationMultigrid<B>::AggregationMultigrid(AggregationMultigrid&&) noexcept = default;
template <int B>
AggregationMultigrid<B>& AggregationMultigrid<B>::operator=(AggregationMultigrid&&) noexcept = default;

template <int B>
int AggregationMultigrid<B>::level_rows(int l) const {
  if (l == 0)
    return aggregations_.empty() ? (fine_ ? fine_->block_rows() : 0) : static_cast<int>(aggregations_[0].coarse.size());
  return aggregations_[static_cast<std::size_t>(l - 1)].n_coarse;
}

template <int B>
void AggregationMultigrid<B>::factor(const Matrix& fine) {
  if (!aggregations_.empty())
    AEROHOPF_CHECK(static_cast<int>(aggregations_[0].coarse.size()) == fine.block_rows(),
                   "multigrid: a coarsening of {} rows for a matrix of {}", aggregations_[0].coarse.size(),
                   fine.block_rows());
  fine_ = &fine;
  const int nl = levels();
  levels_.resize(static_cast<std::size_t>(nl));
  for (int l = 0; l < nl; ++l) {
    failed_level_ = l;
    auto& lv = levels_[static_cast<std::size_t>(l)];
    if (!lv) lv = std::make_unique<Level>();
    if (l > 0)
      lv->own = galerkin_product(l == 1 ? fine : levels_[static_cast<std::size_t>(l - 1)]->own,
                                 aggregations_[static_cast<std::size_t>(l - 1)]);
    const Matrix& a = l == 0 ? fine : lv->own;
    const std::size_t n = static_cast<std::size_t>(B) * static_cast<std::size_t>(a.block_rows());
    // Level 0's right-hand side and solution are the caller's (its r is allocated by an in-place
    // solve, for a copy of the input).
    lv->r.resize(l == 0 ? 0 : n);
    lv->z.resize(l == 0 ? 0 : n);
    lv->d.resize(n);
    lv->is_direct = l == nl - 1 && l > 0 && a.rows() <= opts_.direct_rows;
    if (lv->is_direct)
      lv->direct.factor(a.to_sparse());
    else
      lv->ilu.factor_viewing(a, 0.0);
  }
  failed_level_ = -1;
}

template <int B>
void AggregationMultigrid<B>::cycle(int l, const double* r, double* z) const {
  const Level& lv = *levels_[static_cast<std::size_t>(l)];
  const Matrix& a = l == 0 ? *fine_ : lv.own;
  const std::size_t n = lv.d.size();
  if (lv.is_direct) {
    lv.direct.solve(r, z);
    return;
  }
  lv.ilu.solve_real(r, z);
  if (l + 1 == levels()) return;
  const Aggregation& agg = aggregations_[static_cast<std::size_t>(l)];
  Level& next = *levels_[static_cast<std::size_t>(l) + 1];
  // Pre-smoothing past the first step: z += S^{-1} (r - A z).
  const auto smooth = [&] {
    a.multiply(z, lv.d.data());
    for (std::size_t i = 0; i < n; ++i) lv.d[i] = r[i] - lv.d[i];
    lv.ilu.solve_real(lv.d.data(), lv.d.data());
    for (std::size_t i = 0; i < n; ++i) z[i] += lv.d[i];
  };
  for (int s = 1; s < opts_.smoothing; ++s) smooth();
  // Coarse corrections: z += P A_c^{-1} R (r - A z), cycle_index times (V- or W-cycle).
  for (int g = 0; g < opts_.cycle_index; ++g) {
    a.multiply(z, lv.d.data());
    for (std::size_t i = 0; i < n; ++i) lv.d[i] = r[i] - lv.d[i];
    restrict_rows<B>(agg, lv.d.data(), next.r);
    cycle(l + 1, next.r.data(), next.z.data());
    prolong_add<B>(agg, opts_.correction_scale, next.z, z);
  }
  for (int s = 0; s < opts_.smoothing; ++s) smooth();
}

template <int B>
void AggregationMultigrid<B>::solve(const double* r, double* z) const {
  AEROHOPF_ASSERT(fine_ && !levels_.empty() && failed_level_ < 0);
  if (r == z) {  // the cycle reads r after writing z: work from a copy
    auto& copy = levels_[0]->r;
    copy.resize(levels_[0]->d.size());
    std::copy(r, r + copy.size(), copy.begin());
    r = copy.data();
  }
  cycle(0, r, z);
}

template <int B>
std::size_t AggregationMultigrid<B>::bytes() const {
  std::size_t total = 0;
  for (const auto& lv : levels_) {
    if (!lv) continue;
    total += static_cast<std::size_t>(lv->own.nnz_blocks()) * sizeof(typename Matrix::Block);
    total += (lv->r.size() + lv->z.size() + lv->d.size()) * sizeof(double);
  }
  // The D-ILU smoothers hold one (real) pivot block per row.
  for (int l = 0; l < levels(); ++l) {
    const auto& lv = levels_[static_cast<std::size_t>(l)];
    if (lv && !lv->is_direct) total += static_cast<std::size_t>(level_rows(l)) * sizeof(typename Matrix::Block);
  }
  return total;
}

// ---- ShiftedMultigrid ----------------------------------------------------------------------

template <int B>
struct ShiftedMultigrid<B>::Level {
  Matrix own;                // the coarse operator (levels past the fine one)
  ShiftedBlockDilu<B> dilu;  // smoother of A_l - sigma I
  std::unique_ptr<Eigen::SparseLU<Eigen::SparseMatrix<std::complex<double>>>> direct;  // the coarsest, when small
  std::size_t n = 0;                                                                   // scalar rows
};

template <int B>
struct ShiftedMultigrid<B>::Work {
  // Per level: right-hand side, solution and defect, real and imaginary parts.
  std::vector<std::vector<double>> r_re, r_im, z_re, z_im, d_re, d_im;
  std::vector<std::complex<double>> x;  // the direct solve's complex vector
};

template <int B>
struct ShiftedMultigrid<B>::Pool {
  std::mutex mutex;
  std::vector<std::unique_ptr<Work>> free;
};

template <int B>
ShiftedMultigrid<B>::ShiftedMultigrid(std::vector<Aggregation> levels, MultigridOptions o)
    : aggregations_(std::move(levels)), opts_(o), pool_(std::make_unique<Pool>()) {
  AEROHOPF_CHECK(opts_.smoothing >= 1, "multigrid: {} smoothing steps (at least 1)", opts_.smoothing);
}

template <int B>
ShiftedMultigrid<B>::~ShiftedMultigrid() = default;
template <int B>
ShiftedMultigrid<B>::ShiftedMultigrid(ShiftedMultigrid&&) noexcept = default;
template <int B>
ShiftedMultigrid<B>& ShiftedMultigrid<B>::operator=(ShiftedMultigrid&&) noexcept = default;

template <int B>
int ShiftedMultigrid<B>::level_rows(int l) const {
  if (l == 0) return fine_ ? fine_->block_rows() : 0;
  return aggregations_[static_cast<std::size_t>(l - 1)].n_coarse;
}

template <int B>
void ShiftedMultigrid<B>::set_operator(const Matrix& fine) {
  if (!aggregations_.empty())
    AEROHOPF_CHECK(static_cast<int>(aggregations_[0].coarse.size()) == fine.block_rows(),
                   "multigrid: a coarsening of {} rows for a matrix of {}", aggregations_[0].coarse.size(),
                   fine.block_rows());
  fine_ = &fine;
  levels_.clear();
  for (int l = 0; l < levels(); ++l) {
    auto lv = std::make_unique<Level>();
    if (l > 0)
      lv->own = galerkin_product(l == 1 ? fine : levels_.back()->own, aggregations_[static_cast<std::size_t>(l - 1)]);
    lv->n = static_cast<std::size_t>((l == 0 ? fine : lv->own).rows());
    levels_.push_back(std::move(lv));
  }
  std::lock_guard<std::mutex> lock(pool_->mutex);
  pool_->free.clear();
}

template <int B>
void ShiftedMultigrid<B>::factor(std::complex<double> sigma) {
  AEROHOPF_ASSERT(fine_);
  sigma_ = sigma;
  for (int l = 0; l < levels(); ++l) {
    failed_level_ = l;
    Level& lv = *levels_[static_cast<std::size_t>(l)];
    const Matrix& a = l == 0 ? *fine_ : lv.own;
    if (l == levels() - 1 && l > 0 && a.rows() <= opts_.direct_rows) {
      Eigen::SparseMatrix<std::complex<double>> m = a.to_sparse().template cast<std::complex<double>>();
      for (int i = 0; i < a.rows(); ++i) m.coeffRef(i, i) -= sigma;
      lv.direct = std::make_unique<Eigen::SparseLU<Eigen::SparseMatrix<std::complex<double>>>>();
      lv.direct->compute(m);
      AEROHOPF_CHECK(lv.direct->info() == Eigen::Success,
                     "multigrid: the coarsest level ({} rows) is singular at sigma = {} + {}i", a.rows(), sigma.real(),
                     sigma.imag());
    } else {
      lv.direct.reset();
      lv.dilu.factor_viewing(a, sigma);
    }
  }
  failed_level_ = -1;
}

// Kept whole: one level of the cycle, its defect and smoother lambdas on that level's work buffers.
template <int B>
void ShiftedMultigrid<B>::cycle(int l, const double* r_re, const double* r_im, double* z_re, double* z_im,
                                Work& work) const {
  const Level& lv = *levels_[static_cast<std::size_t>(l)];
  const Matrix& a = l == 0 ? *fine_ : lv.own;
  const std::size_t n = lv.n;
  if (lv.direct) {
    auto& x = work.x;
    x.resize(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = {r_re[i], r_im ? r_im[i] : 0.0};
    const Eigen::VectorXcd y =
        lv.direct->solve(Eigen::Map<const Eigen::VectorXcd>(x.data(), static_cast<Eigen::Index>(n)));
    for (std::size_t i = 0; i < n; ++i) {
      z_re[i] = y[static_cast<Eigen::Index>(i)].real();
      z_im[i] = y[static_cast<Eigen::Index>(i)].imag();
    }
    return;
  }
  lv.dilu.solve(r_re, r_im, z_re, z_im);
  if (l + 1 == levels()) return;
  double* d_re = work.d_re[static_cast<std::size_t>(l)].data();
  double* d_im = work.d_im[static_cast<std::size_t>(l)].data();
  const double sr = sigma_.real(), si = sigma_.imag();
  // d = r - (A - sigma I) z, both parts in one pass over A's blocks
  const auto defect = [&] {
    const int nb = a.block_rows();
    for (int row = 0; row < nb; ++row) {
      double acc_re[B] = {}, acc_im[B] = {};
      for (int idx = a.row_ptr()[row]; idx < a.row_ptr()[row + 1]; ++idx) {
        const float* m = a.block_at(idx).data();  // row-major
        const std::size_t c = static_cast<std::size_t>(B) * static_cast<std::size_t>(a.col_idx()[idx]);
        for (int i = 0; i < B; ++i) {
          double sre = 0.0, sim = 0.0;
          for (int j = 0; j < B; ++j) {
            const double mij = static_cast<double>(m[B * i + j]);
            sre += mij * z_re[c + j];
            sim += mij * z_im[c + j];
          }
          acc_re[i] += sre;
          acc_im[i] += sim;
        }
      }
      const std::size_t f = static_cast<std::size_t>(B) * static_cast<std::size_t>(row);
      for (int i = 0; i < B; ++i) {
        const double zr = z_re[f + i], zi = z_im[f + i];
        d_re[f + i] = r_re[f + i] - acc_re[i] + (sr * zr - si * zi);
        d_im[f + i] = (r_im ? r_im[f + i] : 0.0) - acc_im[i] + (sr * zi + si * zr);
      }
    }
  };
  const auto smooth = [&] {
    defect();
    lv.dilu.solve(d_re, d_im, d_re, d_im);
    for (std::size_t i = 0; i < n; ++i) {
      z_re[i] += d_re[i];
      z_im[i] += d_im[i];
    }
  };
  for (int s = 1; s < opts_.smoothing; ++s) smooth();
  const Aggregation& agg = aggregations_[static_cast<std::size_t>(l)];
  auto& cr_re = work.r_re[static_cast<std::size_t>(l) + 1];
  auto& cr_im = work.r_im[static_cast<std::size_t>(l) + 1];
  auto& cz_re = work.z_re[static_cast<std::size_t>(l) + 1];
  auto& cz_im = work.z_im[static_cast<std::size_t>(l) + 1];
  for (int g = 0; g < opts_.cycle_index; ++g) {
    defect();
    restrict_rows<B>(agg, d_re, cr_re);
    restrict_rows<B>(agg, d_im, cr_im);
    cycle(l + 1, cr_re.data(), cr_im.data(), cz_re.data(), cz_im.data(), work);
    prolong_add<B>(agg, opts_.correction_scale, cz_re, z_re);
    prolong_add<B>(agg, opts_.correction_scale, cz_im, z_im);
  }
  for (int s = 0; s < opts_.smoothing; ++s) smooth();
}

template <int B>
void ShiftedMultigrid<B>::solve(const double* r_re, const double* r_im, double* z_re, double* z_im) const {
  AEROHOPF_ASSERT(fine_ && failed_level_ < 0);
  std::unique_ptr<Work> work;
  {
    std::lock_guard<std::mutex> lock(pool_->mutex);
    if (!pool_->free.empty()) {
      work = std::move(pool_->free.back());
      pool_->free.pop_back();
    }
  }
  if (!work) {
    // Level 0's right-hand side and solution are the caller's: only its defect is allocated.
    work = std::make_unique<Work>();
    for (std::size_t l = 0; l < levels_.size(); ++l) {
      const std::size_t n = levels_[l]->n;
      for (auto* v : {&work->r_re, &work->r_im, &work->z_re, &work->z_im}) v->emplace_back(l == 0 ? 0 : n);
      for (auto* v : {&work->d_re, &work->d_im}) v->emplace_back(n);
    }
  }
  cycle(0, r_re, r_im, z_re, z_im, *work);
  std::lock_guard<std::mutex> lock(pool_->mutex);
  pool_->free.push_back(std::move(work));
}

template class AggregationMultigrid<2>;
template class AggregationMultigrid<5>;
template class ShiftedMultigrid<5>;
template BlockSparseMatrix<2, float> galerkin_product<2>(const BlockSparseMatrix<2, float>&, const Aggregation&);
template BlockSparseMatrix<5, float> galerkin_product<5>(const BlockSparseMatrix<5, float>&, const Aggregation&);

}  // namespace aerohopf::linalg
