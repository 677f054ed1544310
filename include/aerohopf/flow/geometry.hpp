#pragma once
// Geometry of the flow on a (possibly moving) grid: face area vectors, cell volumes, and the
// rate q_f = int xdot . dS at which each face sweeps volume. q_f is the exact derivative of
// the bilinear face's contribution to the enclosed volume, so dV/dt = sum of the cell's +-q_f
// holds identically: the semi-discrete geometric conservation law, with no time step in it.
#include <vector>

#include "aerohopf/grid/metrics.hpp"
#include "aerohopf/grid/multiblock.hpp"

namespace aerohopf::flow {

using grid::Vec3;

struct BlockGeometry {
  grid::BlockMetrics metrics;
  std::array<std::vector<double>, 3> face_sweep;  ///< q_f, same layout as metrics.face_area
  std::vector<double> volume_rate;                ///< dV/dt per interior cell = sum of +-q_f
};

/// Swept-volume rate of the bilinear d-face at point p whose vertices move with velocities v:
/// int_0^1 int_0^1 xdot(u,v) . (x_u x x_v) du dv, exact for the bilinear patch.
double face_sweep_rate(const grid::Block& b, const std::vector<Vec3>& point_velocity, int d, const grid::Ijk& p);

/// Geometry of one block; `point_velocity` (empty: fixed grid) holds dx/dt at every point.
BlockGeometry compute_geometry(const grid::Block& b, const std::vector<Vec3>& point_velocity = {});
/// The same into existing storage (no allocation when g already has this block's sizes).
void compute_geometry(const grid::Block& b, const std::vector<Vec3>& point_velocity, BlockGeometry& g);

}  // namespace aerohopf::flow
