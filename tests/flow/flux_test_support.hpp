#pragma once
// What the flux tests share (test_fluxes.cpp, the fluxes' properties; test_flux_derivatives.cpp,
// their Jacobians and smoothness): states from primitives, random states and moving faces, and
// flux differences.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "aerohopf/flow/face_flux.hpp"
#include "aerohopf/flow/flux.hpp"

namespace flux_test {

using namespace aerohopf::flow;

inline constexpr double kGm1 = kGamma - 1.0;
inline constexpr FluxType kTypes[] = {FluxType::Osher, FluxType::Roe, FluxType::RoeSmooth};
/// The fluxes whose dissipation vanishes with a wave speed: exactly upwind where the flow is
/// supersonic, and no mass through a stationary contact. The smooth Roe flux keeps a dissipation
/// of order entropy_fix^2 c on every wave (RoeSmoothFlux tests).
inline constexpr FluxType kSharpTypes[] = {FluxType::Osher, FluxType::Roe};

using Vec3 = std::array<double, 3>;

inline Cons<double> state(double rho, const Vec3& u, double p) {
  const double ke = 0.5 * rho * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  return {rho, rho * u[0], rho * u[1], rho * u[2], p / kGm1 + ke};
}

inline Vec3 velocity(const Cons<double>& U) { return {U[1] / U[0], U[2] / U[0], U[3] / U[0]}; }
inline double sound_speed(const Cons<double>& U) { return std::sqrt(kGamma * pressure(U) / U[0]); }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

inline double max_abs(const Cons<double>& a) {
  double m = 0.0;
  for (double x : a) m = std::max(m, std::abs(x));
  return m;
}

/// max_k |a_k - b_k| / max_k |b_k|.
inline double rel_diff(const Cons<double>& a, const Cons<double>& b) {
  double m = 0.0;
  for (int k = 0; k < kNumVars; ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m / max_abs(b);
}

struct Rng {
  std::mt19937_64 gen;
  explicit Rng(unsigned seed) : gen(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen); }
  Vec3 unit() {
    std::normal_distribution<double> g(0.0, 1.0);
    Vec3 v{g(gen), g(gen), g(gen)};
    const double r = std::sqrt(dot(v, v));
    return {v[0] / r, v[1] / r, v[2] / r};
  }
  /// rho in [0.3, 3], |u| up to 2.5, p in [0.2, 5].
  Cons<double> physical_state() {
    const Vec3 d = unit();
    const double s = uniform(0.0, 2.5);
    return state(uniform(0.3, 3.0), {s * d[0], s * d[1], s * d[2]}, uniform(0.2, 5.0));
  }
  /// Area in [0.2, 3], face normal speed in [-1, 1].
  FaceGeom moving_face() {
    const Vec3 n = unit();
    const double a = uniform(0.2, 3.0);
    FaceGeom f;
    for (int d = 0; d < 3; ++d) f.S[d] = a * n[d];
    f.q = uniform(-1.0, 1.0) * a;
    return f;
  }
};

inline Vec3 unit_normal(const FaceGeom& f) {
  const double a = std::sqrt(f.S[0] * f.S[0] + f.S[1] * f.S[1] + f.S[2] * f.S[2]);
  return {f.S[0] / a, f.S[1] / a, f.S[2] / a};
}
inline double face_speed(const FaceGeom& f) {
  return f.q / std::sqrt(f.S[0] * f.S[0] + f.S[1] * f.S[1] + f.S[2] * f.S[2]);
}

/// A state whose velocity relative to the face is `mach` sound speeds along n, plus a random
/// tangential velocity of up to 0.5.
inline Cons<double> state_with_normal_mach(Rng& rng, const FaceGeom& f, double rho, double p, double mach) {
  const Vec3 n = unit_normal(f);
  const double c = std::sqrt(kGamma * p / rho);
  Vec3 t = rng.unit();
  const double tn = dot(t, n);
  const double ts = rng.uniform(0.0, 0.5);
  Vec3 u;
  for (int d = 0; d < 3; ++d) u[d] = (face_speed(f) + mach * c) * n[d] + ts * (t[d] - tn * n[d]);
  return state(rho, u, p);
}

/// rho, p in [0.5, 2] and a relative normal Mach number sign * [mach_lo, mach_hi], drawn in
/// that order (not as function arguments, whose evaluation order is unspecified).
inline Cons<double> random_mach_state(Rng& rng, const FaceGeom& f, double sign, double mach_lo, double mach_hi) {
  const double rho = rng.uniform(0.5, 2.0);
  const double p = rng.uniform(0.5, 2.0);
  const double mach = sign * rng.uniform(mach_lo, mach_hi);
  return state_with_normal_mach(rng, f, rho, p, mach);
}

inline Cons<double> flux_of(FluxType t, const Cons<double>& UL, const Cons<double>& UR, const FaceGeom& f) {
  return numerical_flux(t, UL, UR, f);
}

}  // namespace flux_test
