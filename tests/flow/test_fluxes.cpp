// Convective numerical fluxes (Osher, Roe, smooth Roe) on moving faces: consistency with the ALE
// physical flux, orientation and rotation symmetry, upwinding, stationary contacts, the Osher
// path's Riemann invariants and sonic point, and Sod's shock tube against the exact plateau
// values. The fluxes' Jacobians and smoothness: test_flux_derivatives.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "aerohopf/core/error.hpp"
#include "aerohopf/flow/face_flux.hpp"
#include "aerohopf/flow/flux.hpp"
#include "flux_test_support.hpp"

using namespace aerohopf::flow;
using namespace flux_test;

TEST(FluxRegistry, ParsesNamesAndRejectsOthersListingTheAcceptedOnes) {
  EXPECT_EQ(parse_flux("osher"), FluxType::Osher);
  EXPECT_EQ(parse_flux("roe"), FluxType::Roe);
  EXPECT_EQ(parse_flux("roe-smooth"), FluxType::RoeSmooth);
  for (FluxType t : kTypes) EXPECT_EQ(parse_flux(flux_name(t)), t);
  try {
    parse_flux("hllc");
    FAIL() << "parse_flux accepted 'hllc'";
  } catch (const aerohopf::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("hllc"), std::string::npos) << msg;
    EXPECT_NE(msg.find("osher"), std::string::npos) << msg;
    EXPECT_NE(msg.find("roe"), std::string::npos) << msg;
  }
}

TEST(FluxRegistry, NumericalFluxDispatchesToTheNamedKernel) {
  Rng rng(5);
  const FaceGeom f = rng.moving_face();
  const Cons<double> UL = rng.physical_state(), UR = rng.physical_state();
  EXPECT_EQ(numerical_flux(FluxType::Osher, UL, UR, f), osher_flux(UL, UR, f));
  EXPECT_EQ(numerical_flux(FluxType::Roe, UL, UR, f), roe_flux(UL, UR, f));
  EXPECT_EQ(numerical_flux(FluxType::RoeSmooth, UL, UR, f, 0.2), roe_flux(UL, UR, f, 0.2, true));
  EXPECT_EQ(numerical_flux(FluxType::Roe, UL, UR, f, 0.3), roe_flux(UL, UR, f, 0.3));
  EXPECT_GT(rel_diff(roe_flux(UL, UR, f, 0.2, true), roe_flux(UL, UR, f, 0.1, true)), 1e-9);
  // The face flux passes the case's entropy_fix on (it used to take the kernel's default).
  FlowOptions o;
  o.order = 1;
  o.flux = FluxType::RoeSmooth;
  o.entropy_fix = 0.2;
  EXPECT_EQ(face_flux(UL, UL, UR, UR, f, o), roe_flux(UL, UR, f, 0.2, true));
  EXPECT_GT(rel_diff(osher_flux(UL, UR, f), roe_flux(UL, UR, f)), 1e-6);  // they do differ
}

TEST(Fluxes, ConsistentWithAlePhysicalFluxOnMovingFaces) {
  Rng rng(1);
  for (FluxType t : kTypes) {
    double worst = 0.0;
    for (int i = 0; i < 200; ++i) {
      const Cons<double> U = rng.physical_state();
      const FaceGeom f = rng.moving_face();
      worst = std::max(worst, rel_diff(flux_of(t, U, U, f), physical_flux(U, f)));
    }
    EXPECT_LT(worst, 1e-13) << flux_name(t);
  }
}

TEST(Fluxes, ReversingTheFaceSwapsTheSidesAndNegatesTheFlux) {
  Rng rng(2);
  for (FluxType t : kTypes) {
    double worst = 0.0;
    for (int i = 0; i < 200; ++i) {
      const Cons<double> UL = rng.physical_state(), UR = rng.physical_state();
      const FaceGeom f = rng.moving_face();
      FaceGeom g;
      for (int d = 0; d < 3; ++d) g.S[d] = -f.S[d];
      g.q = -f.q;
      Cons<double> minus = flux_of(t, UR, UL, g);
      for (auto& x : minus) x = -x;
      worst = std::max(worst, rel_diff(minus, flux_of(t, UL, UR, f)));
    }
    EXPECT_LT(worst, 1e-12) << flux_name(t);
  }
}

TEST(Fluxes, RotationRotatesMomentumFluxOnly) {
  Rng rng(3);
  for (FluxType t : kTypes) {
    double worst = 0.0;
    for (int i = 0; i < 100; ++i) {
      // Random rotation from a random unit quaternion.
      std::normal_distribution<double> g(0.0, 1.0);
      double q[4] = {g(rng.gen), g(rng.gen), g(rng.gen), g(rng.gen)};
      const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      for (double& x : q) x /= qn;
      const double a = q[0], b = q[1], c = q[2], d = q[3];
      const double R[3][3] = {{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
                              {2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)},
                              {2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d}};
      const auto rot = [&](const double* v, double* out) {
        for (int r = 0; r < 3; ++r) out[r] = R[r][0] * v[0] + R[r][1] * v[1] + R[r][2] * v[2];
      };
      const Cons<double> UL = rng.physical_state(), UR = rng.physical_state();
      const FaceGeom f = rng.moving_face();
      Cons<double> VL = UL, VR = UR;
      FaceGeom h = f;
      rot(&UL[1], &VL[1]);
      rot(&UR[1], &VR[1]);
      rot(f.S, h.S);
      const Cons<double> F = flux_of(t, UL, UR, f);
      Cons<double> expected = F;
      rot(&F[1], &expected[1]);
      worst = std::max(worst, rel_diff(flux_of(t, VL, VR, h), expected));
    }
    EXPECT_LT(worst, 1e-12) << flux_name(t);
  }
}

