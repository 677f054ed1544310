// The convective fluxes' derivatives (Osher, Roe, smooth Roe): Dual Jacobians against central
// differences, with the Osher path's sonic points exercised; the smooth Roe flux's smoothness
// where Osher's and Roe's slopes switch, and its distance from Roe's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "aerohopf/core/dual.hpp"
#include "aerohopf/flow/face_flux.hpp"
#include "aerohopf/flow/flux.hpp"
#include "flux_test_support.hpp"

using namespace aerohopf::flow;
using namespace flux_test;
using aerohopf::Dual;

namespace {

/// Transonic pairs on a moving face: both sides with |u_rel| between 0.5 c and 1.5 c, in either
/// direction, so sonic points lie inside the acoustic subpaths.
struct Case {
  Cons<double> UL, UR;
  FaceGeom f;
};

std::vector<Case> jacobian_cases() {
  Rng rng(9);
  std::vector<Case> cases;
  for (int i = 0; i < 120; ++i) {
    const FaceGeom f = rng.moving_face();
    const double sign = (i % 2 == 0) ? 1.0 : -1.0;
    const Cons<double> UL = random_mach_state(rng, f, sign, 0.5, 1.5);
    const Cons<double> UR = random_mach_state(rng, f, sign, 0.5, 1.5);
    cases.push_back({UL, UR, f});
  }
  for (int i = 0; i < 40; ++i) cases.push_back({rng.physical_state(), rng.physical_state(), rng.moving_face()});
  return cases;
}

/// Which Osher subpaths contain a sonic point: bit 0 the u-c one, bit 1 the u+c one.
int sonic_subpaths(const Case& cs) {
  const Vec3 nv = unit_normal(cs.f);
  const double n[3] = {nv[0], nv[1], nv[2]};
  const auto L = detail::osher_face_state(cs.UL, n, face_speed(cs.f));
  const auto R = detail::osher_face_state(cs.UR, n, face_speed(cs.f));
  const double cL = sound_speed(cs.UL), cR = sound_speed(cs.UR);
  detail::OsherState<double> s13, s23;
  double c13 = 0.0, c23 = 0.0;
  detail::osher_intermediate(L, cL, R, cR, s13, c13, s23, c23);
  const bool one = (L.w - cL < 0.0) != (s13.w - c13 < 0.0);
  const bool three = (s23.w + c23 < 0.0) != (R.w + cR < 0.0);
  return (one ? 1 : 0) | (three ? 2 : 0);
}

}  // namespace

TEST(Fluxes, DualJacobiansMatchCentralDifferences) {
  using D10 = Dual<10>;
  const std::vector<Case> cases = jacobian_cases();
  int sonic1 = 0, sonic3 = 0;
  for (const Case& cs : cases) {
    const int s = sonic_subpaths(cs);
    sonic1 += s & 1;
    sonic3 += (s >> 1) & 1;
  }
  ASSERT_GE(sonic1, 10);  // the sonic-point branches are really exercised
  ASSERT_GE(sonic3, 10);

  for (FluxType t : kTypes) {
    double worst = 0.0;
    for (const Case& cs : cases) {
      Cons<D10> L, R;
      for (int k = 0; k < kNumVars; ++k) {
        L[k] = D10::variable(cs.UL[k], k);
        R[k] = D10::variable(cs.UR[k], 5 + k);
      }
      const Cons<D10> F = numerical_flux(t, L, R, cs.f);
      double jmax = 0.0, err = 0.0;
      for (int j = 0; j < 10; ++j) {
        Cons<double> Lp = cs.UL, Lm = cs.UL, Rp = cs.UR, Rm = cs.UR;
        double& xp = j < 5 ? Lp[j] : Rp[j - 5];
        double& xm = j < 5 ? Lm[j] : Rm[j - 5];
        const double h = 1e-6 * std::max(1.0, std::abs(xp));
        xp += h;
        xm -= h;
        const Cons<double> Fp = flux_of(t, Lp, Rp, cs.f), Fm = flux_of(t, Lm, Rm, cs.f);
        for (int k = 0; k < kNumVars; ++k) {
          const double fd = (Fp[k] - Fm[k]) / (2 * h);
          jmax = std::max(jmax, std::abs(F[k].d[j]));
          err = std::max(err, std::abs(F[k].d[j] - fd));
        }
      }
      Cons<double> values;
      for (int k = 0; k < kNumVars; ++k) values[k] = F[k].v;
      EXPECT_LT(rel_diff(values, flux_of(t, cs.UL, cs.UR, cs.f)), 1e-14) << flux_name(t);
      worst = std::max(worst, err / jmax);
    }
    EXPECT_LT(worst, 1e-6) << flux_name(t);
  }
}

