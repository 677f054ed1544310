#pragma once
// Generalized aerodynamic forces of the modal structure from the wall face forces, by virtual
// work: Q_m = sum over wall faces of f_face . g_m,face, with g_m,face the mean displacement of
// mode m at the face's four corners (each face force shared equally by its corners), which is
// Q = Phi^T S^T f_a with the CVT's S. The face forces use the current (deformed) area vectors,
// so the rotation of the wall normals with q is included.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "aerohopf/coupling/mesh_motion.hpp"
#include "aerohopf/flow/forces.hpp"

namespace aerohopf::coupling {

class GeneralizedForces {
 public:
  /// Weights g_m = scale * (corner mean of motion.mode_field(m)) on the wall faces of `sys`.
  /// scale turns virtual work into the structural model's force units (1 for normal modes).
  GeneralizedForces(const flow::EulerSystem& sys, const MeshMotion& motion, double scale = 1.0);

  int n_modes() const { return static_cast<int>(weights_.size()); }
  int n_faces() const { return weights_.empty() ? 0 : static_cast<int>(weights_[0].size()); }
  const std::vector<Vec3>& weights(int m) const { return weights_[m]; }

  /// Q from wall faces in flow::wall_faces() order.
  Eigen::VectorXd evaluate(const std::vector<flow::WallFace>& faces) const;
  /// Q from the face force vectors alone (wall_faces() order): the map is linear, so this also
  /// takes force derivatives (flow::grid_derivative) to dQ.
  Eigen::VectorXd evaluate(const std::vector<Vec3>& face_forces) const;
  /// dQ / dw_f at w (w_f only; the grid as currently set in sys): n_modes x (5 n_cells).
  Eigen::SparseMatrix<double, Eigen::RowMajor> flow_jacobian(const flow::EulerSystem& sys, const double* w) const;

 private:
  std::vector<std::vector<Vec3>> weights_;  ///< [mode][wall face]
  std::vector<double> sign_;                ///< +1 where the face area points into the body
  std::vector<int> block_, dir_;
  std::vector<grid::Ijk> face_;
};

}  // namespace aerohopf::coupling
