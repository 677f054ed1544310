// MITC4 plate elements (Bathe & Dvorkin 1985) on a structured mesh of the wing planform, sparse
// K and M over the free dofs, and the lowest modes by Spectra's shift-invert generalized solver.
// Bending, shear and mass are integrated with 3 x 3 Gauss points because t^3 varies steeply
// near the leading edge; the assumed transverse shear strains keep the element free of locking.
#include "aerohopf/structure/plate_fe.hpp"

#include "aerohopf/core/constants.hpp"
#include "aerohopf/core/error.hpp"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace aerohopf::structure {

namespace {

using Mat12 = Eigen::Matrix<double, 12, 12>;
using Row12 = Eigen::Matrix<double, 1, 12>;
constexpr std::array<double, 4> node_r{-1.0, 1.0, 1.0, -1.0};
constexpr std::array<double, 4> node_s{-1.0, -1.0, 1.0, 1.0};

struct Shape {
  std::array<double, 4> n, dr, ds;
};

Shape shape(double r, double s) {
  Shape f;
  for (std::size_t a = 0; a < 4; ++a) {
    f.n[a] = 0.25 * (1.0 + r * node_r[a]) * (1.0 + s * node_s[a]);
    f.dr[a] = 0.25 * node_r[a] * (1.0 + s * node_s[a]);
    f.ds[a] = 0.25 * node_s[a] * (1.0 + r * node_r[a]);
  }
  return f;
}

/// J = [[x_r, y_r], [x_s, y_s]] of the bilinear map at (r, s).
Eigen::Matrix2d jacobian(const Shape& f, const std::array<Eigen::Vector2d, 4>& xy) {
  Eigen::Matrix2d j = Eigen::Matrix2d::Zero();
  for (std::size_t a = 0; a < 4; ++a) {
    j.row(0) += f.dr[a] * xy[a].transpose();
    j.row(1) += f.ds[a] * xy[a].transpose();
  }
  return j;
}

/// Covariant transverse shear gamma_r = w_r + beta . x_r (dir 0) or gamma_s (dir 1) at (r, s).
Row12 covariant_shear(double r, double s, int dir, const std::array<Eigen::Vector2d, 4>& xy) {
  const Shape f = shape(r, s);
  const Eigen::Matrix2d j = jacobian(f, xy);
  const std::array<double, 4>& dn = dir == 0 ? f.dr : f.ds;
  Row12 b = Row12::Zero();
  for (std::size_t a = 0; a < 4; ++a) {
    const Eigen::Index c = static_cast<Eigen::Index>(3 * a);
    b(c) = dn[a];
    b(c + 1) = f.n[a] * j(dir, 0);
    b(c + 2) = f.n[a] * j(dir, 1);
  }
  return b;
}

/// Plane-stress stiffness in global axes: Qbar = T^T Q T, eps_material = T eps_global
/// (engineering shear strain), grain at angle theta from x.
Eigen::Matrix3d rotated_plane_stress(const OrthotropicMaterial& m, double theta) {
  const double nu21 = m.nu12 * m.e2_pa / m.e1_pa;
  const double den = 1.0 - m.nu12 * nu21;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = m.e1_pa / den;
  q(1, 1) = m.e2_pa / den;
  q(0, 1) = q(1, 0) = m.nu12 * m.e2_pa / den;
  q(2, 2) = m.g12_pa;
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix3d t;
  t << c * c, s * s, c * s, s * s, c * c, -c * s, -2.0 * c * s, 2.0 * c * s, c * c - s * s;
  return t.transpose() * q * t;
}

/// Transverse shear moduli in global axes: R^T diag(G13, G23) R, gamma_material = R gamma_global.
Eigen::Matrix2d rotated_shear(const OrthotropicMaterial& m, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d r;
  r << c, s, -s, c;
  return r.transpose() * Eigen::Vector2d(m.g13_pa, m.g23_pa).asDiagonal() * r;
}

/// At a Gauss point with shape functions f and inverse Jacobian jinv: the curvatures' matrix bb
/// (from the rotations), the interpolation nn of (w, beta_x, beta_y), and the point's chord
/// fraction xc and span station y.
struct GaussPoint {
  Eigen::Matrix<double, 3, 12> bb = Eigen::Matrix<double, 3, 12>::Zero();
  Eigen::Matrix<double, 3, 12> nn = Eigen::Matrix<double, 3, 12>::Zero();
  double xc = 0.0, y = 0.0;
};

GaussPoint gauss_point(const Shape& f, const Eigen::Matrix2d& jinv, const std::array<double, 4>& xc,
                       const std::array<Eigen::Vector2d, 4>& xy) {
  GaussPoint g;
  for (std::size_t a = 0; a < 4; ++a) {
    const Eigen::Vector2d dxy = jinv * Eigen::Vector2d(f.dr[a], f.ds[a]);
    const Eigen::Index c = static_cast<Eigen::Index>(3 * a);
    g.bb(0, c + 1) = dxy(0);
    g.bb(1, c + 2) = dxy(1);
    g.bb(2, c + 1) = dxy(1);
    g.bb(2, c + 2) = dxy(0);
    for (Eigen::Index d = 0; d < 3; ++d) g.nn(d, c + d) = f.n[a];
    g.xc += f.n[a] * xc[a];
    g.y += f.n[a] * xy[a](1);
  }
  return g;
}

/// Adds an element's stiffness ke and mass me to the triplets kt, mt of the free dofs (w, beta_x,
/// beta_y of its 4 nodes; the clamped ones left out).
void scatter(const PlateFeModel& model, const std::array<int, 4>& nodes, const Mat12& ke, const Mat12& me,
             std::vector<Eigen::Triplet<double>>& kt, std::vector<Eigen::Triplet<double>>& mt) {
  for (std::size_t a = 0; a < 4; ++a)
    for (int da = 0; da < 3; ++da) {
      const int fa = model.free_index(nodes[a], da);
      if (fa < 0) continue;
      for (std::size_t b = 0; b < 4; ++b)
        for (int db = 0; db < 3; ++db) {
          const int fb = model.free_index(nodes[b], db);
          if (fb < 0) continue;
          const Eigen::Index ra = static_cast<Eigen::Index>(3 * a) + da, cb = static_cast<Eigen::Index>(3 * b) + db;
          kt.emplace_back(fa, fb, ke(ra, cb));
          mt.emplace_back(fa, fb, me(ra, cb));
        }
    }
}

}  // namespace

