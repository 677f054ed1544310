#pragma once
// Internal to the coupling module: the float block ILU(0) of the shifted first-order flow
// Jacobian A_ff - sigma I: real, or for complex sigma the block D-ILU (linalg::ShiftedBlockDilu:
// A's real off-diagonal blocks in float and complex<float> pivots, 800 bytes per cell against
// 1400 for complex ILU(0) factors; the same preconditioner on the face-neighbour stencil).
#include <algorithm>
#include <complex>
#include <utility>
#include <vector>

#include "aerohopf/core/error.hpp"
#include "aerohopf/coupling/aeroelastic_system.hpp"
#include "aerohopf/flow/euler_system.hpp"
#include "aerohopf/flow/jacobian.hpp"
#include "aerohopf/linalg/block_ilu.hpp"

namespace aerohopf::coupling::detail {

/// The first-order flow Jacobian of `sys` at w in float, on the pattern of ILU(fill) (explicit
/// zeros in the fill), for FlowShiftedIlu.
inline flow::FloatBlockMatrix first_order_flow_jacobian(const AeroelasticSystem& sys, const double* w, int fill) {
  flow::FloatBlockMatrix A(linalg::ilu_fill_pattern(flow::jacobian_pattern(sys.flow(), 1), fill));
  sys.flow_jacobian(w, 1, A);
  return A;
}

/// (A_ff - sigma I)^{-1} approximately, on complex vectors as (re, im) arrays.
class FlowShiftedIlu {
  static constexpr int kNv = flow::kNumVars;
  using Complex = std::complex<double>;

 public:
  /// From the first-order Jacobian in double or float (the factors are float either way); a
  /// float Jacobian passed as an rvalue is factored in its own storage, which it gives up (no
  /// copy of the Jacobian at any time).
  /// A singular pivot is reported with its cell of `flow`.
  /// With fill > 0, A must have the pattern of ILU(fill) (first_order_flow_jacobian); a complex
  /// shift is then factored by complex block ILU on it (ILU(fill) of A - sigma I), not D-ILU.
  template <class M>
  FlowShiftedIlu(M&& A, Complex sigma, const flow::EulerSystem& flow, int fill = 0)
      : complex_(sigma.imag() != 0.0), filled_(fill > 0) {
    try {
      if (!complex_) {
        real_.factor_shifted(std::forward<M>(A), static_cast<float>(sigma.real()));
        return;
      }
      if (filled_) {
        filled_ilu_.factor_shifted(A, std::complex<float>(sigma));
        scratch_.resize(static_cast<std::size_t>(kNv) * static_cast<std::size_t>(A.block_rows()));
        return;
      }
      complex_ilu_.factor(std::forward<M>(A), sigma);
    } catch (const linalg::SingularPivot& e) {
      fail("{} (A - ({:.6g} + {:.6g}i) I, the first-order flow Jacobian, at {})", e.what(), sigma.real(), sigma.imag(),
           flow.cell_name(static_cast<std::size_t>(e.row())));
    }
  }

  void solve(const double* r_re, const double* r_im, double* z_re, double* z_im) const {
    if (!complex_) {
      real_.solve(r_re, z_re);
      // A real right-hand side (the time integrators' preconditioner passes r_im = 0) needs one
      // triangular solve, not two.
      const std::size_t n = n_real();
      if (r_im && std::any_of(r_im, r_im + n, [](double v) { return v != 0.0; })) real_.solve(r_im, z_im);
      else std::fill(z_im, z_im + n, 0.0);
      return;
    }
    if (filled_) {
      for (std::size_t i = 0; i < scratch_.size(); ++i) scratch_[i] = Complex(r_re[i], r_im ? r_im[i] : 0.0);
      filled_ilu_.solve(scratch_.data(), scratch_.data());
      for (std::size_t i = 0; i < scratch_.size(); ++i) {
        z_re[i] = scratch_[i].real();
        z_im[i] = scratch_[i].imag();
      }
      return;
    }
    complex_ilu_.solve(r_re, r_im, z_re, z_im);
  }

 private:
  std::size_t n_real() const { return static_cast<std::size_t>(kNv) * static_cast<std::size_t>(real_.block_rows()); }
  bool complex_, filled_;
  linalg::BlockIlu0<kNv, float> real_;
  linalg::ShiftedBlockDilu<kNv> complex_ilu_;
  linalg::BlockIlu0<kNv, std::complex<float>> filled_ilu_;
  mutable std::vector<Complex> scratch_;  // solve()'s interleaved copy (filled_ only; not thread-safe)
};

}  // namespace aerohopf::coupling::detail
