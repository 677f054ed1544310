#pragma once
// Plate finite-element model of a trapezoidal wing's mid-plane, used to generate mode shapes:
// MITC4 (Bathe-Dvorkin) Mindlin quadrilaterals on a structured mesh of constant chord and span
// fractions, variable thickness t = 2 z_t(x/c) c(y), orthotropic material with its grain along
// a given direction, root clamped over a chord-fraction range; lowest modes by Spectra.
#include "aerohopf/grid/section.hpp"
#include "aerohopf/structure/modal_model.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <limits>
#include <string>
#include <vector>

namespace aerohopf::structure {

/// Straight-tapered swept planform: x_le(y) = x_qc(y) - c(y)/4 with x_qc(y) = c_r/4 + y tan(L),
/// c(y) = c_r + (c_t - c_r) y / s. Defaults: AGARD 445.6 with the structural root chord 21.96 in.
struct Planform {
  double root_chord_m = 21.96 * 0.0254;
  double tip_chord_m = 0.3682;
  double semispan_m = 0.762;
  double quarter_chord_sweep_deg = 45.0;

  double chord(double y) const;
  double leading_edge_x(double y) const;
  /// Angle of the quarter-chord line from the x axis (radians); pi/2 for an unswept wing.
  double quarter_chord_angle() const;
};

/// Orthotropic plate material in its own axes (1 = grain). SI units. Defaults: mahogany as
/// published for the AGARD 445.6 weakened model (METHOD.md section 5) except G12, which is
/// calibrated to Yates' torsion frequencies; G13 = G23 = the published G12.
struct OrthotropicMaterial {
  double e1_pa = 3.151e9;
  double e2_pa = 0.4162e9;
  double g12_pa = 0.3777e9;  ///< 0.86 x published 0.4392 GPa: examples/agard445/structure_calibration.md
  double nu12 = 0.31;
  double g13_pa = 0.4392e9;
  double g23_pa = 0.4392e9;
  double density_kg_m3 = 381.98;

  /// Isotropic material (E, nu, rho): E1 = E2 = E, G = E / (2 (1 + nu)).
  static OrthotropicMaterial isotropic(double e_pa, double nu, double density_kg_m3);
};

struct PlateFeSpec {
  Planform planform;
  OrthotropicMaterial material;
  std::string section = "naca65a004";
  /// Thickness floor: the section closes to zero thickness at the LE and TE, and a zero-thickness
  /// plate has neither stiffness nor mass there.
  double min_thickness_m = 0.5e-3;
  double uniform_thickness_m = 0.0;  ///< > 0: constant thickness instead of the section
  /// Grain angle from the x axis (radians); NaN: along the quarter-chord line.
  double grain_angle_rad = std::numeric_limits<double>::quiet_NaN();
  int n_chord = 30;  ///< elements chordwise (uniform in x/c; a multiple of 5 puts nodes on x/c = 0.2, 0.8)
  int n_span = 40;   ///< elements spanwise (uniform in y/s)
  /// Root nodes with clamp_begin <= x/c <= clamp_end are clamped (w and both rotations).
  double clamp_begin = 0.2;
  double clamp_end = 0.8;
  double shear_correction = 5.0 / 6.0;
};

/// Lowest modes of the plate: omega_k^2 and M-orthonormal vectors (phi^T M phi = 1) over the
/// free dofs, plus the ModeSet at the mesh nodes (z displacement only; rotations dropped).
struct PlateModes {
  Eigen::VectorXd omega2;   ///< rad^2/s^2, ascending
  Eigen::MatrixXd vectors;  ///< free dofs x modes
  ModeSet modes;
};

class PlateFeModel {
 public:
  /// Builds the mesh and assembles K and M over the free dofs (w, beta_x, beta_y per node;
  /// u = z beta_x, v = z beta_y).
  explicit PlateFeModel(const PlateFeSpec& spec);

  /// Solves K phi = omega^2 M phi for the n lowest modes by Spectra shift-invert (sigma = 0,
  /// sparse LU of K); throws aerohopf::Error if it does not converge.
  PlateModes solve(int n_modes) const;

  const Eigen::SparseMatrix<double>& stiffness() const { return k_; }
  const Eigen::SparseMatrix<double>& mass() const { return m_; }
  const PlateFeSpec& spec() const { return spec_; }
  int num_nodes() const { return static_cast<int>(xy_.size()); }
  int num_free_dofs() const { return static_cast<int>(k_.rows()); }
  /// Node positions (metres, z = 0); node (i, j) at index i + (n_chord + 1) j.
  std::vector<Eigen::Vector3d> node_points() const;
  /// Free-dof index of (node, dof) with dof 0 = w, 1 = beta_x, 2 = beta_y, or -1 if clamped.
  int free_index(int node, int dof) const {
    return free_[3 * static_cast<std::size_t>(node) + static_cast<std::size_t>(dof)];
  }
  /// Total mass: integral of rho t dA (kg).
  double total_mass_kg() const { return total_mass_; }
  /// Plate thickness at chord fraction xc and span station y (metres), floor included.
  double thickness(double xc, double y) const;

 private:
  void build_mesh();
  void assemble();
  PlateFeSpec spec_;
  grid::AerofoilSection section_;
  std::vector<Eigen::Vector2d> xy_;
  std::vector<double> xc_;
  std::vector<int> free_;
  Eigen::SparseMatrix<double> k_, m_;
  double total_mass_ = 0.0;
  double grain_ = 0.0;
};

}  // namespace aerohopf::structure
