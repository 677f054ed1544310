#pragma once
// Brusselator test systems with closed-form Hopf points, p = {A, B}:
//   ODE: x' = A - (B+1) x + x^2 y,  y' = B x - x^2 y   (Hopf at B = 1 + A^2, omega = A);
//   1D reaction-diffusion on (0, 1), N interior points, x = A and y = B/A at both ends, with
//   diffusion d1 (x) and d2 (y); state interleaved (x_i, y_i). Both can hide their analytic
//   Jacobian, so the DynamicalSystem defaults (finite differences, dense LU) get exercised, and
//   can be written in deviation variables, whose equilibrium does not move with p.
#include <Eigen/SparseCore>
#include <cmath>
#include <complex>
#include <vector>

#include "aerohopf/stability/dynamical_system.hpp"

namespace aerohopf::stability::testing {

constexpr double pi = 3.14159265358979323846;

struct BrusselatorConfig {
  int n_interior = 0;  ///< 0: the 2-variable ODE; else the 1D PDE with N interior points
  double d1 = 0.008, d2 = 0.004;
  bool analytic_products = true;  ///< override jacobian_times with the analytic Jacobian
  bool assembled = true;          ///< provide sparse_jacobian()
  /// State = deviation from the equilibrium (A, B/A): then w0 = 0 is an equilibrium for every
  /// A and B, as the reduced Hopf form needs. The Jacobian is unchanged.
  bool deviation = false;
};

class Brusselator : public DynamicalSystem {
 public:
  explicit Brusselator(BrusselatorConfig c) : c_(c) {}
  std::size_t size() const override { return c_.n_interior == 0 ? 2 : 2 * static_cast<std::size_t>(c_.n_interior); }
  std::size_t n_params() const override { return 2; }
  std::string param_name(std::size_t k) const override { return k == 0 ? "A" : "B"; }
  int points() const { return c_.n_interior == 0 ? 1 : c_.n_interior; }
  double spacing() const { return 1.0 / (c_.n_interior + 1); }
  const BrusselatorConfig& config() const { return c_; }

  void rhs(const double* wd, const std::vector<double>& p, double* f) const override {
    const double a = p[0], b = p[1];
    const std::vector<double> wa = absolute(wd, p);
    const double* w = wa.data();
    const int n = points();
    const double ih2 = c_.n_interior == 0 ? 0.0 : 1.0 / (spacing() * spacing());
    for (int i = 0; i < n; ++i) {
      const double x = w[2 * i], y = w[2 * i + 1];
      const double xl = i > 0 ? w[2 * i - 2] : a, xr = i + 1 < n ? w[2 * i + 2] : a;
      const double yl = i > 0 ? w[2 * i - 1] : b / a, yr = i + 1 < n ? w[2 * i + 3] : b / a;
      f[2 * i] = a - (b + 1.0) * x + x * x * y + c_.d1 * ih2 * (xl - 2.0 * x + xr);
      f[2 * i + 1] = b * x - x * x * y + c_.d2 * ih2 * (yl - 2.0 * y + yr);
    }
  }

  /// The analytic Jacobian dR/dw.
  Eigen::SparseMatrix<double> jacobian(const double* wd, const std::vector<double>& p) const {
    const double b = p[1];
    const std::vector<double> wa = absolute(wd, p);
    const double* w = wa.data();
    const int n = points();
    const double ih2 = c_.n_interior == 0 ? 0.0 : 1.0 / (spacing() * spacing());
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i) {
      const double x = w[2 * i], y = w[2 * i + 1];
      const int r = 2 * i;
      t.emplace_back(r, r, -(b + 1.0) + 2.0 * x * y - 2.0 * c_.d1 * ih2);
      t.emplace_back(r, r + 1, x * x);
      t.emplace_back(r + 1, r, b - 2.0 * x * y);
      t.emplace_back(r + 1, r + 1, -x * x - 2.0 * c_.d2 * ih2);
      for (int nb : {i - 1, i + 1}) {
        if (nb < 0 || nb >= n || c_.n_interior == 0) continue;
        t.emplace_back(r, 2 * nb, c_.d1 * ih2);
        t.emplace_back(r + 1, 2 * nb + 1, c_.d2 * ih2);
      }
    }
    Eigen::SparseMatrix<double> j(static_cast<Eigen::Index>(size()), static_cast<Eigen::Index>(size()));
    j.setFromTriplets(t.begin(), t.end());
    return j;
  }