namespace {

/// A pair of states along a path in s, with its exact derivative in s (Dual<1>), on the fixed
/// face S = (0, 0, 1.3).
struct FluxPath {
  Cons<Dual<1>> (*left)(const Dual<1>& s);
  Cons<Dual<1>> (*right)(const Dual<1>& s);
};

Cons<Dual<1>> dual_state(double rho, const Dual<1>& un, double ut, double p) {
  return {Dual<1>(rho), Dual<1>(rho * ut), Dual<1>(0.0), rho * un, p / kGm1 + 0.5 * rho * (un * un + ut * ut)};
}

/// dF/ds at s along the path.
Cons<double> flux_slope(FluxType t, const FluxPath& path, double s) {
  FaceGeom f;
  f.S[2] = 1.3;
  const Dual<1> x = Dual<1>::variable(s, 0);
  const Cons<Dual<1>> F = numerical_flux(t, path.left(x), path.right(x), f);
  Cons<double> g;
  for (int k = 0; k < kNumVars; ++k) g[k] = F[k].d[0];
  return g;
}

/// The second difference of dF/ds about s0 with step h: it tends to d3F/ds3 where the flux is
/// smooth, and grows like 1/h or faster across a switch, where dF/ds has a corner or a jump.
Cons<double> slope_curvature(FluxType t, const FluxPath& path, double s0, double h) {
  const Cons<double> gp = flux_slope(t, path, s0 + h), g0 = flux_slope(t, path, s0), gm = flux_slope(t, path, s0 - h);
  Cons<double> r;
  for (int k = 0; k < kNumVars; ++k) r[k] = (gp[k] - 2.0 * g0[k] + gm[k]) / (h * h);
  return r;
}

double diff_norm(const Cons<double>& a, const Cons<double>& b) {
  double m = 0.0;
  for (int k = 0; k < kNumVars; ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m;
}

// A contact and shear layer moving at s through the face: the same normal velocity and
// pressure, different densities and tangential velocities. Every wave speed but w = s is far
// from zero, and the Roe average and Osher's contact speed are both exactly s.
Cons<Dual<1>> contact_left(const Dual<1>& s) { return dual_state(1.0, s, 0.3, 1.0); }
Cons<Dual<1>> contact_right(const Dual<1>& s) { return dual_state(0.6, s, -0.2, 1.0); }

// An acoustic jump at normal velocities s +- 0.1 with one density: the Roe-averaged velocity is
// s and its sound speed kSonicS = sqrt(gamma pbar + (gamma - 1) 0.1^2 / 2) whatever s.
Cons<Dual<1>> sonic_left(const Dual<1>& s) { return dual_state(1.0, s + 0.1, 0.0, 1.0); }
Cons<Dual<1>> sonic_right(const Dual<1>& s) { return dual_state(1.0, s - 0.1, 0.0, 1.2); }
const double kSonicS = std::sqrt(kGamma * 1.1 + 0.5 * kGm1 * 0.01);

}  // namespace

TEST(RoeSmoothFlux, ItsSlopeIsSmoothWhereOsherAndRoeSwitch) {
  const FluxPath contact{contact_left, contact_right}, sonic{sonic_left, sonic_right};
  // Where the sharp fluxes switch: the contact speed through 0 (both); the edge of Harten's fix,
  // |w - c| = 0.1 (|w| + c), on Roe's u - c wave; the left state's sonic point, where Osher's
  // u - c subpath starts to hold one.
  const double harten_edge = kSonicS * 0.9 / 1.1;
  const double osher_sonic = std::sqrt(kGamma) - 0.1;
  const struct {
    const FluxPath& path;
    double s0;
    FluxType sharp;
    const char* what;
  } points[] = {{contact, 0.0, FluxType::Osher, "contact at w = 0"},
                {contact, 0.0, FluxType::Roe, "contact at w = 0"},
                {sonic, harten_edge, FluxType::Roe, "edge of Harten's fix"},
                {sonic, osher_sonic, FluxType::Osher, "left state sonic"}};
  const double h = 0.02;  // the smoothing width is entropy_fix c ~ 0.12
  for (const auto& pt : points) {
    // The smooth flux: the second differences of the slope converge at order 2 in h.
    const Cons<double> c1 = slope_curvature(FluxType::RoeSmooth, pt.path, pt.s0, h);
    const Cons<double> c2 = slope_curvature(FluxType::RoeSmooth, pt.path, pt.s0, h / 2);
    const Cons<double> c4 = slope_curvature(FluxType::RoeSmooth, pt.path, pt.s0, h / 4);
    const double order = std::log2(diff_norm(c1, c2) / diff_norm(c2, c4));
    EXPECT_NEAR(order, 2.0, 0.15) << pt.what;
    // The sharp flux switches there: the same second differences grow as h shrinks, by 4 for a
    // corner in the slope (1/h: Harten's edge, Osher's sonic point) and 16 for a jump (1/h^2:
    // the contact).
    const double grow = max_abs(slope_curvature(pt.sharp, pt.path, pt.s0, h / 4)) /
                        max_abs(slope_curvature(pt.sharp, pt.path, pt.s0, h));
    EXPECT_GT(grow, 3.0) << flux_name(pt.sharp) << ", " << pt.what;
  }
}

TEST(RoeSmoothFlux, DiffersFromTheUpwindFluxAsTheSquareOfItsSmoothingWidth) {
  // Supersonic relative to the face every |lam| >= 0.6 c, where sqrt(lam^2 + d^2) - |lam| ~
  // d^2 / (2 |lam|): halving entropy_fix divides the distance from the upwind flux by 4.
  Rng rng(12);
  for (int i = 0; i < 100; ++i) {
    const FaceGeom f = rng.moving_face();
    const double sign = (i % 2 == 0) ? 1.0 : -1.0;
    const Cons<double> UL = random_mach_state(rng, f, sign, 1.6, 2.5);
    const Cons<double> UR = random_mach_state(rng, f, sign, 1.6, 2.5);
    const Cons<double> upwind = physical_flux(sign > 0 ? UL : UR, f);
    const double e1 = rel_diff(roe_flux(UL, UR, f, 0.1, true), upwind);
    const double e2 = rel_diff(roe_flux(UL, UR, f, 0.05, true), upwind);
    EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.1) << "case " << i;
    EXPECT_LT(e1, 0.05) << "case " << i;
  }
}