double Planform::chord(double y) const { return root_chord_m + (tip_chord_m - root_chord_m) * y / semispan_m; }

double Planform::leading_edge_x(double y) const {
  return 0.25 * root_chord_m + y * std::tan(quarter_chord_sweep_deg * kPi / 180.0) - 0.25 * chord(y);
}

double Planform::quarter_chord_angle() const { return 0.5 * kPi - quarter_chord_sweep_deg * kPi / 180.0; }

OrthotropicMaterial OrthotropicMaterial::isotropic(double e_pa, double nu, double density_kg_m3) {
  OrthotropicMaterial m;
  m.e1_pa = m.e2_pa = e_pa;
  m.nu12 = nu;
  m.g12_pa = m.g13_pa = m.g23_pa = e_pa / (2.0 * (1.0 + nu));
  m.density_kg_m3 = density_kg_m3;
  return m;
}

PlateFeModel::PlateFeModel(const PlateFeSpec& spec) : spec_(spec) {
  AEROHOPF_CHECK(spec.n_chord >= 1 && spec.n_span >= 1, "plate FE: mesh {} x {} needs at least 1 x 1 elements",
                 spec.n_chord, spec.n_span);
  const OrthotropicMaterial& m = spec.material;
  AEROHOPF_CHECK(m.e1_pa > 0 && m.e2_pa > 0 && m.g12_pa > 0 && m.g13_pa > 0 && m.g23_pa > 0 && m.density_kg_m3 > 0,
                 "plate FE: material moduli and density must be positive");
  AEROHOPF_CHECK(m.nu12 * m.nu12 * m.e2_pa / m.e1_pa < 1.0, "plate FE: nu12 = {} makes the material indefinite",
                 m.nu12);
  AEROHOPF_CHECK(spec.min_thickness_m > 0 || spec.uniform_thickness_m > 0,
                 "plate FE: min_thickness_m must be positive (the section closes at the LE and TE)");
  AEROHOPF_CHECK(spec.planform.root_chord_m > 0 && spec.planform.tip_chord_m > 0 && spec.planform.semispan_m > 0,
                 "plate FE: chords and semispan must be positive");
  if (spec.uniform_thickness_m <= 0) section_ = grid::AerofoilSection::by_name(spec.section);
  grain_ = std::isnan(spec.grain_angle_rad) ? spec.planform.quarter_chord_angle() : spec.grain_angle_rad;
  build_mesh();
  assemble();
}

