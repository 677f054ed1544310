#pragma once
// The coupled CFD-structure system dw/dt = R(w, mu) of METHOD.md section 1, w = [w_f, q, qdot]:
// the Euler residual on the grid moved by the modal coordinates (MeshMotion), the generalized
// forces by virtual work (GeneralizedForces) and the structural model. Also every Jacobian
// block the Hopf solver needs (Eq. 21-23): A_ff, A_fs, A_sf, A_ss and dR/dmu.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "aerohopf/coupling/generalized_forces.hpp"
#include "aerohopf/coupling/mesh_motion.hpp"
#include "aerohopf/flow/euler_system.hpp"
#include "aerohopf/flow/jacobian.hpp"
#include "aerohopf/structure/structural_model.hpp"
#include "aerohopf/sundials/nvector.hpp"

namespace aerohopf::coupling {

class AeroelasticSystem {
 public:
  AeroelasticSystem(flow::EulerSystem flow, MeshMotion motion, GeneralizedForces forces,
                    structure::StructuralModel model);

  /// 5 n_cells + 2 n_modes: [w_f, q, qdot].
  std::size_t size() const { return n_flow() + 2 * static_cast<std::size_t>(n_modes()); }
  std::size_t n_flow() const { return flow_.size(); }
  int n_modes() const { return model_.size(); }
  const flow::EulerSystem& flow() const { return flow_; }
  const MeshMotion& motion() const { return motion_; }
  const structure::StructuralModel& model() const { return model_; }

  /// A state at rest: the free stream (or `w_f` if given) with q = qdot = 0.
  std::vector<double> rest_state(const std::vector<double>* w_f = nullptr) const;

  /// f = R(w, mu) = [R_f(w_f; x(q), xdot(qdot)) ; qdot ; M^{-1} (mu Q(w) - C qdot - K q)].
  void rhs(const double* w, double mu, double* f) const;
  /// The same on separate flow and structure arrays (w_f: n_flow(), s = [q, qdot]: 2n).
  void rhs_parts(const double* w_f, const double* s, double mu, double* f_f, double* f_s) const;
  /// The same on N_Vectors: a ManyVector [flow, structure] (see state_vector) or a serial
  /// vector of size(); f of the same kind. For SUNDIALS right-hand-side callbacks.
  void rhs(N_Vector w, double mu, N_Vector f) const;
  /// A ManyVector [w_f, (q, qdot)] over the contiguous state array w (size()).
  sundials::ManyVectorView state_vector(sundials::Context& ctx, double* w) const;
  /// The generalized forces Q(w) (moves the grid to w's q, qdot).
  Eigen::VectorXd generalized_forces(const double* w) const;
  /// Moves the flow grid to q = s[0..n), qdot = s[n..2n) unless it is there already.
  void set_structure_state(const double* s) const;

  /// y = A x, A = dR/dw, by the central difference (R(w + h x) - R(w - h x)) / 2h with
  /// h = 1e-7 (1 + rms w) / rms x over the whole coupled state (METHOD.md Eq. 22).
  void jacobian_times(const double* w, double mu, const double* x, double* y) const;
  /// dR/dmu = [0 ; 0 ; M^{-1} Q(w)].
  std::vector<double> mu_derivative(const double* w) const;

  /// A_ff = dR_f/dw_f of the given order (1: analytic first order, 2: exact second order) on
  /// the grid at w's q, qdot; A must have a pattern from flow::jacobian_pattern(order' >= order).
  void flow_jacobian(const double* w, int order, flow::BlockMatrix& A) const;
  /// The same in float (for preconditioners: half the memory).
  void flow_jacobian(const double* w, int order, flow::FloatBlockMatrix& A) const;
  /// y1 = A_ff x1 (and y2 = A_ff x2 if x2 is not null) for flow vectors, exact and storage-free
  /// (flow::jacobian_product), on the grid at w's q, qdot.
  void flow_jacobian_product(const double* w, int order, const double* x1, const double* x2, double* y1,
                             double* y2) const;
  /// A_fs = dR_f/d(q, qdot), n_flow x 2n, w_f held fixed: exact (flow::grid_derivative along
  /// the mode fields G_m, as positions for q and as velocities for qdot).
  Eigen::MatrixXd flow_structure_block(const double* w) const;
  /// A_fs and dQ/d(q, qdot) (either may be null) from the same passes: about 2.5 residual
  /// evaluations per pair of columns.
  void structure_derivatives(const double* w, Eigen::MatrixXd* Afs, Eigen::MatrixXd* dQds) const;
  /// A_fs x_k added to y_k (flow rows) and dQ_k = dQ/d(q, qdot) x_k, for two structural
  /// directions x_1, x_2 (2n values each), without forming A_fs: one grid-derivative pass along
  /// the combined mode fields (what a product at a state seen once needs).
  void add_structure_product(const double* w, const double* x1, const double* x2, double* y1, double* y2,
                             Eigen::VectorXd& dQ1, Eigen::VectorXd& dQ2) const;
  /// A_sf = dR_s/dw_f, 2n x n_flow: rows n..2n are mu M^{-1} dQ/dw_f (analytic wall-pressure
  /// gradients through the virtual-work weights); rows 0..n are zero.
  Eigen::SparseMatrix<double, Eigen::RowMajor> structure_flow_block(const double* w, double mu) const;
  /// A_ss = dR_s/d(q, qdot), 2n x 2n: [[0, I], [M^{-1}(-K + mu dQ/dq), M^{-1}(-C + mu dQ/dqdot)]],
  /// the force derivatives (normal rotation, wall speed) exact at fixed w_f.
  Eigen::MatrixXd structure_block(const double* w, double mu) const;

  /// dQ/dw_f (n x n_flow, analytic) and dQ/d(q, qdot) (n x 2n, exact, at fixed w_f): the force
  /// derivatives the two structural blocks are made of.
  Eigen::SparseMatrix<double, Eigen::RowMajor> force_flow_jacobian(const double* w) const;
  Eigen::MatrixXd force_structure_jacobian(const double* w) const;

 private:
  mutable flow::EulerSystem flow_;
  MeshMotion motion_;
  GeneralizedForces forces_;
  structure::StructuralModel model_;
  mutable std::vector<double> grid_state_;  ///< (q, qdot) the flow grid is at
  mutable BlockPoints x_, v_;
  mutable std::vector<double> scratch_;
};

}  // namespace aerohopf::coupling
