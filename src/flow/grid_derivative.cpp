// Exact grid derivatives of the residual and the wall forces at a fixed flow state: the
// metrics, swept-volume rates, ghost normals and face fluxes of EulerSystem::residual re-evaluated
// on dual-number points (positions and velocities seeded with the directions).
#include "aerohopf/flow/grid_derivative.hpp"

#include <cmath>

#include "aerohopf/core/error.hpp"
#include "aerohopf/flow/face_flux.hpp"
#include "aerohopf/flow/geometry_kernels.hpp"
#include "aerohopf/flow/ghosts.hpp"
#include "face_loop.hpp"
#include "wall_stencil.hpp"

namespace aerohopf::flow {

namespace {

/// Dual-number geometry of one block: face area vectors and swept-volume rates (FaceLayout
/// order per direction), cell volumes and volume rates (interior cells, i fastest).
template <class D>
struct DualGeometry {
  std::array<std::vector<Vec3T<D>>, 3> S;
  std::array<std::vector<D>, 3> q;
  std::vector<D> volume, rate;
};

/// The block's points (base, or zero where base is null) with the K directions dir[k] (null: 0)
/// as their derivatives.
template <int K>
std::vector<Vec3T<Dual<K>>> seeded_points(std::size_t np, const Vec3* base,
                                          const std::array<const BlockVectors*, K>& dir, std::size_t b) {
  using D = Dual<K>;
  std::vector<Vec3T<D>> out(np);
  for (std::size_t p = 0; p < np; ++p)
    for (int a = 0; a < 3; ++a) {
      D& x = out[p][a];
      x = D(base ? base[p][a] : 0.0);
      for (int k = 0; k < K; ++k) x.d[k] = dir[k] ? (*dir[k])[b][p][a] : 0.0;
    }
  return out;
}

/// The face area vectors and swept-volume rates of g from the points X and their velocities Xd
/// (empty: a grid at rest).
template <class D>
void dual_faces(const grid::Block& blk, const grid::BlockMetrics& m, const std::vector<Vec3T<D>>& X,
                const std::vector<Vec3T<D>>& Xd, DualGeometry<D>& g) {
  const grid::Ijk npt = blk.n_points();
  const std::ptrdiff_t stride[3] = {1, npt[0], static_cast<std::ptrdiff_t>(npt[0]) * npt[1]};
  for (int d = 0; d < 3; ++d) {
    const grid::Ijk& n = m.face_layout[d].n;
    const std::ptrdiff_t o1 = stride[(d + 1) % 3], o3 = stride[(d + 2) % 3], o2 = o1 + o3;
    g.S[d].resize(m.face_layout[d].size());
    g.q[d].assign(m.face_layout[d].size(), D(0.0));
    std::size_t f = 0;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i, ++f) {
          const std::ptrdiff_t p = i + stride[1] * j + stride[2] * k;
          const Vec3T<D>* x = X.data() + p;
          g.S[d][f] = face_area_kernel(x[0], x[o1], x[o2], x[o3]);
          if (!Xd.empty()) {
            const Vec3T<D>* v = Xd.data() + p;
            g.q[d][f] = sweep_kernel(x[0], x[o1], x[o2], x[o3], v[0], v[o1], v[o2], v[o3]);
          }
        }
  }
}

/// The cell volumes V = 1/3 sum_f +-(x_f - x_ref) . S_f (as grid::compute_metrics) and their
/// rates dV/dt = sum_f +-q_f, from the points X and g's faces.
template <class D>
void dual_volumes(const grid::Block& blk, const grid::BlockMetrics& m, const std::vector<Vec3T<D>>& X,
                  DualGeometry<D>& g) {
  const grid::Ijk npt = blk.n_points();
  const std::ptrdiff_t stride[3] = {1, npt[0], static_cast<std::ptrdiff_t>(npt[0]) * npt[1]};
  const grid::Ijk nc = m.n_cells;
  g.volume.resize(blk.cell_count());
  g.rate.resize(blk.cell_count());
  for (int k = 0; k < nc[2]; ++k)
    for (int j = 0; j < nc[1]; ++j)
      for (int i = 0; i < nc[0]; ++i) {
        const Vec3T<D>* v = X.data() + i + stride[1] * j + stride[2] * k;
        D v3(0.0), rate(0.0);
        for (int d = 0; d < 3; ++d) {
          const std::ptrdiff_t o1 = stride[(d + 1) % 3], o3 = stride[(d + 2) % 3], o2 = o1 + o3;
          for (int side = 0; side < 2; ++side) {
            const Vec3T<D>* p = v + side * stride[d];
            const Vec3T<D> xf = 0.25 * (p[0] + p[o1] + p[o2] + p[o3]) - v[0];
            grid::Ijk fi{i, j, k};
            fi[d] += side;
            const std::size_t fidx = m.face_layout[d].index(fi[0], fi[1], fi[2]);
            const D flux = dot(xf, g.S[d][fidx]);
            v3 += side == 1 ? flux : -flux;
            rate += side == 1 ? g.q[d][fidx] : -g.q[d][fidx];
          }
        }
        g.volume[m.cell_index(i, j, k)] = v3 / 3.0;
        g.rate[m.cell_index(i, j, k)] = rate;
      }
}

template <int K>
DualGeometry<Dual<K>> dual_geometry(const grid::Block& blk, const grid::BlockMetrics& m, std::size_t b,
                                    const BlockVectors& velocity, const std::array<GridDirection, K>& dirs) {
  bool moving = !velocity.empty();
  for (const GridDirection& g : dirs) moving = moving || g.dv != nullptr;
  std::array<const BlockVectors*, K> dx{}, dv{};
  for (int k = 0; k < K; ++k) {
    dx[k] = dirs[k].dx;
    dv[k] = dirs[k].dv;
  }
  const std::size_t np = blk.points().size();
  const auto X = seeded_points<K>(np, blk.points().data(), dx, b);
  const auto Xd = moving ? seeded_points<K>(np, velocity.empty() ? nullptr : velocity[b].data(), dv, b) : decltype(X){};
  DualGeometry<Dual<K>> g;
  dual_faces(blk, m, X, Xd, g);
  dual_volumes(blk, m, X, g);
  return g;
}

template <int K>
Cons<Dual<K>> constant(const double* u) {
  return {Dual<K>(u[0]), Dual<K>(u[1]), Dual<K>(u[2]), Dual<K>(u[3]), Dual<K>(u[4])};
}

}  // namespace

