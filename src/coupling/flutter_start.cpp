// The structure-reduced (p-k) start of the aeroelastic Hopf solve: the p-k eigenvalues on the
// tabulated aerodynamic transfer matrix (aero_transfer.cpp), the sweep in the Hopf parameter and
// the crossing search, refined with H evaluated directly.
#include "aerohopf/coupling/flutter_start.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "aerohopf/core/error.hpp"

namespace aerohopf::coupling {

namespace {

using Complex = std::complex<double>;

/// The eigenpair of T = Js + F H nearest `near` (only among Im > 0 if `upper`), into e.lambda and
/// e.xs (unit norm); false, with e.message naming `what`, if there is none.
bool nearest_eigenpair(const Eigen::MatrixXd& Js, const Eigen::MatrixXd& F, const Eigen::MatrixXcd& H, Complex near,
                       bool upper, const std::string& what, PkEigenvalue& e) {
  const Eigen::MatrixXcd T = Js.cast<Complex>() + F.cast<Complex>() * H;
  const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> es(T, true);
  if (es.info() != Eigen::Success) {
    e.message = fmt::format("the {} x {} eigenproblem of {} failed", T.rows(), T.rows(), what);
    return false;
  }
  Eigen::Index best = -1;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const Complex l = es.eigenvalues()[i];
    if ((!upper || l.imag() > 0.0) && (best < 0 || std::abs(l - near) < std::abs(es.eigenvalues()[best] - near)))
      best = i;
  }
  if (best < 0) {
    e.message = fmt::format("{} has no eigenvalue with Im > 0", what);
    return false;
  }
  e.lambda = es.eigenvalues()[best];
  e.xs = es.eigenvectors().col(best).normalized();
  return true;
}

/// The eigenvalue of T(i omega) = Js + F H(i omega) with Im > 0 nearest `near` (and its vector).
bool nearest_eigenvalue(const AeroTransfer& H, const Eigen::MatrixXd& Js, const Eigen::MatrixXd& F, double omega,
                        Complex near, PkEigenvalue& e) {
  return nearest_eigenpair(Js, F, H.at(omega), near, true, fmt::format("T(i {:.6g})", omega), e);
}

/// J_s(r) and F(mu) = [0; mu M^{-1}] at the parameters p.
std::pair<Eigen::MatrixXd, Eigen::MatrixXd> structure_matrices(const AeroelasticDynamics& dyn,
                                                               const std::vector<double>& p) {
  return {dyn.structure_state_jacobian(AeroelasticDynamics::speed_ratio(p)), dyn.system().model().force_jacobian(p[0])};
}

}  // namespace

PkEigenvalue pk_eigenvalue(const AeroTransfer& H, const Eigen::MatrixXd& Js, const Eigen::MatrixXd& F,
                           double omega_start, const PkOptions& o) {
  PkEigenvalue e;
  const auto in_range = [&](double w) {
    if (w >= H.omega_min() && w <= H.omega_max()) return true;
    e.message = fmt::format("the branch leaves the tabulated frequencies [{:.6g}, {:.6g}] (omega = {:.6g}); widen them",
                            H.omega_min(), H.omega_max(), w);
    return false;
  };
  double w0 = std::clamp(omega_start, H.omega_min(), H.omega_max());
  if (!nearest_eigenvalue(H, Js, F, w0, Complex(0.0, omega_start), e)) return e;
  double f0 = e.lambda.imag() - w0;
  const auto done = [&](double f, double w) { return std::abs(f) <= o.tol * std::max(1.0, w); };
  if (done(f0, w0)) {
    e.converged = true;
    return e;
  }
  double w1 = e.lambda.imag();  // one fixed-point step, then secant
  for (int it = 0; it < o.max_iters; ++it) {
    if (!in_range(w1)) return e;
    if (!nearest_eigenvalue(H, Js, F, w1, e.lambda, e)) return e;
    const double f1 = e.lambda.imag() - w1;
    if (done(f1, w1)) {
      e.converged = true;
      e.message.clear();
      return e;
    }
    const double w2 = f1 != f0 ? w1 - f1 * (w1 - w0) / (f1 - f0) : e.lambda.imag();
    w0 = w1;
    f0 = f1;
    w1 = w2;
  }
  e.message =
      fmt::format("the frequency did not match in {} secant steps (Im lambda - omega = {:.2e} at omega = {:.6g})",
                  o.max_iters, e.lambda.imag() - w0, w0);
  return e;
}