TEST(Fluxes, SupersonicRelativeToTheFaceIsFullyUpwind) {
  Rng rng(4);
  for (FluxType t : kSharpTypes) {
    double worst = 0.0;
    for (int i = 0; i < 100; ++i) {
      const FaceGeom f = rng.moving_face();
      const double sign = (i % 2 == 0) ? 1.0 : -1.0;  // left-to-right, then right-to-left
      const Cons<double> UL = random_mach_state(rng, f, sign, 1.6, 2.5);
      const Cons<double> UR = random_mach_state(rng, f, sign, 1.6, 2.5);
      const Cons<double> upwind = physical_flux(sign > 0 ? UL : UR, f);
      worst = std::max(worst, rel_diff(flux_of(t, UL, UR, f), upwind));
    }
    EXPECT_LT(worst, 1e-12) << flux_name(t);
  }
}

TEST(Fluxes, StationaryContactPassesOnlyThePressureFlux) {
  Rng rng(6);
  for (FluxType t : kSharpTypes) {
    for (int i = 0; i < 50; ++i) {
      const FaceGeom f = rng.moving_face();
      const double p = rng.uniform(0.2, 5.0);
      // Zero normal velocity relative to the face, different densities and tangential motion.
      const Cons<double> UL = state_with_normal_mach(rng, f, rng.uniform(0.3, 3.0), p, 0.0);
      const Cons<double> UR = state_with_normal_mach(rng, f, rng.uniform(0.3, 3.0), p, 0.0);
      const Cons<double> F = flux_of(t, UL, UR, f);
      const double scale = p * std::sqrt(f.S[0] * f.S[0] + f.S[1] * f.S[1] + f.S[2] * f.S[2]);
      EXPECT_NEAR(F[0], 0.0, 1e-14 * scale) << flux_name(t);
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(F[1 + d], p * f.S[d], 1e-14 * scale) << flux_name(t);
      EXPECT_NEAR(F[4], p * f.q, 1e-14 * scale) << flux_name(t);  // work done by the moving face
    }
  }
}

