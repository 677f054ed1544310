// The branch-point algebra, the extended (bordered) Hopf system of the continuation and its
// Newton-Krylov corrector (hopf_continuation_detail.hpp).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <complex>

#include "aerohopf/core/error.hpp"
#include "aerohopf/sundials/context.hpp"
#include "hopf_continuation_detail.hpp"

namespace aerohopf::stability::detail {

namespace {

namespace sun = aerohopf::sundials;

constexpr double fd_step = 6e-6;  // ~ eps^(1/3), as for the other parameter derivatives

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

double equilibrium_residual(const DynamicalSystem& sys, std::vector<double> p, const ContinuationOptions& o,
                            const Point& pt) {
  p[o.k_lambda] = pt.lambda;
  return detail::equilibrium_residual(sys, pt.w, std::move(p), o.k_mu, pt.mu);
}

}  // namespace

// P <- c P with the complex c that gives q^T P1 = 0, q^T P2 = 1 (the same eigenvector).
void normalise(const std::vector<double>& q, Point& pt) {
  const std::complex<double> z(dot(q, pt.P1), dot(q, pt.P2));
  AEROHOPF_CHECK(std::abs(z) > 0.0, "Hopf continuation: the eigenvector at lambda = {:.6g} is orthogonal to q",
                 pt.lambda);
  const std::complex<double> c = std::complex<double>(0.0, 1.0) / z;
  for (std::size_t i = 0; i < pt.P1.size(); ++i) {
    const std::complex<double> v = c * std::complex<double>(pt.P1[i], pt.P2[i]);
    pt.P1[i] = v.real();
    pt.P2[i] = v.imag();
  }
}

// The next corrector's q from the last point, as make_hopf_guess builds it from an eigenvector.
std::vector<double> fresh_q(const Point& pt) {
  RitzPair pair;
  pair.value = std::complex<double>(0.0, pt.omega);
  pair.vector.resize(static_cast<Eigen::Index>(pt.P1.size()));
  for (std::size_t i = 0; i < pt.P1.size(); ++i) {
    pair.vector[static_cast<Eigen::Index>(i)] = std::complex<double>(pt.P1[i], pt.P2[i]);
  }
  return make_hopf_guess(pair, pt.w, pt.mu).q;
}

// a + t (b - a) in every component, both P first normalised by q (so the result is, too).
Point lerp(Point a, Point b, double t, const std::vector<double>& q) {
  normalise(q, a);
  normalise(q, b);
  const auto mix = [t](double x, double y) { return x + t * (y - x); };
  using Pair = std::pair<std::vector<double>*, const std::vector<double>*>;
  for (const Pair& v : std::array<Pair, 3>{Pair{&a.w, &b.w}, Pair{&a.P1, &b.P1}, Pair{&a.P2, &b.P2}}) {
    for (std::size_t i = 0; i < v.first->size(); ++i) (*v.first)[i] = mix((*v.first)[i], (*v.second)[i]);
  }
  a.lambda = mix(a.lambda, b.lambda);
  a.mu = mix(a.mu, b.mu);
  a.omega = mix(a.omega, b.omega);
  return a;
}

// col = dR_A/dp_border at x by central differences, cached on x.
void Extended::border_column(const double* x) {
  if (!col_x_.empty() && std::equal(x, x + n_ + 1, col_x_.begin())) return;
  const double pb = x[n_], h = fd_step * (1.0 + std::abs(pb));
  op_.set_param(roles_.k_border, pb + h);
  op_.residual(x, t_.data());
  op_.set_param(roles_.k_border, pb - h);
  op_.residual(x, f_.data());
  op_.set_param(roles_.k_border, pb);
  for (std::size_t i = 0; i < n_; ++i) col_[i] = (t_[i] - f_[i]) / (2.0 * h);
  for (std::size_t i = 0; i < extra_.size(); ++i) col_[i] += extra_[i];
  col_x_.assign(x, x + n_ + 1);
}

void Extended::setup(const double* x) {
  border_column(x);
  op_.set_param(roles_.k_border, x[n_]);
  try {
    op_.setup(x);
  } catch (const Error&) {
    // At an exact Hopf point (the converged start; a predictor on the branch when A does not
    // depend on the border parameter) A - i omega I is singular. Factored at omega (1 + 1e-7)
    // it is still a near-exact preconditioner, and the bordered system itself is regular.
    std::vector<double> xs(x, x + n_ + 1);
    xs[n_ - 1] += 1e-7 * (1.0 + std::abs(xs[n_ - 1]));
    op_.setup(xs.data());
  }
  border_solve(x);
  double az = 0.0, mag = std::abs(a_[n_]);
  for (std::size_t i = 0; i < n_; ++i) {
    az += a_[i] * zc_[i];
    mag += std::abs(a_[i] * zc_[i]);
  }
  denom_ = a_[n_] - az;
  if (!(std::abs(denom_) > 1e-12 * mag)) {
    fail(
        "Hopf continuation: the bordered preconditioner is singular at lambda = {:.6g}, mu = {:.6g} (the constraint "
        "row is tangent to the branch: |denominator| = {:.1e})",
        x[index(0)], x[index(1)], std::abs(denom_));
  }
}

// zc = M^{-1} col (detail::solve_parameter_column, with the full form's equilibrium direction).
void Extended::border_solve(const double* x) {
  std::vector<double> p = p_;
  p[roles_.k_border] = x[n_];
  detail::solve_parameter_column(
      direction_, x, n_state_, p, roles_.k_border, n_, col_.data(), zc_.data(),
      [&](const double* v, double* out) { op_.jacobian_times(x, v, out); },
      [&](const double* r, double* z) { op_.precondition(r, z); });
}

// z = [M, col; a_u^T, a_b]^{-1} r by block elimination with z_c = M^{-1} col.
void Extended::precondition(const double* r, double* z) {
  op_.precondition(r, z);
  double az = 0.0;
  for (std::size_t i = 0; i < n_; ++i) az += a_[i] * z[i];
  const double db = (r[n_] - az) / denom_;
  for (std::size_t i = 0; i < n_; ++i) z[i] -= zc_[i] * db;
  z[n_] = db;
}

// The checks of solve_hopf: omega away from 0 (reported positive), reduced form on equilibrium.
std::string verify(const DynamicalSystem& sys, const std::vector<double>& p, const ContinuationOptions& o, Point& pt) {
  if (!(std::abs(pt.omega) > o.hopf.min_omega)) {
    return fmt::format("converged to omega = {:.3g}: a real eigenvalue (a fold or Bogdanov-Takens point)", pt.omega);
  }
  if (pt.omega < 0.0) {
    pt.omega = -pt.omega;
    for (double& v : pt.P2) v = -v;
  }
  if (o.hopf.form == HopfForm::Reduced) {
    const double e = equilibrium_residual(sys, p, o, pt);
    if (e > o.hopf.equilibrium_tol) {
      return fmt::format(
          "||R(w0)||_inf = {:.2e} > {:.1e} at lambda = {:.6g}, mu = {:.6g}: w0 is not an equilibrium "
          "there; use HopfForm::Full",
          e, o.hopf.equilibrium_tol, pt.lambda, pt.mu);
    }
  }
  return {};
}

NewtonOptions extended_newton(NewtonOptions no, std::size_t n_op) {
  for (auto* v : {&no.u_scale, &no.f_scale}) {
    if (v->size() == n_op) v->push_back(1.0);  // the border parameter
  }
  return no;
}

// Newton from x on the extended system; never throws for a failed solve.
Outcome correct(const DynamicalSystem& sys, const std::vector<double>& p, const ContinuationOptions& o, Extended& ex,
                std::vector<double> x) {
  Outcome out;
  try {
    NewtonProblem prob;
    prob.residual = [&](const double* u, double* f) { ex.residual(u, f); };
    prob.jacobian_times = [&](const double* u, const double* v, double* jv) { ex.jacobian_times(u, v, jv); };
    prob.setup = [&](const double* u) { ex.setup(u); };
    prob.precondition = [&](const double*, const double* r, double* z) { ex.precondition(r, z); };
    sun::Context ctx;
    // Past stalls as the Hopf solver's Newton (Isogai 33 x 17 near the sharp minimum at M 0.8839:
    // correctors stopped at 1.1e-10 to 9e-10 on a step below step_tol, with 1e-10 asked).
    const NewtonResult nr = newton_krylov_past_stalls(ctx, x, prob, extended_newton(o.hopf.newton, ex.size() - 1));
    out.pt = ex.unpack(x);
    out.pt.newton_steps = nr.iterations;
    out.pt.linear_iterations = nr.linear_iterations;
    out.why = nr.converged ? verify(sys, p, o, out.pt) : nr.message;
    out.ok = nr.converged && out.why.empty();
  } catch (const Error& e) {
    out.why = e.what();
  }
  return out;
}

}  // namespace aerohopf::stability::detail
