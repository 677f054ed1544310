#pragma once
// Internal: the Hopf system R_A of hopf_system.hpp as the residual, Newton-matrix product and
// bordered preconditioner that newton_krylov needs. Unknown layout: [w (full form only), P1, P2,
// mu, omega]. Not installed: only solve_hopf uses it.
#include <complex>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "aerohopf/stability/hopf_system.hpp"

namespace aerohopf::stability::detail {

/// z ~ J^{-1} c for a parameter column c = dR/dp_k: M^{-1} c, or with d ~ dw/dp_k from `direction`
/// (at w, p; J d ~ -c) -d + M^{-1} (c + J d), exact along d whatever the approximate inverse M is.
/// d has n_state entries (the state's), zero-padded to the n of J and M.
void solve_parameter_column(const EquilibriumDirection& direction, const double* w, std::size_t n_state,
                            const std::vector<double>& p, std::size_t k, std::size_t n, const double* c, double* z,
                            const std::function<void(const double*, double*)>& J,
                            const std::function<void(const double*, double*)>& M);

class HopfOperator {
 public:
  /// borrow: view guess.q and guess.w instead of copying them (guess must then outlive this).
  HopfOperator(const DynamicalSystem& sys, std::vector<double> p, const HopfGuess& guess, const HopfOptions& o,
               JacobianLevel level, bool borrow = false);
  std::size_t size() const { return off_p1_ + 2 * n_ + 2; }
  /// The full form: w is an unknown (the first n entries of u).
  bool full() const { return full_; }
  /// Packs a guess into the unknown vector.
  std::vector<double> pack(const HopfGuess& g) const;
  /// Copies mu, omega, P1, P2 and w out of an unknown vector.
  void unpack(const std::vector<double>& u, HopfResult& r) const;

  /// Sets a fixed parameter p[k] (k != k_mu), e.g. the continuation parameter; the cached
  /// linearisation is dropped when the value changes. The preconditioner keeps its setup point.
  void set_param(std::size_t k, double value);
  /// The current value of p[k] (for k_mu: the mu of the last state seen).
  double param(std::size_t k) const { return p_.at(k); }

  /// f = R_A(u) (Eq. 17-18).
  void residual(const double* u, double* f);
  /// jv = R_A'(u) v (Eq. 19), the (AP)_w and (AP)_mu blocks by central differences of A x.
  void jacobian_times(const double* u, const double* v, double* jv);
  /// Factors the shifted solvers at the current (w, mu, i omega) and the bordering columns.
  void setup(const double* u);
  /// z ~ R_A'^{-1} r by block elimination: the equilibrium rows with A^{-1} (full form), then the
  /// eigenvector rows with M = A - i omega I (real form), bordered by the (mu, omega) columns
  /// and a 2x2 Schur system for (dmu, domega) from the rows q^T P1, q^T P2. The reduced form's
  /// is exact when the shifted solvers are exact and the setup point is the current iterate; the
  /// full form's leaves out the eigenvector rows' coupling to dw, (AP)_w dw (block triangular
  /// becomes block diagonal but for the mu column). The reduced form allows z == r.
  void precondition(const double* r, double* z);
  /// d1 + i d2 = (A P)_w dw at u: the eigenvector rows' change as w moves by dw (central
  /// differences of A P), e.g. along an equilibrium that moves with a parameter.
  void state_derivative(const double* u, const double* dw, double* d1, double* d2) { d_ap_dw(state(u), dw, d1, d2); }
  /// Adds d1 + i d2 to the mu column (A P)_mu of the product and the preconditioner from the next
  /// linearisation on: e.g. (A P)_w dw/dmu, the change through an equilibrium that moves with mu.
  void add_to_mu_column(std::vector<double> d1, std::vector<double> d2) {
    extra1_ = std::move(d1);
    extra2_ = std::move(d2);
    lin_valid_ = false;
  }

 private:
  using Complex = std::complex<double>;
  struct State {  // a view of u with p(mu)
    const double *w, *p1, *p2;
    double mu, omega;
  };
  State state(const double* u);
  void linearise(const double* u);  // (AP1)_mu, (AP2)_mu, R_mu at u, cached
  void d_ap_dw(const State& s, const double* dw, double* d1, double* d2);
  void mu_column_solve(const State& s);  // dw_mu_ (full form, setup)

  const DynamicalSystem& sys_;
  std::vector<double> p_;
  std::vector<double> q_store_, w0_store_;  // the copies, unless borrowed (declared before the views)
  const std::vector<double>& q_;
  const std::vector<double>& w0_;
  std::size_t k_, n_, off_p1_;
  bool full_;
  JacobianLevel level_;
  EquilibriumDirection direction_;  ///< full form: for the mu column
  // Memory: the reduced form keeps 8 vectors of n (the two (AP)_mu, the two bordering columns as
  // real and imaginary parts, two scratch) plus q and w0 unless borrowed; the full form 6 more, and
  // 3 for d_ap_dw's scratch once it is used (full form, state_derivative).
  std::uint64_t lin_hash_ = 0;  ///< fingerprint of the u linearised at (not a copy of it)
  std::vector<double> ap1_mu_, ap2_mu_, r_mu_, t1_, t2_;
  std::vector<double> extra1_, extra2_;  ///< added to ap1_mu_, ap2_mu_ (add_to_mu_column)
  bool lin_valid_ = false;
  // preconditioner, frozen at the setup point
  std::unique_ptr<ShiftedSolver> m_, a0_;
  std::vector<double> dw_mu_;
  std::vector<double> re_,
      im_;  ///< full form: the mu column's right-hand side (setup); im_ the zero imaginary part of A^{-1} r_w
  std::vector<double> zr_, zi_;               ///< scratch: a shifted solve's result
  std::vector<double> fd_w_, fd_m1_, fd_m2_;  ///< scratch of d_ap_dw (the perturbed state, A P at w - h dw)
  std::vector<double> z_mu_re_, z_mu_im_, z_om_re_, z_om_im_;  ///< the bordering columns M^{-1} b_mu, M^{-1} b_om
  double s_inv_[2][2] = {{0, 0}, {0, 0}};
};

/// ||R(w, p with p[k] = mu)||_inf: how far w is from an equilibrium.
double equilibrium_residual(const DynamicalSystem& sys, const std::vector<double>& w, std::vector<double> p,
                            std::size_t k, double mu);

}  // namespace aerohopf::stability::detail
