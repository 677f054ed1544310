#include "aerohopf/grid/o_section.hpp"

#include <cmath>

#include "aerohopf/core/constants.hpp"
#include "aerohopf/core/error.hpp"

namespace aerohopf::grid {

std::vector<double> geometric_distribution(int n, double total, double first) {
  AEROHOPF_CHECK(n >= 2 && total > 0.0, "geometric distribution needs n >= 2 points and a positive length");
  const int m = n - 1;
  std::vector<double> x(n, 0.0);
  double r = 1.0;
  if (first > 0.0 && first * m < total) {
    // Solve first * (r^m - 1) / (r - 1) = total for r > 1 by bisection.
    double lo = 1.0 + 1e-12, hi = 2.0;
    auto sum = [&](double q) { return first * (std::pow(q, m) - 1.0) / (q - 1.0); };
    while (sum(hi) < total) hi *= 2.0;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (sum(mid) < total ? lo : hi) = mid;
    }
    r = 0.5 * (lo + hi);
  }
  double step = r == 1.0 ? total / m : first;
  for (int i = 1; i <= m; ++i) {
    x[i] = x[i - 1] + step;
    step *= r;
  }
  x[m] = total;
  return x;
}

namespace {

/// Elliptic radius where the hyperbola theta meets the section's upper surface (bisection: the
/// hyperbola starts on the focal segment inside the section and leaves it once).
double wall_eta(const AerofoilSection& s, const OStation& st, double a, double xc, double theta) {
  const double st_abs = std::abs(std::sin(theta));
  auto gap = [&](double eta) {
    const double x = xc + a * std::cosh(eta) * std::cos(theta);
    const double xi = (x - st.x_le) / st.chord;
    return a * std::sinh(eta) * st_abs - st.thickness_scale * st.chord * s.half_thickness(xi);
  };
  double lo = 0.0, hi = 0.1;
  while (gap(hi) < 0.0) hi *= 2.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (gap(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

void fill_o_station(Block& b, int k, const AerofoilSection& s, const OStation& st, const OGridParams& p,
                    double reference_chord) {
  const int ni = p.n_around, nj = p.n_normal;
  AEROHOPF_CHECK(ni % 2 == 1 && ni >= 9, "grid.n_around = {} must be odd and at least 9", ni);
  // The nose radius of the thickness-scaled section is scale^2 r; the ellipse through the nose
  // with foci delta = r/2 behind it has that radius.
  const double delta = 0.5 * st.thickness_scale * st.thickness_scale * s.leading_edge_radius() * st.chord;
  const double a = 0.5 * (st.chord - delta);
  const double xc = st.x_le + delta + a;
  AEROHOPF_CHECK(p.far_radius > 2.0 * a, "far-field radius {} must exceed the local chord {}", p.far_radius, st.chord);
  const double eta_max = std::acosh(p.far_radius / a);
  // Normal distribution eta = eta_max g_j + eta_w (1 - g_j)^m: the wall offset eta_w dies out
  // fast, so neighbouring stations with different sections (the tip cap, the sheet) share the
  // outer grid. Monotone while m eta_w < eta_max (eta_w is at most ~0.15 for 12 % thickness).
  // The first step gives about first_spacing at mid-chord, where the metric is about a.
  constexpr double m = 8.0;
  const std::vector<double> g = geometric_distribution(nj, 1.0, p.first_spacing * reference_chord / (a * eta_max));
  const double eta_le = std::acosh((a + delta) / a);  // the nose: x = xc - a cosh(eta) = x_le
  const int i_le = (ni - 1) / 2;
  for (int i = 0; i <= i_le; ++i) {
    // Upper surface i in [0, i_le]; the lower point n-1-i mirrors it.
    const double theta = kPi * i / i_le;
    const double eta_w = i == i_le ? eta_le : i == 0 || st.thickness_scale == 0.0 ? 0.0 : wall_eta(s, st, a, xc, theta);
    AEROHOPF_CHECK(m * eta_w < eta_max, "section too thick for the O-grid at station y = {}", st.y);
    for (int j = 0; j < nj; ++j) {
      const double eta = eta_max * g[j] + eta_w * std::pow(1.0 - g[j], m);
      const double x = xc + a * std::cosh(eta) * std::cos(theta);
      const double z = (i == 0 || i == i_le) ? 0.0 : a * std::sinh(eta) * std::sin(theta);
      b.x(i, j, k) = Vec3(x, st.y, z);
      b.x(ni - 1 - i, j, k) = Vec3(x, st.y, -z);
    }
  }
}

}  // namespace aerohopf::grid