namespace {

/// With H frozen at `Hs`: the parameter x (from x) at which the eigenvalue of
/// T(x) = Js(r) + F(mu) Hs nearest e.lambda has Re = 0, by the secant method.
bool frozen_crossing(const AeroelasticDynamics& dyn, const Eigen::MatrixXcd& Hs, std::vector<double> p, std::size_t k,
                     double& x, PkEigenvalue& e) {
  const auto eig_at = [&](double v) {
    p[k] = v;
    const auto [Js, F] = structure_matrices(dyn, p);
    nearest_eigenpair(Js, F, Hs, e.lambda, false, "T with H frozen", e);  // never fails: any eigenvalue will do
    return e.lambda.real();
  };
  double x0 = x, f0 = eig_at(x0), x1 = x * (1.0 + 1e-3), f1 = eig_at(x1);
  for (int it = 0; it < 60; ++it) {
    if (f1 == f0) break;
    const double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
    if (!(x2 > 0.0)) return false;
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = eig_at(x1);
    if (std::abs(f1) <= 1e-14 * std::max(1.0, std::abs(e.lambda)) || std::abs(x1 - x0) <= 1e-14 * std::abs(x1)) break;
  }
  x = x1;
  return std::abs(f1) <= 1e-9 * std::max(1.0, std::abs(e.lambda));
}

/// Removes the interpolation error from the crossing (x, e): the secant method on
/// g(omega) = Im lambda - omega, each g from H(i omega) evaluated directly and frozen.
void refine_crossing(const AeroelasticDynamics& dyn, const AeroTransfer& H, const std::vector<double>& p, std::size_t k,
                     const PkOptions& o, double& x, PkEigenvalue& e, int& evaluations) {
  double w0 = e.lambda.imag(), g0 = 0.0, w1 = w0;
  for (evaluations = 0; evaluations < o.refine_evaluations;) {
    PkEigenvalue trial = e;
    double xt = x;
    // Every evaluation to the direct tolerance: the first to the table's instead (1e-6) corrupted
    // the secant's slope (AGARD medium: mismatches 2.7e-4, 1.0e-4, 3.7e-5 against 3.4e-4, 4.8e-5,
    // 2.2e-9) and cost more than it saved.
    const Eigen::MatrixXcd Hs = H.evaluate(w1);
    ++evaluations;
    if (!frozen_crossing(dyn, Hs, p, k, xt, trial)) return;  // keep the last good crossing
    const double g1 = trial.lambda.imag() - w1;
    if (o.refine_progress) o.refine_progress(evaluations, w1, std::abs(g1) / w1);
    x = xt;
    e = trial;
    if (std::abs(g1) <= o.refine_tol * w1) return;
    const double w2 = evaluations == 1 || g1 == g0 ? trial.lambda.imag() : w1 - g1 * (w1 - w0) / (g1 - g0);
    w0 = w1;
    g0 = g1;
    w1 = w2;
  }
}

// The first branch whose Re lambda changes sign (either way) from prev to pt, and t_first, where
// in the interval its linear interpolation crosses; -1 (t_first unchanged) if none.
int first_crossing(const PkSweepPoint& prev, const PkSweepPoint& pt, std::size_t branches, double& t_first) {
  int branch = -1;
  for (std::size_t b = 0; b < branches; ++b) {
    const auto &e0 = prev.branches[b], &e1 = pt.branches[b];
    if (!e0.converged || !e1.converged || (e0.lambda.real() < 0.0) == (e1.lambda.real() < 0.0)) continue;
    const double t = -e0.lambda.real() / (e1.lambda.real() - e0.lambda.real());
    if (t < t_first) {
      t_first = t;
      branch = static_cast<int>(b);
    }
  }
  return branch;
}

// Illinois regula falsi on Re lambda(v) of branch b between the sweep points prev and pt: x and e
// (on entry the end nearer the crossing, t_first < 0.5: prev) become the crossing and its
// eigenvalue, p[k] the last value tried; false, with why, if an eigenvalue does not converge.
bool illinois_crossing(const AeroelasticDynamics& dyn, const AeroTransfer& H, std::vector<double>& p, std::size_t k,
                       const PkOptions& o, const PkSweepPoint& prev, const PkSweepPoint& pt, std::size_t b,
                       double t_first, double& x, PkEigenvalue& e, std::string& why) {
  double x0 = prev.value, f0 = prev.branches[b].lambda.real(), x1 = pt.value, f1 = pt.branches[b].lambda.real();
  double omega = t_first < 0.5 ? prev.branches[b].lambda.imag() : pt.branches[b].lambda.imag();
  for (int it = 0; it < 100 && std::abs(e.lambda.real()) > 1e-13 && std::abs(x1 - x0) > 1e-13 * std::abs(x1); ++it) {
    x = x1 - f1 * (x1 - x0) / (f1 - f0);
    p[k] = x;
    const auto [Js, F] = structure_matrices(dyn, p);
    e = pk_eigenvalue(H, Js, F, omega, o);
    if (!e.converged) {
      why =
          fmt::format("refining the crossing of branch {} at {} = {:.8g}: {}", b + 1, dyn.param_name(k), x, e.message);
      return false;
    }
    omega = e.lambda.imag();
    const double f = e.lambda.real();
    if ((f < 0.0) != (f1 < 0.0)) {
      x0 = x1;
      f0 = f1;
    } else {
      f0 *= 0.5;
    }
    x1 = x;
    f1 = f;
  }
  return true;
}

// The Hopf guess at the crossing (x, e): [x_f; x_s] with the flow's response to the structural
// eigenvector, about w0.
stability::HopfGuess pk_hopf_guess(const AeroelasticDynamics& dyn, const AeroTransfer& H, const PkEigenvalue& e,
                                   const std::vector<double>& w0, double x) {
  const Eigen::VectorXcd xf = H.flow_response(e.lambda.imag(), e.xs);
  stability::RitzPair pair;
  pair.value = e.lambda;
  pair.vector.resize(static_cast<Eigen::Index>(dyn.size()));
  pair.vector << xf, e.xs;
  pair.vector.normalize();
  return stability::make_hopf_guess(pair, w0, x);
}

}  // namespace

