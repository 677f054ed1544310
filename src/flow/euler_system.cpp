#include "aerohopf/flow/euler_system.hpp"

#include <cmath>

#include "aerohopf/core/error.hpp"
#include "aerohopf/flow/face_flux.hpp"
#include "aerohopf/grid/face_cells.hpp"
#include "face_loop.hpp"

namespace aerohopf::flow {

namespace {

inline Cons<double> load(const double* p) { return {p[0], p[1], p[2], p[3], p[4]}; }

}  // namespace

EulerSystem::EulerSystem(grid::MultiBlockGrid grid, const FlowOptions& options)
    : grid_(std::move(grid)), opts_(options), Uinf_(flow::free_stream(options)), numbering_(grid_) {
  U_ = grid::make_grid_field(grid_, kNumVars);
  P_ = grid::make_grid_field(grid_, kNumVars);
  acc_.assign(size(), 0.0);
  rebuild_geometry(nullptr);
}

void EulerSystem::set_options(const FlowOptions& o) {
  opts_ = o;
  Uinf_ = flow::free_stream(o);
}

void EulerSystem::rebuild_geometry(const std::vector<std::vector<Vec3>>* velocities) {
  // The first call builds everything; later calls (a moving grid) update in place.
  const bool first = geom_.empty();
  geom_.resize(grid_.blocks.size());
  static const std::vector<Vec3> at_rest;
  for (std::size_t b = 0; b < grid_.blocks.size(); ++b)
    compute_geometry(grid_.blocks[b], velocities ? (*velocities)[b] : at_rest, geom_[b]);
  if (first) {
    rules_ = build_ghost_rules(grid_, geom_, numbering_);
    face_kind_.assign(grid_.blocks.size(), {});
    for (std::size_t b = 0; b < grid_.blocks.size(); ++b) {
      for (int d = 0; d < 3; ++d) face_kind_[b][d].assign(geom_[b].metrics.face_layout[d].size(), FaceKind::Riemann);
      for (const auto& p : grid_.blocks[b].patches()) {
        if (p.type != grid::BcType::Wall && p.type != grid::BcType::Symmetry) continue;
        const int d = p.range.normal_dir();
        const FaceKind kind = p.range.begin[d] != 0 ? FaceKind::WallRight : FaceKind::WallLeft;
        grid::for_each_face_cell(p.range, [&](const grid::Ijk& fc) {
          face_kind_[b][d][geom_[b].metrics.face_layout[d].index(fc[0], fc[1], fc[2])] = kind;
        });
      }
    }
  } else {
    update_ghost_geometry(rules_, geom_);
  }
  volume_.resize(n_cells());
  volume_rate_.resize(n_cells());
  for (std::size_t b = 0; b < grid_.blocks.size(); ++b)
    for (std::size_t c = 0; c < geom_[b].metrics.volume.size(); ++c) {
      volume_[numbering_.offset[b] + c] = geom_[b].metrics.volume[c];
      volume_rate_[numbering_.offset[b] + c] = geom_[b].volume_rate[c];
    }
}

void EulerSystem::set_grid_motion(const std::vector<std::vector<Vec3>>* points,
                                  const std::vector<std::vector<Vec3>>* velocities) {
  if (points != nullptr)
    for (std::size_t b = 0; b < grid_.blocks.size(); ++b) {
      AEROHOPF_CHECK((*points)[b].size() == grid_.blocks[b].points().size(),
                     "grid motion: {} points for block {} of {} points", (*points)[b].size(), b + 1,
                     grid_.blocks[b].points().size());
      std::copy((*points)[b].begin(), (*points)[b].end(), grid_.blocks[b].points().begin());
    }
  rebuild_geometry(velocities);
}

void EulerSystem::set_free_stream(double* w) const {
  for (std::size_t c = 0; c < n_cells(); ++c)
    for (int v = 0; v < kNumVars; ++v) w[kNumVars * c + v] = Uinf_[v];
}

std::pair<int, grid::Ijk> EulerSystem::locate(std::size_t cell) const {
  int b = static_cast<int>(grid_.blocks.size()) - 1;
  while (b > 0 && numbering_.offset[b] > cell) --b;
  const grid::Ijk nc = grid_.blocks[b].n_cells();
  std::size_t r = cell - numbering_.offset[b];
  const int i = static_cast<int>(r % nc[0]);
  r /= nc[0];
  return {b, {i, static_cast<int>(r % nc[1]), static_cast<int>(r / nc[1])}};
}

std::string EulerSystem::cell_name(std::size_t cell) const {
  const auto [b, ijk] = locate(cell);
  return fmt::format("block {} '{}' cell (i, j, k) = {}", b + 1, grid_.blocks[b].name(), grid::to_string(ijk));
}

void EulerSystem::check_physical(const double* w) const {
  for (std::size_t c = 0; c < n_cells(); ++c) {
    const Cons<double> U = load(w + kNumVars * c);
    const double p = pressure(U);
    if (!(U[0] > 0.0) || !(p > 0.0) || !std::isfinite(U[4]))
      fail("non-physical flow state in {}: density {:.4g}, pressure {:.4g}", cell_name(c), U[0], p);
  }
}

void EulerSystem::load_state(const double* w) const {
  for (std::size_t b = 0; b < grid_.blocks.size(); ++b) {
    const grid::Ijk nc = grid_.blocks[b].n_cells();
    const double* src = w + kNumVars * numbering_.offset[b];
    for (int k = 0; k < nc[2]; ++k)
      for (int j = 0; j < nc[1]; ++j) {
        double* dst = U_[b].at(0, j, k);
        std::copy(src, src + kNumVars * nc[0], dst);
        src += kNumVars * nc[0];
      }
  }
  for (std::size_t b = 0; b < grid_.blocks.size(); ++b) {
    double* dst = U_[b].data().data();
    for (const GhostRule& r : rules_[b]) {
      const Cons<double> g = ghost_state(r, load(U_[r.src_block].data().data() + kNumVars * r.src), Uinf_);
      std::copy(g.begin(), g.end(), dst + kNumVars * r.dst);
    }
  }
  if (opts_.order == 2)
    for (std::size_t b = 0; b < grid_.blocks.size(); ++b) {
      const auto& u = U_[b].data();
      auto& p = P_[b].data();
      for (std::size_t c = 0; c + kNumVars <= u.size(); c += kNumVars) {
        if (u[c] == 0.0) continue;  // edge and corner ghosts are never filled or used
        const Cons<double> P = to_primitive(load(u.data() + c));
        std::copy(P.begin(), P.end(), p.data() + c);
      }
    }
}

void EulerSystem::accumulate_fluxes(int b, std::vector<double>& acc) const {
  const grid::Ijk nc = grid_.blocks[b].n_cells();
  const auto& m = geom_[b].metrics;
  const double* U = U_[b].data().data();
  const double* P = P_[b].data().data();
  double* out = acc.data() + kNumVars * numbering_.offset[b];
  detail::for_each_face(U_[b].layout(), [&](const detail::FaceVisit& v) {
    const Vec3& S = m.face_area[v.d][v.face];
    const FaceGeom f{{S[0], S[1], S[2]}, geom_[b].face_sweep[v.d][v.face]};
    const std::ptrdiff_t r1 = static_cast<std::ptrdiff_t>(kNumVars * v.right), s = v.stride * kNumVars;
    const FaceKind kind = face_kind_[b][v.d][v.face];
    const Cons<double> F =
        opts_.order == 1
            ? face_flux(load(U + r1 - 2 * s), load(U + r1 - s), load(U + r1), load(U + r1 + s), f, opts_, kind)
            : face_flux_prim(load(P + r1 - 2 * s), load(P + r1 - s), load(P + r1), load(P + r1 + s), f, opts_, kind);
    detail::scatter_to_cells(v, nc, [&](const grid::Ijk& c, double sign) {
      double* o = out + kNumVars * m.cell_index(c[0], c[1], c[2]);
      for (int q = 0; q < kNumVars; ++q) o[q] += sign * F[q];  // sign * F is exact: -F or F
    });
  });
}

void EulerSystem::residual(const double* w, double* r) const {
  load_state(w);
  std::fill(acc_.begin(), acc_.end(), 0.0);
  for (int b = 0; b < static_cast<int>(grid_.blocks.size()); ++b) accumulate_fluxes(b, acc_);
  for (std::size_t c = 0; c < n_cells(); ++c) {
    const double inv = 1.0 / volume_[c];
    for (int v = 0; v < kNumVars; ++v)
      r[kNumVars * c + v] = (acc_[kNumVars * c + v] - w[kNumVars * c + v] * volume_rate_[c]) * inv;
  }
}

}  // namespace aerohopf::flow