double PlateFeModel::thickness(double xc, double y) const {
  if (spec_.uniform_thickness_m > 0) return spec_.uniform_thickness_m;
  const double t = 2.0 * section_.half_thickness(std::clamp(xc, 0.0, 1.0)) * spec_.planform.chord(y);
  return std::max(t, spec_.min_thickness_m);
}

void PlateFeModel::build_mesh() {
  const int ni = spec_.n_chord + 1, nj = spec_.n_span + 1;
  xy_.clear();
  xc_.clear();
  free_.assign(3 * static_cast<std::size_t>(ni) * static_cast<std::size_t>(nj), 0);
  for (int j = 0; j < nj; ++j) {
    const double y = spec_.planform.semispan_m * j / spec_.n_span;
    for (int i = 0; i < ni; ++i) {
      const double xc = static_cast<double>(i) / spec_.n_chord;
      xy_.emplace_back(spec_.planform.leading_edge_x(y) + xc * spec_.planform.chord(y), y);
      xc_.push_back(xc);
    }
  }
  // Clamp root nodes inside [clamp_begin, clamp_end] (a small tolerance admits nodes on the ends).
  int n_clamped = 0;
  for (int i = 0; i < ni; ++i) {
    if (xc_[static_cast<std::size_t>(i)] < spec_.clamp_begin - 1e-9 ||
        xc_[static_cast<std::size_t>(i)] > spec_.clamp_end + 1e-9)
      continue;
    for (int d = 0; d < 3; ++d) free_[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(d)] = -1;
    ++n_clamped;
  }
  AEROHOPF_CHECK(n_clamped >= 2, "plate FE: only {} root node(s) in the clamp range x/c = [{}, {}]; refine n_chord",
                 n_clamped, spec_.clamp_begin, spec_.clamp_end);
  int next = 0;
  for (int& f : free_)
    if (f == 0) f = next++;
}