TEST(OsherFlux, IntermediateStatesKeepTheRiemannInvariants) {
  Rng rng(7);
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    const FaceGeom f = rng.moving_face();
    const Cons<double> UL = rng.physical_state(), UR = rng.physical_state();
    const Vec3 nv = unit_normal(f);
    const double n[3] = {nv[0], nv[1], nv[2]};
    const auto L = detail::osher_face_state(UL, n, face_speed(f));
    const auto R = detail::osher_face_state(UR, n, face_speed(f));
    const double cL = sound_speed(UL), cR = sound_speed(UR);
    if (0.5 * kGm1 * (L.w - R.w) + cL + cR < 0.1) continue;  // vacuum: no path exists
    detail::OsherState<double> s13, s23;
    double c13 = 0.0, c23 = 0.0;
    detail::osher_intermediate(L, cL, R, cR, s13, c13, s23, c23);
    EXPECT_NEAR(s13.w + 2 * c13 / kGm1, L.w + 2 * cL / kGm1, 1e-12);
    EXPECT_NEAR(s23.w - 2 * c23 / kGm1, R.w - 2 * cR / kGm1, 1e-12);
    const double entropy_l = L.p / std::pow(L.rho, kGamma), entropy_r = R.p / std::pow(R.rho, kGamma);
    EXPECT_NEAR(s13.p / std::pow(s13.rho, kGamma), entropy_l, 1e-12 * entropy_l);
    EXPECT_NEAR(s23.p / std::pow(s23.rho, kGamma), entropy_r, 1e-12 * entropy_r);
    EXPECT_NEAR(c13 * c13, kGamma * s13.p / s13.rho, 1e-12);
    EXPECT_NEAR(c23 * c23, kGamma * s23.p / s23.rho, 1e-12);
    EXPECT_EQ(s13.w, s23.w);
    EXPECT_EQ(s13.p, s23.p);
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

TEST(OsherFlux, TransonicRarefactionGivesTheSonicStateFlux) {
  // U_R on the u-c rarefaction curve through U_L, subsonic on the left and supersonic on the
  // right: the exact (Godunov) flux is that of the sonic state, which Osher must reproduce.
  Rng rng(8);
  for (int i = 0; i < 50; ++i) {
    const FaceGeom f = rng.moving_face();
    const double rhoL = rng.uniform(0.5, 2.0), pL = rng.uniform(0.5, 2.0);
    const double cL = std::sqrt(kGamma * pL / rhoL);
    const Cons<double> UL = state_with_normal_mach(rng, f, rhoL, pL, rng.uniform(0.3, 0.9));
    const Vec3 n = unit_normal(f);
    const double vf = face_speed(f);
    const Vec3 uL = velocity(UL);
    const double wL = dot(uL, n) - vf;
    const double psi = wL + 2 * cL / kGm1;          // constant on the curve
    const double cs = psi * kGm1 / (kGamma + 1.0);  // u - c = 0
    const double cR = rng.uniform(0.3, 0.9) * cs;   // beyond the sonic point: u - c > 0
    const auto on_curve = [&](double c) {
      const double rho = rhoL * std::pow(c / cL, 2 / kGm1);
      Vec3 u;
      for (int d = 0; d < 3; ++d) u[d] = uL[d] + (psi - 2 * c / kGm1 - wL) * n[d];
      return state(rho, u, rho * c * c / kGamma);
    };
    const Cons<double> UR = on_curve(cR);
    ASSERT_GT(dot(velocity(UR), n) - vf - cR, 0.0);
    ASSERT_LT(wL - cL, 0.0);
    const Cons<double> sonic_flux = physical_flux(on_curve(cs), f);
    EXPECT_LT(rel_diff(osher_flux(UL, UR, f), sonic_flux), 1e-12);
    // The mirror image, a transonic rarefaction on the u+c subpath: sides swapped, face reversed.
    FaceGeom g;
    for (int d = 0; d < 3; ++d) g.S[d] = -f.S[d];
    g.q = -f.q;
    Cons<double> mirrored = osher_flux(UR, UL, g);
    for (auto& x : mirrored) x = -x;
    EXPECT_LT(rel_diff(mirrored, sonic_flux), 1e-12);
  }
}

namespace {

/// First-order explicit finite volumes for Sod's problem on [0, 1] (diaphragm at 0.5) up to
/// t = 0.2, transmissive ends. Returns the cell-centre states.
std::vector<Cons<double>> run_sod(FluxType t, int cells, int steps) {
  const double dx = 1.0 / cells, dt = 0.2 / steps;
  std::vector<Cons<double>> U(cells + 2);
  for (int i = 0; i < cells + 2; ++i) {
    const double x = (i - 0.5) * dx;
    U[i] = x < 0.5 ? state(1.0, {0, 0, 0}, 1.0) : state(0.125, {0, 0, 0}, 0.1);
  }
  FaceGeom f;
  f.S[0] = 1.0;
  std::vector<Cons<double>> F(cells + 1);
  for (int n = 0; n < steps; ++n) {
    U[0] = U[1];
    U[cells + 1] = U[cells];
    for (int i = 0; i <= cells; ++i) F[i] = numerical_flux(t, U[i], U[i + 1], f);
    for (int i = 1; i <= cells; ++i)
      for (int k = 0; k < kNumVars; ++k) U[i][k] -= dt / dx * (F[i][k] - F[i - 1][k]);
  }
  return {U.begin() + 1, U.end() - 1};
}

}  // namespace

TEST(Fluxes, SodShockTubePlateausMatchTheExactSolution) {
  // Exact star state for rho, p = (1, 1) | (0.125, 0.1), gamma = 1.4 (Toro, Table 4.2).
  const double p_star = 0.30313, u_star = 0.92745, rho_star_l = 0.42632, rho_star_r = 0.26557;
  const double t_end = 0.2, x0 = 0.5;
  const double c_star_l = std::sqrt(kGamma * p_star / rho_star_l);
  const double c_r = std::sqrt(kGamma * 0.1 / 0.125);
  const double shock_speed = c_r * std::sqrt((kGamma + 1) / (2 * kGamma) * p_star / 0.1 + kGm1 / (2 * kGamma));
  const double x_tail = x0 + (u_star - c_star_l) * t_end;
  const double x_contact = x0 + u_star * t_end;
  const double x_shock = x0 + shock_speed * t_end;
  const int cells = 200;
  for (FluxType t : kTypes) {
    const std::vector<Cons<double>> U = run_sod(t, cells, 250);  // CFL ~ 0.4
    const auto at = [&](double x) { return U[static_cast<size_t>(x * cells)]; };
    const Cons<double> left = at(0.5 * (x_tail + x_contact));
    const Cons<double> right = at(0.5 * (x_contact + x_shock));
    EXPECT_NEAR(left[0], rho_star_l, 0.03 * rho_star_l) << flux_name(t);
    EXPECT_NEAR(right[0], rho_star_r, 0.03 * rho_star_r) << flux_name(t);
    EXPECT_NEAR(pressure(left), p_star, 0.03 * p_star) << flux_name(t);
    EXPECT_NEAR(pressure(right), p_star, 0.03 * p_star) << flux_name(t);
    EXPECT_NEAR(right[1] / right[0], u_star, 0.03 * u_star) << flux_name(t);
    // The ends, which no wave has reached, keep their initial states.
    EXPECT_NEAR(U.front()[0], 1.0, 1e-12) << flux_name(t);
    EXPECT_NEAR(U.back()[0], 0.125, 1e-12) << flux_name(t);
  }
}