/// The block's cell states (held fixed) and ghosts in its padded layout; the ghosts of the
/// physical rules see the dual normals and sweeps of g.
template <int K>
void dual_cells(const EulerSystem& sys, int b, const DualGeometry<Dual<K>>& g, std::vector<Cons<Dual<K>>>& cells) {
  using D = Dual<K>;
  const auto& field = sys.state_field()[b];
  const grid::CellLayout& lay = field.layout();
  const grid::Ijk nc = lay.n;
  cells.assign(lay.size, Cons<D>{});
  for (int kk = 0; kk < nc[2]; ++kk)
    for (int j = 0; j < nc[1]; ++j)
      for (int i = 0; i < nc[0]; ++i) cells[lay.index(i, j, kk)] = constant<K>(field.at(i, j, kk));
  for (const GhostRule& r : sys.ghost_rules()[b]) {
    const Cons<D> src = constant<K>(sys.state_field()[r.src_block].data().data() + kNumVars * r.src);
    if (r.face_dir < 0) {
      cells[r.dst] = src;
      continue;
    }
    using std::sqrt;
    const Vec3T<D>& S = g.S[r.face_dir][r.face];
    const D area = sqrt(dot(S, S));
    const D n[3] = {r.face_sign * S[0] / area, r.face_sign * S[1] / area, r.face_sign * S[2] / area};
    const D vn = r.face_sign * g.q[r.face_dir][r.face] / area;
    cells[r.dst] = ghost_state(r.kind, src, sys.free_stream(), n, vn);
  }
}

/// The derivatives of block b's wall forces (p - p_inf) A_out, A_out out of the flow, into
/// dforce[k] at their wall_faces order.
template <int K>
void wall_force_derivatives(const EulerSystem& sys, int b, const DualGeometry<Dual<K>>& g,
                            const std::vector<Cons<Dual<K>>>& cells, const std::array<std::vector<Vec3>*, K>& dforce) {
  using D = Dual<K>;
  const FlowOptions& o = sys.options();
  const MusclParams mp{o.kappa, o.limiter_eps};
  const double pinf = pressure(sys.free_stream());
  const grid::CellLayout& lay = sys.state_field()[b].layout();
  const auto& m = sys.geometry()[b].metrics;
  int wall = 0;
  detail::for_each_wall_face(sys, [&](int fb, int n, const grid::Ijk& fc, const detail::WallStencil& st) {
    const int idx = wall++;
    if (fb != b) return;
    const D p =
        detail::face_pressure(cells[lay.index(st.c1)], cells[lay.index(st.c0)], cells[lay.index(st.g0)], o.order, mp);
    const Vec3T<D>& S = g.S[n][m.face_layout[n].index(fc[0], fc[1], fc[2])];
    for (int k = 0; k < K; ++k) {
      if (!dforce[k]) continue;
      Vec3& out = (*dforce[k])[static_cast<std::size_t>(idx)];
      for (int a = 0; a < 3; ++a) out[a] = ((p - pinf) * (st.at_max ? S[a] : -S[a])).d[k];
    }
  });
}

