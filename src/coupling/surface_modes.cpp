// Surface mode fields: CVT-mapped wing modes with the beyond-tip sheet extension, and rigid
// pitch-plunge section modes.
#include "aerohopf/coupling/surface_modes.hpp"

#include <algorithm>

#include "aerohopf/core/error.hpp"
#include "aerohopf/coupling/cvt.hpp"

namespace aerohopf::coupling {

structure::ModeSet to_grid_units(structure::ModeSet modes, double L_m) {
  AEROHOPF_CHECK(L_m > 0.0, "the grid unit must be positive, got {} m", L_m);
  for (auto& p : modes.points) p /= L_m;
  for (auto& s : modes.shapes)
    for (auto& v : s) v /= L_m;
  return modes;
}

SurfaceModes wing_surface_modes(const structure::ModeSet& nd_modes, double y_tip, double y_far) {
  AEROHOPF_CHECK(nd_modes.structured(), "wing surface modes need modes on a structured structural grid");
  AEROHOPF_CHECK(y_far > y_tip, "wing surface modes: the span far field y = {} must lie beyond the tip y = {}", y_far,
                 y_tip);
  return [modes = nd_modes, y_tip, y_far](const std::vector<Vec3>& pts) {
    std::vector<Vec3> projected(pts);
    std::vector<double> fade(pts.size(), 1.0);
    for (std::size_t p = 0; p < pts.size(); ++p) {
      if (pts[p].y() <= y_tip) continue;
      projected[p].y() = y_tip;
      fade[p] = tfi_blend(std::min(1.0, (pts[p].y() - y_tip) / (y_far - y_tip)));
    }
    const CvtTransfer cvt(modes.points, CvtTransfer::triangulate_grid(modes.grid_ni, modes.grid_nj), projected);
    std::vector<std::vector<Vec3>> out;
    for (const auto& shape : modes.shapes) {
      std::vector<Vec3> d = cvt.displacements(shape);
      for (std::size_t p = 0; p < d.size(); ++p) d[p] *= fade[p];
      out.push_back(std::move(d));
    }
    return out;
  };
}

SurfaceModes pitch_plunge_surface_modes(double semichord, double x_elastic_axis) {
  AEROHOPF_CHECK(semichord > 0.0, "pitch-plunge: the semichord must be positive, got {}", semichord);
  return [semichord, x_elastic_axis](const std::vector<Vec3>& pts) {
    std::vector<std::vector<Vec3>> out(2, std::vector<Vec3>(pts.size()));
    for (std::size_t p = 0; p < pts.size(); ++p) {
      out[0][p] = Vec3(0.0, 0.0, -semichord);
      out[1][p] = Vec3(pts[p].z(), 0.0, -(pts[p].x() - x_elastic_axis));
    }
    return out;
  };
}

}  // namespace aerohopf::coupling
