#pragma once
// Roe's approximate Riemann solver for the convective flux through a moving face, with Harten's
// entropy fix on the acoustic waves, or (the smooth variant) with every wave speed's modulus
// smoothed. The ALE Jacobian is A.n - vf I: the same eigenvectors as on a fixed face, eigenvalues
// shifted by the face speed. Header-only template on the scalar.
#include <array>
#include <cmath>

#include "aerohopf/core/dual.hpp"
#include "aerohopf/flow/gas.hpp"

namespace aerohopf::flow {

/// Roe flux through the moving face f: F = (F_ALE(UL) + F_ALE(UR))/2 - |S|/2 sum_k |lam_k|
/// alpha_k r_k, lam = (w - c, w, w, w, w + c) with w = u.n - q/|S| at the Roe average; on the
/// acoustic waves |lam| -> (lam^2 + d^2)/(2d) for |lam| < d = entropy_fix (|w| + c).
///
/// smooth: on every wave |lam| -> sqrt(lam^2 + d^2) with d = entropy_fix c. The flux is then
/// infinitely differentiable in UL and UR: no switch where a wave speed changes sign (a sonic
/// point, or w = 0 where the flow runs along the face), and none at |lam| = d. Harten's fix and
/// Osher's path are only once differentiable there, so the Jacobian A(w) of a residual built on
/// them has corners in w, and so does a Hopf curve, which is defined through A(w).
/// Kept whole: one formula, from the Roe average through the wave strengths to the upwind sum.
template <class T, class G>
Cons<T> roe_flux(const Cons<T>& UL, const Cons<T>& UR, const FaceGeomT<G>& f, double entropy_fix = 0.1,
                 bool smooth = false) {
  using std::abs;
  using std::sqrt;
  constexpr double gm1 = kGamma - 1.0;
  const G area = sqrt(f.S[0] * f.S[0] + f.S[1] * f.S[1] + f.S[2] * f.S[2]);
  const G n[3] = {f.S[0] / area, f.S[1] / area, f.S[2] / area};
  const G vf = f.q / area;

  const T pL = pressure(UL);
  const T pR = pressure(UR);
  const std::array<T, 3> uL = {UL[1] / UL[0], UL[2] / UL[0], UL[3] / UL[0]};
  const std::array<T, 3> uR = {UR[1] / UR[0], UR[2] / UR[0], UR[3] / UR[0]};
  const T sL = sqrt(UL[0]);
  const T sR = sqrt(UR[0]);
  const T wgt_l = sL / (sL + sR);
  const T wgt_r = sR / (sL + sR);
  std::array<T, 3> u;  // Roe-averaged (absolute) velocity
  for (int d = 0; d < 3; ++d) u[d] = wgt_l * uL[d] + wgt_r * uR[d];
  const T H = wgt_l * (UL[4] + pL) / UL[0] + wgt_r * (UR[4] + pR) / UR[0];
  const T rho = sL * sR;
  const T q2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  const T c = sqrt(gm1 * (H - 0.5 * q2));  // Galilean invariant: same in the face frame
  const T un = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
  const T w = un - vf;

  const T dp = pR - pL;
  const T drho = UR[0] - UL[0];
  const std::array<T, 3> du = {uR[0] - uL[0], uR[1] - uL[1], uR[2] - uL[2]};
  const T dun = du[0] * n[0] + du[1] * n[1] + du[2] * n[2];
  const T a_minus = (dp - rho * c * dun) / (2.0 * c * c);
  const T a_plus = (dp + rho * c * dun) / (2.0 * c * c);
  const T a_entropy = drho - dp / (c * c);

  // Harten's fix keeps the acoustic dissipation from vanishing at sonic points, which would
  // let an expansion shock through.
  T l_minus, l_plus, l_0;
  if (smooth) {
    const T d2 = (entropy_fix * entropy_fix) * (c * c);
    const auto modulus = [&](const T& lam) { return T(sqrt(lam * lam + d2)); };
    l_minus = modulus(w - c);
    l_plus = modulus(w + c);
    l_0 = modulus(w);
  } else {
    const T delta = entropy_fix * (abs(w) + c);
    const auto fixed = [&](const T& lam) {
      const T a = abs(lam);
      return a < delta ? T((lam * lam + delta * delta) / (2.0 * delta)) : a;
    };
    l_minus = fixed(w - c);
    l_plus = fixed(w + c);
    l_0 = abs(w);
  }

  // Shear waves: the tangential velocity jump, carried at speed w like the entropy wave.
  const std::array<T, 3> dut = {du[0] - dun * n[0], du[1] - dun * n[1], du[2] - dun * n[2]};
  const T u_dut = u[0] * dut[0] + u[1] * dut[1] + u[2] * dut[2];

  const T m_minus = l_minus * a_minus;
  const T m_plus = l_plus * a_plus;
  const T m_0 = l_0 * a_entropy;
  Cons<T> D;
  D[0] = m_minus + m_plus + m_0;
  for (int d = 0; d < 3; ++d)
    D[1 + d] = m_minus * (u[d] - c * n[d]) + m_plus * (u[d] + c * n[d]) + m_0 * u[d] + l_0 * rho * dut[d];
  D[4] = m_minus * (H - c * un) + m_plus * (H + c * un) + m_0 * (0.5 * q2) + l_0 * rho * u_dut;

  const Cons<T> FL = physical_flux(UL, f);
  const Cons<T> FR = physical_flux(UR, f);
  Cons<T> F;
  for (int k = 0; k < kNumVars; ++k) F[k] = 0.5 * (FL[k] + FR[k]) - 0.5 * area * D[k];
  return F;
}

}  // namespace aerohopf::flow