  /// The analytic dR/dp_k, boundary values x = A, y = B/A included (not in deviation variables).
  std::vector<double> analytic_param_derivative(const double* w, const std::vector<double>& p, std::size_t k) const {
    const double a = p[0], b = p[1];
    const int n = points();
    const double g = c_.n_interior == 0 ? 0.0 : 1.0 / (spacing() * spacing());
    std::vector<double> df(size(), 0.0);
    for (int i = 0; i < n; ++i) {
      const int ends = c_.n_interior == 0 ? 0 : (i == 0) + (i == n - 1);
      if (k == 0) {
        df[2 * i] = 1.0 + ends * c_.d1 * g;
        df[2 * i + 1] = -ends * c_.d2 * g * b / (a * a);
      } else {
        df[2 * i] = -w[2 * i];
        df[2 * i + 1] = w[2 * i] + ends * c_.d2 * g / a;
      }
    }
    return df;
  }

  void jacobian_times(const double* w, const std::vector<double>& p, const double* x, double* y) const override {
    if (!c_.analytic_products) return DynamicalSystem::jacobian_times(w, p, x, y);
    const auto n = static_cast<Eigen::Index>(size());
    Eigen::Map<Eigen::VectorXd>(y, n) = jacobian(w, p) * Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  bool sparse_jacobian(const double* w, const std::vector<double>& p, JacobianLevel /*level*/,
                       Eigen::SparseMatrix<double>& a) const override {
    if (!c_.assembled) return false;
    a = jacobian(w, p);
    return true;
  }

  /// The uniform equilibrium x = A, y = B/A (zero in deviation variables).
  std::vector<double> equilibrium(const std::vector<double>& p) const {
    std::vector<double> w(size(), 0.0);
    if (c_.deviation) return w;
    for (int i = 0; i < points(); ++i) {
      w[2 * i] = p[0];
      w[2 * i + 1] = p[1] / p[0];
    }
    return w;
  }

  /// Eigenvalue of the Dirichlet Laplacian for mode k: -(4/h^2) sin^2(k pi h / 2); 0 for the ODE.
  double laplacian_eigenvalue(int k) const {
    if (c_.n_interior == 0) return 0.0;
    const double h = spacing(), s = std::sin(k * pi * h / 2.0);
    return -4.0 / (h * h) * s * s;
  }

  /// The two eigenvalues of mode k at the equilibrium:
  /// det([[B-1 + d1 l, A^2], [-B, -A^2 + d2 l]] - lambda I) = 0.
  std::pair<std::complex<double>, std::complex<double>> mode_eigenvalues(int k, const std::vector<double>& p) const {
    const double a = p[0], b = p[1], l = laplacian_eigenvalue(k);
    const double j11 = b - 1.0 + c_.d1 * l, j12 = a * a, j21 = -b, j22 = -a * a + c_.d2 * l;
    const double tr = j11 + j22, det = j11 * j22 - j12 * j21;
    const std::complex<double> disc = std::sqrt(std::complex<double>(tr * tr / 4.0 - det, 0.0));
    return {tr / 2.0 + disc, tr / 2.0 - disc};
  }

  /// Closed-form Hopf point of mode 1 in B: B* = 1 + A^2 - (d1 + d2) l_1, omega*^2 = det.
  std::pair<double, double> hopf_in_b(double a) const {
    const double l = laplacian_eigenvalue(1), b = 1.0 + a * a - (c_.d1 + c_.d2) * l;
    return {b, omega_at(a, b)};
  }
  /// Closed-form Hopf point of mode 1 in A: A*^2 = B - 1 + (d1 + d2) l_1.
  std::pair<double, double> hopf_in_a(double b) const {
    const double l = laplacian_eigenvalue(1), a = std::sqrt(b - 1.0 + (c_.d1 + c_.d2) * l);
    return {a, omega_at(a, b)};
  }

 private:
  std::vector<double> absolute(const double* w, const std::vector<double>& p) const {
    std::vector<double> wa(w, w + size());
    for (int i = 0; c_.deviation && i < points(); ++i) {
      wa[2 * i] += p[0];
      wa[2 * i + 1] += p[1] / p[0];
    }
    return wa;
  }
  double omega_at(double a, double b) const {
    const double l = laplacian_eigenvalue(1);
    return std::sqrt((b - 1.0 + c_.d1 * l) * (-a * a + c_.d2 * l) + a * a * b);
  }
  BrusselatorConfig c_;
};

}  // namespace aerohopf::stability::testing
