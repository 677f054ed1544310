#include "aerohopf/flow/jacobian.hpp"

#include <cmath>
#include <limits>

#include "aerohopf/core/error.hpp"
#include "aerohopf/flow/face_flux.hpp"
#include "face_loop.hpp"

namespace aerohopf::flow {

namespace {

using Mat5 = Eigen::Matrix<double, kNumVars, kNumVars, Eigen::RowMajor>;

/// Where a stencil cell's state comes from: a global cell and the 5x5 derivative of the state
/// with respect to that cell's state (identity for interior cells and connections).
struct Source {
  int cell = -1;
  int rule = -1;  ///< ghost rule index in its block, -1 for interior cells
};

/// Per-block lookup from CellLayout index to ghost rule, plus each rule's 5x5 derivative.
struct GhostJacobians {
  std::vector<std::vector<int>> rule_of;                                  // [block][layout index] -> rule or -1
  std::vector<std::vector<Mat5, Eigen::aligned_allocator<Mat5>>> dghost;  // [block][rule]
};

GhostJacobians ghost_jacobians(const EulerSystem& sys, bool with_values) {
  GhostJacobians gj;
  const auto& g = sys.grid();
  gj.rule_of.resize(g.blocks.size());
  gj.dghost.resize(g.blocks.size());
  for (std::size_t b = 0; b < g.blocks.size(); ++b) {
    const grid::CellLayout lay(g.blocks[b].n_cells());
    gj.rule_of[b].assign(lay.size, -1);
    const auto& rules = sys.ghost_rules()[b];
    for (std::size_t r = 0; r < rules.size(); ++r) gj.rule_of[b][rules[r].dst] = static_cast<int>(r);
    if (!with_values) continue;
    gj.dghost[b].resize(rules.size());
    for (std::size_t r = 0; r < rules.size(); ++r) {
      const double* u = sys.state_field()[rules[r].src_block].data().data() + kNumVars * rules[r].src;
      Cons<Dual<kNumVars>> U;
      for (int v = 0; v < kNumVars; ++v) U[v] = Dual<kNumVars>::variable(u[v], v);
      const auto G = ghost_state(rules[r], U, sys.free_stream());
      for (int i = 0; i < kNumVars; ++i)
        for (int j = 0; j < kNumVars; ++j) gj.dghost[b][r](i, j) = G[i].d[j];
    }
  }
  return gj;
}

Source resolve(const EulerSystem& sys, const GhostJacobians& gj, int b, const grid::Ijk& c) {
  const grid::Ijk nc = sys.grid().blocks[b].n_cells();
  const grid::CellLayout lay(nc);
  if (lay.interior(c)) return {static_cast<int>(sys.numbering().global(b, nc, c[0], c[1], c[2])), -1};
  const int r = gj.rule_of[b][lay.index(c)];
  AEROHOPF_ASSERT(r >= 0);
  return {static_cast<int>(sys.ghost_rules()[b][r].src_cell), r};
}

int row_of(const EulerSystem& sys, int b, const grid::Ijk& c) {
  const grid::Ijk nc = sys.grid().blocks[b].n_cells();
  if (!grid::CellLayout(nc).interior(c)) return -1;
  return static_cast<int>(sys.numbering().global(b, nc, c[0], c[1], c[2]));
}

/// d F / d (stencil states), n_states = 2 (order 1: L1, R1) or 4 (order 2).
template <int NS>
std::array<Mat5, NS> flux_derivatives(const EulerSystem& sys, int b, const std::array<grid::Ijk, 4>& st,
                                      const FaceGeom& f, const FlowOptions& o, FaceKind kind) {
  constexpr int N = NS * kNumVars;
  const auto& field = sys.state_field()[b];
  std::array<Cons<Dual<N>>, 4> U;
  const int first = NS == 2 ? 1 : 0;
  for (int s = 0; s < 4; ++s) {
    const double* u = field.at(st[s]);
    for (int v = 0; v < kNumVars; ++v)
      U[s][v] = (s >= first && s < first + NS) ? Dual<N>::variable(u[v], (s - first) * kNumVars + v) : Dual<N>(u[v]);
  }
  const Cons<Dual<N>> F = face_flux(U[0], U[1], U[2], U[3], f, o, kind);
  std::array<Mat5, NS> dF;
  for (int s = 0; s < NS; ++s)
    for (int i = 0; i < kNumVars; ++i)
      for (int j = 0; j < kNumVars; ++j) dF[s](i, j) = F[i].d[s * kNumVars + j];
  return dF;
}

}  // namespace

std::vector<std::vector<int>> jacobian_pattern(const EulerSystem& sys, int order) {
  AEROHOPF_CHECK(order == 1 || order == 2, "Jacobian order must be 1 or 2, got {}", order);
  std::vector<std::vector<int>> cols(sys.n_cells());
  const GhostJacobians gj = ghost_jacobians(sys, false);
  for (int b = 0; b < static_cast<int>(sys.grid().blocks.size()); ++b) {
    detail::for_each_face(sys.state_field()[b].layout(), [&](const detail::FaceVisit& v) {
      const std::array<grid::Ijk, 4> st = v.stencil();
      const int rows[2] = {row_of(sys, b, st[1]), row_of(sys, b, st[2])};
      for (int s = (order == 1 ? 1 : 0); s < (order == 1 ? 3 : 4); ++s) {
        const int c = resolve(sys, gj, b, st[s]).cell;
        for (int r : rows)
          if (r >= 0) cols[r].push_back(c);
      }
    });
  }
  for (std::size_t r = 0; r < cols.size(); ++r) cols[r].push_back(static_cast<int>(r));
  return cols;
}

template <class T>
void assemble_jacobian(const EulerSystem& sys, const double* w, int order, linalg::BlockSparseMatrix<kNumVars, T>& J) {
  AEROHOPF_CHECK(order == 1 || order == 2, "Jacobian order must be 1 or 2, got {}", order);
  FlowOptions o = sys.options();
  o.order = order;
  sys.load_state(w);
  const GhostJacobians gj = ghost_jacobians(sys, true);
  J.set_zero();
  for (int b = 0; b < static_cast<int>(sys.grid().blocks.size()); ++b) {
    const auto& geo = sys.geometry()[b];
    detail::for_each_face(sys.state_field()[b].layout(), [&](const detail::FaceVisit& v) {
      const std::array<grid::Ijk, 4> st = v.stencil();
      const Vec3& S = geo.metrics.face_area[v.d][v.face];
      const FaceGeom f{{S[0], S[1], S[2]}, geo.face_sweep[v.d][v.face]};
      const int rows[2] = {row_of(sys, b, st[1]), row_of(sys, b, st[2])};
      const double signs[2] = {-1.0, 1.0};
      auto add = [&](int s, const Mat5& dF) {
        const Source src = resolve(sys, gj, b, st[s]);
        const Mat5 D = src.rule < 0 ? dF : Mat5(dF * gj.dghost[b][src.rule]);
        for (int k = 0; k < 2; ++k)
          if (rows[k] >= 0) J.block(rows[k], src.cell) += ((signs[k] / sys.volume(rows[k])) * D).template cast<T>();
      };
      const FaceKind kind = sys.face_kind(b, v.d, v.face);
      if (order == 1) {
        const auto dF = flux_derivatives<2>(sys, b, st, f, o, kind);
        for (int s = 0; s < 2; ++s) add(s + 1, dF[s]);
      } else {
        const auto dF = flux_derivatives<4>(sys, b, st, f, o, kind);
        for (int s = 0; s < 4; ++s) add(s, dF[s]);
      }
    });
  }
  for (std::size_t c = 0; c < sys.n_cells(); ++c) {
    const int r = static_cast<int>(c);
    J.block(r, r).diagonal().array() -= static_cast<T>(sys.volume_rate(c) / sys.volume(c));
  }
}

template void assemble_jacobian<double>(const EulerSystem&, const double*, int, BlockMatrix&);
template void assemble_jacobian<float>(const EulerSystem&, const double*, int, FloatBlockMatrix&);

/// Every cell of block b's padded layout with its K directional derivatives: interior cells from
/// x, ghosts through their rule (a ghost's source is always an interior cell). Order 2 keeps the
/// primitive variables, as the residual's MUSCL reconstruction does.
template <int K>
void seeded_cells(const EulerSystem& sys, int b, int order, const std::array<const double*, K>& x,
                  std::vector<Cons<Dual<K>>>& cells) {
  using D = Dual<K>;
  const grid::Ijk nc = sys.grid().blocks[b].n_cells();
  const grid::CellLayout& lay = sys.state_field()[b].layout();
  cells.assign(lay.size, Cons<D>{});
  const auto seeded = [&](const double* u, std::size_t cell) {
    Cons<D> U;
    for (int v = 0; v < kNumVars; ++v) {
      U[v] = D(u[v]);
      for (int k = 0; k < K; ++k) U[v].d[k] = x[k][kNumVars * cell + v];
    }
    return U;
  };
  for (int kk = 0; kk < nc[2]; ++kk)
    for (int j = 0; j < nc[1]; ++j)
      for (int i = 0; i < nc[0]; ++i)
        cells[lay.index(i, j, kk)] = seeded(sys.state_field()[b].at(i, j, kk), sys.numbering().global(b, nc, i, j, kk));
  for (const GhostRule& r : sys.ghost_rules()[b]) {
    const double* u = sys.state_field()[r.src_block].data().data() + kNumVars * r.src;
    cells[r.dst] = ghost_state(r, seeded(u, r.src_cell), sys.free_stream());
  }
  if (order == 2)
    for (Cons<D>& c : cells)
      if (c[0].v != 0.0) c = to_primitive(c);  // edge and corner ghosts are never filled or used
}

template <int K>
void jacobian_product(const EulerSystem& sys, const double* w, int order, const std::array<const double*, K>& x,
                      const std::array<double*, K>& y) {
  AEROHOPF_CHECK(order == 1 || order == 2, "Jacobian order must be 1 or 2, got {}", order);
  using D = Dual<K>;
  FlowOptions o = sys.options();
  o.order = order;
  sys.load_state(w);
  const auto& g = sys.grid();
  const std::size_t n = sys.size();
  for (int k = 0; k < K; ++k) std::fill(y[k], y[k] + n, 0.0);
  std::vector<Cons<D>> cells;
  for (int b = 0; b < static_cast<int>(g.blocks.size()); ++b) {
    const grid::Ijk nc = g.blocks[b].n_cells();
    const grid::CellLayout& lay = sys.state_field()[b].layout();
    seeded_cells<K>(sys, b, order, x, cells);
    const auto& geo = sys.geometry()[b];
    detail::for_each_face(lay, [&](const detail::FaceVisit& v) {
      const Vec3& S = geo.metrics.face_area[v.d][v.face];
      const FaceGeom f{{S[0], S[1], S[2]}, geo.face_sweep[v.d][v.face]};
      const Cons<D>* c = cells.data() + static_cast<std::ptrdiff_t>(v.right);
      const std::ptrdiff_t s = v.stride;
      const FaceKind kind = sys.face_kind(b, v.d, v.face);
      const Cons<D> F = order == 1 ? face_flux(c[-2 * s], c[-s], c[0], c[s], f, o, kind)
                                   : face_flux_prim(c[-2 * s], c[-s], c[0], c[s], f, o, kind);
      detail::scatter_to_cells(v, nc, [&](const grid::Ijk& cell, double sign) {
        const std::size_t row = kNumVars * sys.numbering().global(b, nc, cell[0], cell[1], cell[2]);
        for (int k = 0; k < K; ++k)
          for (int q = 0; q < kNumVars; ++q) y[k][row + q] += sign * F[q].d[k];
      });
    });
  }
  for (std::size_t c = 0; c < sys.n_cells(); ++c) {
    const double inv = 1.0 / sys.volume(c), rate = sys.volume_rate(c);
    for (int k = 0; k < K; ++k)
      for (int v = 0; v < kNumVars; ++v) {
        const std::size_t i = kNumVars * c + v;
        y[k][i] = (y[k][i] - rate * x[k][i]) * inv;
      }
  }
}

template void jacobian_product<1>(const EulerSystem&, const double*, int, const std::array<const double*, 1>&,
                                  const std::array<double*, 1>&);
template void jacobian_product<2>(const EulerSystem&, const double*, int, const std::array<const double*, 2>&,
                                  const std::array<double*, 2>&);

namespace {
// Relative step of the central difference; see jacobian.hpp for the choice.
constexpr double kMatrixFreeStep = 1e-7;
}  // namespace

void matrix_free_product(const EulerSystem& sys, const double* w, const double* x, double* ax,
                         std::vector<double>& scratch) {
  const std::size_t n = sys.size();
  scratch.resize(2 * n);  // the perturbed state and R(w - h x); R(w + h x) goes straight to ax
  double* wp = scratch.data();
  double* rm = wp + n;
  double xn = 0.0, wn = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    xn += x[i] * x[i];
    wn += w[i] * w[i];
  }
  xn = std::sqrt(xn / static_cast<double>(n));
  wn = std::sqrt(wn / static_cast<double>(n));
  if (xn == 0.0) {
    std::fill(ax, ax + n, 0.0);
    return;
  }
  const double h = kMatrixFreeStep * (1.0 + wn) / xn;
  for (std::size_t i = 0; i < n; ++i) wp[i] = w[i] + h * x[i];
  sys.residual(wp, ax);
  for (std::size_t i = 0; i < n; ++i) wp[i] = w[i] - h * x[i];
  sys.residual(wp, rm);
  for (std::size_t i = 0; i < n; ++i) ax[i] = (ax[i] - rm[i]) / (2.0 * h);
}

}  // namespace aerohopf::flow
