#pragma once
// Modal motion of a multiblock grid (METHOD.md section 1, Eq. 12). Every block's j = 0 face is a
// surface (the wall, or the sheet beyond a wing tip) whose displacement per unit modal
// coordinate is given; transfinite interpolation blends it into the block,
//   dx_ijk = psi(s_ijk) dx_ik,   psi(s) = 1 - 3 s^2 + 2 s^3,
// with s the normalised arc length along the reference j line (1 at the surface, 0 at the
// opposite face). The motion is linear in q: x(q) = x0 + sum_m q_m G_m and xdot = sum_m qdot_m G_m,
// so grid speeds are analytic and the flow's swept-volume rates keep the GCL exactly.
#include <functional>
#include <vector>

#include "aerohopf/grid/multiblock.hpp"

namespace aerohopf::coupling {

using grid::Vec3;
using BlockPoints = std::vector<std::vector<Vec3>>;  ///< [block][point], i fastest

/// Displacements per unit q of every mode at a batch of surface points: result[mode][point].
using SurfaceModes = std::function<std::vector<std::vector<Vec3>>(const std::vector<Vec3>& points)>;

class MeshMotion {
 public:
  /// Builds the mode fields G_m of `reference` from the surface displacements. Points on a
  /// symmetry patch keep only the in-plane part of their displacement, so they stay on the plane.
  MeshMotion(const grid::MultiBlockGrid& reference, int n_modes, const SurfaceModes& surface);

  int n_modes() const { return static_cast<int>(fields_.size()); }
  /// G_m: displacement of every grid point per unit q_m (grid units).
  const BlockPoints& mode_field(int m) const { return fields_[m]; }
  const grid::MultiBlockGrid& reference() const { return ref_; }

  /// x = x0 + sum_m q_m G_m into `x` (resized as needed).
  void positions(const double* q, BlockPoints& x) const;
  /// xdot = sum_m qdot_m G_m.
  void velocities(const double* qdot, BlockPoints& v) const;

  /// Smallest cell volume of the grid at q, and where (block, cell index in that block).
  struct VolumeCheck {
    double min_volume = 0.0;
    int block = 0;
    grid::Ijk cell{};
  };
  VolumeCheck smallest_volume(const double* q) const;
  /// Throws aerohopf::Error naming the block, cell and modal amplitudes if a cell volume at q is
  /// not positive (the deflection is too large for this grid).
  void check_deflection(const double* q) const;

  /// Largest displacement magnitude of mode m over the surface (grid units per unit q).
  double max_surface_displacement(int m) const { return max_surface_[m]; }

 private:
  grid::MultiBlockGrid ref_;
  std::vector<BlockPoints> fields_;  ///< [mode][block][point]
  std::vector<double> max_surface_;
};

/// psi(s) = 1 - 3 s^2 + 2 s^3: 1 with zero slope at the surface (near-wall cells move almost
/// rigidly), 0 with zero slope at the opposite face.
inline double tfi_blend(double s) { return 1.0 - s * s * (3.0 - 2.0 * s); }

}  // namespace aerohopf::coupling