PkStart pk_hopf_start(const AeroelasticDynamics& dyn, const AeroTransfer& H, const std::vector<double>& w0,
                      std::vector<double> p, std::size_t k, const std::vector<double>& values, const PkOptions& o,
                      const std::function<void(const PkSweepPoint&)>& progress) {
  AEROHOPF_CHECK(values.size() >= 2, "a p-k sweep needs at least two parameter values, got {}", values.size());
  AEROHOPF_CHECK(k < p.size(), "parameter index {} out of range ({} parameters)", k, p.size());
  AEROHOPF_CHECK(w0.size() == dyn.size(), "pk_hopf_start: w0 has {} values, the system {}", w0.size(), dyn.size());
  const auto& model = dyn.system().model();
  const Eigen::VectorXd wn = model.natural_frequencies();
  const auto at = [&](double v, const std::vector<double>& starts) {
    p[k] = v;
    const auto [Js, F] = structure_matrices(dyn, p);
    PkSweepPoint pt;
    pt.value = v;
    for (std::size_t b = 0; b < starts.size(); ++b) {
      pt.branches.push_back(pk_eigenvalue(H, Js, F, starts[b], o));
      const auto& e = pt.branches.back();
      if (e.converged &&
          (pt.critical < 0 || e.lambda.real() > pt.branches[static_cast<std::size_t>(pt.critical)].lambda.real()))
        pt.critical = static_cast<int>(b);
    }
    return pt;
  };
  PkStart out;
  std::vector<double> starts;
  for (Eigen::Index b = 0; b < wn.size(); ++b)
    if (wn[b] > 0.0) starts.push_back(wn[b] / AeroelasticDynamics::speed_ratio(p));
  AEROHOPF_CHECK(!starts.empty(), "pk_hopf_start: the structure has no oscillatory mode");
  for (std::size_t i = 0; i < values.size(); ++i) {
    out.sweep.push_back(at(values[i], starts));
    const PkSweepPoint& pt = out.sweep.back();
    if (progress) progress(pt);
    for (std::size_t b = 0; b < starts.size(); ++b)
      if (pt.branches[b].converged) starts[b] = pt.branches[b].lambda.imag();
    if (i == 0) continue;
    const PkSweepPoint& prev = out.sweep[i - 1];
    double t_first = 2.0;
    out.branch = first_crossing(prev, pt, starts.size(), t_first);
    if (out.branch < 0) continue;
    const std::size_t b = static_cast<std::size_t>(out.branch);
    PkEigenvalue e = t_first < 0.5 ? prev.branches[b] : pt.branches[b];
    double x = t_first < 0.5 ? prev.value : pt.value;
    if (!illinois_crossing(dyn, H, p, k, o, prev, pt, b, t_first, x, e, out.message)) return out;
    out.interpolated_value = x;
    out.interpolated_omega = e.lambda.imag();
    if (o.refine_evaluations > 0) refine_crossing(dyn, H, p, k, o, x, e, out.refine_evaluations);
    out.guess = pk_hopf_guess(dyn, H, e, w0, x);
    out.found = true;
    return out;
  }
  const auto crit = [&](const PkSweepPoint& pt) {
    return pt.critical < 0 ? std::string("none converged")
                           : fmt::format("{:.3e}", pt.branches[static_cast<std::size_t>(pt.critical)].lambda.real());
  };
  out.message = fmt::format(
      "the critical eigenvalue does not cross the imaginary axis: no branch's Re lambda changes "
      "sign for {} in [{:.6g}, {:.6g}] (critical Re lambda from {} to {}); widen the sweep",
      dyn.param_name(k), values.front(), values.back(), crit(out.sweep.front()), crit(out.sweep.back()));
  return out;
}

}  // namespace aerohopf::coupling
