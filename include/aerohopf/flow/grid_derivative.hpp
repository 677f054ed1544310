#pragma once
// Exact derivatives of the flow residual and of the wall forces with respect to the grid, at a
// fixed flow state: what the structure's motion does to the flow (A_fs = dR_f/d(q, qdot) of the
// coupled system, and the force derivatives dQ/d(q, qdot)). Forward-mode dual numbers carry
// each direction through the face area vectors, the cell volumes, the swept-volume rates, the
// boundary normals and speeds of the ghost rules, the MUSCL reconstruction and the face fluxes,
// so the result is the derivative of the residual as computed, free of the round-off a finite
// difference of the residual leaves (about eps |R| / h).
#include <array>
#include <vector>

#include "aerohopf/flow/euler_system.hpp"

namespace aerohopf::flow {

using BlockVectors = std::vector<std::vector<Vec3>>;  ///< [block][point], i fastest

/// A direction of the grid's motion: a change of every point's position and of its velocity
/// (per block; nullptr: no change).
struct GridDirection {
  const BlockVectors* dx = nullptr;
  const BlockVectors* dv = nullptr;
};

/// For K = 1 or 2 directions at once: dr[k] = dR/dgrid . dirs[k] (sys.size() values) and, if
/// dforce[k] is not null, the derivative of every wall face's force (flow::wall_faces order,
/// resized). w is held fixed; the grid is sys's current one, moving with point velocities
/// `velocity` (per block, as given to sys.set_grid_motion; empty: at rest).
template <int K>
void grid_derivative(const EulerSystem& sys, const double* w, const BlockVectors& velocity,
                     const std::array<GridDirection, K>& dirs, const std::array<double*, K>& dr,
                     const std::array<std::vector<Vec3>*, K>& dforce);

}  // namespace aerohopf::flow