/// The face fluxes of block b summed into its cells (acc, interior cells, i fastest), as
/// EulerSystem::accumulate_fluxes sums them.
template <int K>
void dual_flux_sums(const EulerSystem& sys, int b, const DualGeometry<Dual<K>>& g,
                    const std::vector<Cons<Dual<K>>>& cells, std::vector<Dual<K>>& acc) {
  using D = Dual<K>;
  const FlowOptions& o = sys.options();
  const auto& m = sys.geometry()[b].metrics;
  const grid::CellLayout& lay = sys.state_field()[b].layout();
  acc.assign(kNumVars * sys.grid().blocks[b].cell_count(), D(0.0));
  detail::for_each_face(lay, [&](const detail::FaceVisit& v) {
    const Vec3T<D>& S = g.S[v.d][v.face];
    const FaceGeomT<D> f{{S[0], S[1], S[2]}, g.q[v.d][v.face]};
    const Cons<D>* c = cells.data() + static_cast<std::ptrdiff_t>(v.right);
    const std::ptrdiff_t s = v.stride;
    const FaceKind kind = sys.face_kind(b, v.d, v.face);
    const Cons<D> F = o.order == 1 ? face_flux(c[-2 * s], c[-s], c[0], c[s], f, o, kind)
                                   : face_flux_prim(c[-2 * s], c[-s], c[0], c[s], f, o, kind);
    detail::scatter_to_cells(v, lay.n, [&](const grid::Ijk& cell, double sign) {
      D* row = acc.data() + kNumVars * m.cell_index(cell[0], cell[1], cell[2]);
      for (int q = 0; q < kNumVars; ++q) row[q] += sign * F[q];
    });
  });
}

template <int K>
void grid_derivative(const EulerSystem& sys, const double* w, const BlockVectors& velocity,
                     const std::array<GridDirection, K>& dirs, const std::array<double*, K>& dr,
                     const std::array<std::vector<Vec3>*, K>& dforce) {
  using D = Dual<K>;
  const auto& grd = sys.grid();
  AEROHOPF_CHECK(velocity.empty() || velocity.size() == grd.blocks.size(),
                 "grid derivative: point velocities for {} blocks, the grid has {}", velocity.size(),
                 grd.blocks.size());
  for (const GridDirection& g : dirs)
    for (const BlockVectors* bv : {g.dx, g.dv})
      AEROHOPF_CHECK(bv == nullptr || bv->size() == grd.blocks.size(),
                     "grid derivative: a direction over {} blocks, the grid has {}", bv->size(), grd.blocks.size());
  sys.load_state(w);
  int n_wall = 0;
  detail::for_each_wall_face(sys, [&](int, int, const grid::Ijk&, const detail::WallStencil&) { ++n_wall; });
  for (int k = 0; k < K; ++k)
    if (dforce[k]) dforce[k]->assign(static_cast<std::size_t>(n_wall), Vec3::Zero());

  std::vector<Cons<D>> cells;
  std::vector<D> acc;
  for (int b = 0; b < static_cast<int>(grd.blocks.size()); ++b) {
    const grid::Block& blk = grd.blocks[b];
    const DualGeometry<D> g =
        dual_geometry<K>(blk, sys.geometry()[b].metrics, static_cast<std::size_t>(b), velocity, dirs);
    dual_cells<K>(sys, b, g, cells);
    wall_force_derivatives<K>(sys, b, g, cells, dforce);
    if (sys.options().order == 2)
      for (Cons<D>& c : cells)
        if (c[0].v != 0.0) c = to_primitive(c);  // edge and corner ghosts are never filled or used
    dual_flux_sums<K>(sys, b, g, cells, acc);
    // R = (sum of fluxes - w dV/dt) / V.
    const std::size_t off = sys.numbering().offset[b];
    for (std::size_t c = 0; c < blk.cell_count(); ++c)
      for (int v = 0; v < kNumVars; ++v) {
        const std::size_t i = kNumVars * (off + c) + v;
        const D r = (acc[kNumVars * c + v] - w[i] * g.rate[c]) / g.volume[c];
        for (int k = 0; k < K; ++k) dr[k][i] = r.d[k];
      }
  }
}

template void grid_derivative<1>(const EulerSystem&, const double*, const BlockVectors&,
                                 const std::array<GridDirection, 1>&, const std::array<double*, 1>&,
                                 const std::array<std::vector<Vec3>*, 1>&);
template void grid_derivative<2>(const EulerSystem&, const double*, const BlockVectors&,
                                 const std::array<GridDirection, 2>&, const std::array<double*, 2>&,
                                 const std::array<std::vector<Vec3>*, 2>&);

}  // namespace aerohopf::flow
