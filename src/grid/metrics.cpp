#include "aerohopf/grid/metrics.hpp"

namespace aerohopf::grid {

namespace {

Ijk unit(int d) {
  Ijk e{0, 0, 0};
  e[d] = 1;
  return e;
}

/// Vertices of the d-face at p, counter-clockwise seen from the +d side.
std::array<Ijk, 4> face_vertices(int d, const Ijk& p) {
  const Ijk e1 = unit((d + 1) % 3), e2 = unit((d + 2) % 3);
  return {p, p + e1, p + e1 + e2, p + e2};
}

}  // namespace

Vec3 face_area_vector(const Block& b, int d, const Ijk& p) {
  const auto v = face_vertices(d, p);
  return 0.5 * (b.x(v[2]) - b.x(v[0])).cross(b.x(v[3]) - b.x(v[1]));
}

double cell_volume(const Block& b, const Ijk& c) {
  const Vec3& ref = b.x(c);
  double v3 = 0.0;
  for (int d = 0; d < 3; ++d) {
    for (int side = 0; side < 2; ++side) {
      Ijk p = c;
      p[d] += side;
      const auto vs = face_vertices(d, p);
      const Vec3 xf = 0.25 * (b.x(vs[0]) + b.x(vs[1]) + b.x(vs[2]) + b.x(vs[3])) - ref;
      const double flux = xf.dot(face_area_vector(b, d, p));
      v3 += side == 1 ? flux : -flux;
    }
  }
  return v3 / 3.0;
}

BlockMetrics compute_metrics(const Block& b) {
  BlockMetrics m;
  compute_metrics(b, m);
  return m;
}

void compute_metrics(const Block& b, BlockMetrics& m) {
  // Flat-array version of face_area_vector() and cell_volume() (same formulas, same order of
  // operations up to the reuse of each face's area): this runs at every structural state of a
  // moving-grid solve.
  m.n_cells = b.n_cells();
  const Ijk np = b.n_points();
  const std::ptrdiff_t stride[3] = {1, np[0], static_cast<std::ptrdiff_t>(np[0]) * np[1]};
  const Vec3* x = b.points().data();
  for (int d = 0; d < 3; ++d) {
    m.face_layout[d].n = m.n_cells;
    m.face_layout[d].n[d] += 1;
    auto& fa = m.face_area[d];
    fa.resize(m.face_layout[d].size());
    const Ijk& n = m.face_layout[d].n;
    const std::ptrdiff_t o1 = stride[(d + 1) % 3], o3 = stride[(d + 2) % 3], o2 = o1 + o3;
    std::size_t f = 0;
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j) {
        const Vec3* row = x + stride[1] * j + stride[2] * k;
        for (int i = 0; i < n[0]; ++i, ++f) {
          const Vec3* v = row + i;
          fa[f] = 0.5 * (v[o2] - v[0]).cross(v[o3] - v[o1]);
        }
      }
  }
  const std::size_t nc = b.cell_count();
  m.volume.resize(nc);
  m.centroid.resize(nc);
  for (int k = 0; k < m.n_cells[2]; ++k)
    for (int j = 0; j < m.n_cells[1]; ++j)
      for (int i = 0; i < m.n_cells[0]; ++i) {
        const std::size_t c = m.cell_index(i, j, k);
        const Vec3* v = x + i + stride[1] * j + stride[2] * k;
        // V = 1/3 sum_f +-(x_f - x_ref) . S_f, x_f the face's vertex mean, x_ref = v[0].
        double v3 = 0.0;
        for (int d = 0; d < 3; ++d) {
          const std::ptrdiff_t o1 = stride[(d + 1) % 3], o3 = stride[(d + 2) % 3], o2 = o1 + o3;
          for (int side = 0; side < 2; ++side) {
            const Vec3* p = v + side * stride[d];
            const Vec3 xf = 0.25 * (p[0] + p[o1] + p[o2] + p[o3]) - v[0];
            Ijk fi{i, j, k};
            fi[d] += side;
            const double flux = xf.dot(m.face_area[d][m.face_layout[d].index(fi[0], fi[1], fi[2])]);
            v3 += side == 1 ? flux : -flux;
          }
        }
        m.volume[c] = v3 / 3.0;
        const std::ptrdiff_t sj = stride[1], sk = stride[2];
        m.centroid[c] = 0.125 * (v[0] + v[1] + v[sj] + v[sj + 1] + v[sk] + v[sk + 1] + v[sk + sj] + v[sk + sj + 1]);
      }
}

}  // namespace aerohopf::grid