void PlateFeModel::assemble() {
  const int ni = spec_.n_chord + 1;
  const Eigen::Matrix3d qbar = rotated_plane_stress(spec_.material, grain_);
  const Eigen::Matrix2d gbar = rotated_shear(spec_.material, grain_) * spec_.shear_correction;
  const double rho = spec_.material.density_kg_m3;
  const double g = std::sqrt(0.6);
  const std::array<double, 3> gp{-g, 0.0, g}, gw{5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  std::vector<Eigen::Triplet<double>> kt, mt;
  total_mass_ = 0.0;
  for (int j = 0; j < spec_.n_span; ++j) {
    for (int i = 0; i < spec_.n_chord; ++i) {
      const std::array<int, 4> nodes{i + ni * j, i + 1 + ni * j, i + 1 + ni * (j + 1), i + ni * (j + 1)};
      std::array<Eigen::Vector2d, 4> xy;
      std::array<double, 4> xc;
      for (std::size_t a = 0; a < 4; ++a) {
        xy[a] = xy_[static_cast<std::size_t>(nodes[a])];
        xc[a] = xc_[static_cast<std::size_t>(nodes[a])];
      }
      // MITC4 tying points: gamma_r at A (0, 1), C (0, -1); gamma_s at D (1, 0), B (-1, 0).
      const Row12 ga = covariant_shear(0.0, 1.0, 0, xy), gc = covariant_shear(0.0, -1.0, 0, xy);
      const Row12 gd = covariant_shear(1.0, 0.0, 1, xy), gb = covariant_shear(-1.0, 0.0, 1, xy);
      Mat12 ke = Mat12::Zero(), me = Mat12::Zero();
      for (std::size_t p = 0; p < 3; ++p) {
        for (std::size_t q = 0; q < 3; ++q) {
          const double r = gp[p], s = gp[q];
          const Shape f = shape(r, s);
          const Eigen::Matrix2d jac = jacobian(f, xy);
          const double det = jac.determinant();
          AEROHOPF_CHECK(det > 0, "plate FE: element ({}, {}) is inverted or degenerate", i, j);
          const Eigen::Matrix2d jinv = jac.inverse();
          const GaussPoint gq = gauss_point(f, jinv, xc, xy);
          Eigen::Matrix<double, 2, 12> bcov;
          bcov.row(0) = 0.5 * (1.0 + s) * ga + 0.5 * (1.0 - s) * gc;
          bcov.row(1) = 0.5 * (1.0 + r) * gd + 0.5 * (1.0 - r) * gb;
          const Eigen::Matrix<double, 2, 12> bs = jinv * bcov;
          const double t = thickness(gq.xc, gq.y);
          const double w = gw[p] * gw[q] * det;
          ke += w * (t * t * t / 12.0 * gq.bb.transpose() * qbar * gq.bb + t * bs.transpose() * gbar * bs);
          const Eigen::Vector3d inertia(rho * t, rho * t * t * t / 12.0, rho * t * t * t / 12.0);
          me += w * gq.nn.transpose() * inertia.asDiagonal() * gq.nn;
          total_mass_ += w * rho * t;
        }
      }
      scatter(*this, nodes, ke, me, kt, mt);
    }
  }
  const Eigen::Index n = std::count_if(free_.begin(), free_.end(), [](int f) { return f >= 0; });
  k_.resize(n, n);
  m_.resize(n, n);
  k_.setFromTriplets(kt.begin(), kt.end());
  m_.setFromTriplets(mt.begin(), mt.end());
}

std::vector<Eigen::Vector3d> PlateFeModel::node_points() const {
  std::vector<Eigen::Vector3d> p;
  p.reserve(xy_.size());
  for (const Eigen::Vector2d& q : xy_) p.emplace_back(q(0), q(1), 0.0);
  return p;
}

PlateModes PlateFeModel::solve(int n_modes) const {
  const Eigen::Index n = k_.rows();
  AEROHOPF_CHECK(n_modes >= 1 && n_modes < n / 2, "plate FE: {} modes requested from {} free dofs", n_modes, n);
  using OpType = Spectra::SymShiftInvert<double, Eigen::Sparse, Eigen::Sparse>;
  using BOpType = Spectra::SparseSymMatProd<double>;
  OpType op(k_, m_);
  BOpType bop(m_);
  const Eigen::Index ncv = std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * n_modes + 1, 20));
  Spectra::SymGEigsShiftSolver<OpType, BOpType, Spectra::GEigsMode::ShiftInvert> eigs(op, bop, n_modes, ncv, 0.0);
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestMagn, 1000, 1e-12);
  AEROHOPF_CHECK(eigs.info() == Spectra::CompInfo::Successful,
                 "plate FE: Spectra shift-invert eigensolver did not converge ({} modes, {} dofs)", n_modes, n);
  const Eigen::VectorXd lam = eigs.eigenvalues();
  const Eigen::MatrixXd vec = eigs.eigenvectors();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(lam.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return lam(a) < lam(b); });

  PlateModes out;
  out.omega2.resize(n_modes);
  out.vectors.resize(n, n_modes);
  out.modes.points = node_points();
  out.modes.grid_ni = spec_.n_chord + 1;
  out.modes.grid_nj = spec_.n_span + 1;
  for (int k = 0; k < n_modes; ++k) {
    Eigen::VectorXd v = vec.col(order[static_cast<std::size_t>(k)]);
    v /= std::sqrt(v.dot(m_ * v));
    // Sign: the largest |w| positive, so repeated runs give the same shapes.
    double wmax = 0.0;
    for (int a = 0; a < num_nodes(); ++a) {
      const int f = free_index(a, 0);
      if (f >= 0 && std::abs(v(f)) > std::abs(wmax)) wmax = v(f);
    }
    if (wmax < 0) v = -v;
    out.omega2(k) = lam(order[static_cast<std::size_t>(k)]);
    out.vectors.col(k) = v;
    std::vector<Eigen::Vector3d> shape(xy_.size(), Eigen::Vector3d::Zero());
    for (int a = 0; a < num_nodes(); ++a) {
      const int f = free_index(a, 0);
      if (f >= 0) shape[static_cast<std::size_t>(a)](2) = v(f);
    }
    out.modes.shapes.push_back(std::move(shape));
    out.modes.frequencies_hz.push_back(std::sqrt(std::max(out.omega2(k), 0.0)) / (2.0 * kPi));
    out.modes.generalized_masses.push_back(v.dot(m_ * v));
  }
  return out;
}

}  // namespace aerohopf::structure
