// solve_hopf: the attempt ladder around newton_krylov on the HopfOperator (full Newton with the
// configured preconditioner; then line search with the exact shifted solver refreshed every
// step at the current omega), with the checks that keep a wrong answer from passing as a Hopf
// point (reduced form off equilibrium, omega -> 0). Also make_hopf_guess.
#include <Eigen/Core>
#include <cmath>

#include <kinsol/kinsol.h>

#include "aerohopf/core/error.hpp"
#include "aerohopf/core/resources.hpp"
#include "aerohopf/stability/hopf_system.hpp"
#include "hopf_operator.hpp"

namespace aerohopf::stability {

namespace sun = aerohopf::sundials;

namespace detail {

double equilibrium_residual(const DynamicalSystem& sys, const std::vector<double>& w, std::vector<double> p,
                            std::size_t k, double mu) {
  p[k] = mu;
  std::vector<double> f(sys.size());
  sys.rhs(w.data(), p, f.data());
  double m = 0.0;
  for (double x : f) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace detail

HopfGuess make_hopf_guess(const RitzPair& pair, std::vector<double> w, double mu) {
  AEROHOPF_CHECK(pair.value.imag() > 0.0, "make_hopf_guess: eigenvalue {} + {}i needs Im > 0", pair.value.real(),
                 pair.value.imag());
  AEROHOPF_CHECK(static_cast<std::size_t>(pair.vector.size()) == w.size(),
                 "make_hopf_guess: eigenvector length {} differs from the state's {}", pair.vector.size(), w.size());
  const Eigen::VectorXd a = pair.vector.real(), b = pair.vector.imag();
  const double theta = 0.5 * std::atan2(2.0 * a.dot(b), b.squaredNorm() - a.squaredNorm());
  const Eigen::VectorXcd v = pair.vector * std::polar(1.0, theta);
  const Eigen::VectorXd re = v.real(), im = v.imag();
  const double nb = im.norm();
  AEROHOPF_CHECK(nb > 0.0, "make_hopf_guess: the eigenvector is zero");
  HopfGuess g;
  g.w = std::move(w);
  g.mu = mu;
  g.omega = pair.value.imag();
  g.q.resize(g.w.size());
  g.P1.resize(g.w.size());
  g.P2.resize(g.w.size());
  for (Eigen::Index i = 0; i < im.size(); ++i) {
    g.q[i] = im[i] / nb;
    g.P1[i] = re[i] / nb;
    g.P2[i] = im[i] / nb;
  }
  return g;
}

namespace {

struct Attempt {
  NewtonOptions newton;
  JacobianLevel level;
  std::string label;
};

// Post-convergence checks; returns an empty string if the point is a Hopf point.
std::string verify(const DynamicalSystem& sys, const std::vector<double>& p, const HopfOptions& o, HopfResult& r) {
  if (!(std::abs(r.omega) > o.min_omega)) {
    return fmt::format(
        "converged to omega = {:.3g}: a real eigenvalue (fold or Bogdanov-Takens point), not a Hopf point", r.omega);
  }
  if (r.omega < 0.0) {  // the conjugate pair: report the eigenvector of +i|omega|
    r.omega = -r.omega;
    for (double& x : r.P2) x = -x;
  }
  if (o.form == HopfForm::Reduced) {
    const double e = detail::equilibrium_residual(sys, r.w, p, o.k_mu, r.mu);
    if (e > o.equilibrium_tol) {
      return fmt::format(
          "||R(w0, {} = {:.6g})||_inf = {:.2e} > {:.1e}: w0 is not an equilibrium at the converged "
          "parameter (it depends on {}); use HopfForm::Full",
          sys.param_name(o.k_mu), r.mu, e, o.equilibrium_tol, sys.param_name(o.k_mu));
    }
  }
  return {};
}

void check_input(const DynamicalSystem& sys, const std::vector<double>& p, const HopfGuess& g, const HopfOptions& o) {
  const std::size_t n = sys.size();
  AEROHOPF_CHECK(p.size() == sys.n_params(), "solve_hopf: {} parameters given, the system has {}", p.size(),
                 sys.n_params());
  AEROHOPF_CHECK(o.k_mu < p.size(), "solve_hopf: k_mu = {} out of range ({} parameters)", o.k_mu, p.size());
  AEROHOPF_CHECK(g.w.size() == n && g.P1.size() == n && g.P2.size() == n && g.q.size() == n,
                 "solve_hopf: guess sizes w {}, P1 {}, P2 {}, q {} must all equal the state size {}", g.w.size(),
                 g.P1.size(), g.P2.size(), g.q.size(), n);
}

// solve_hopf's attempts in order: full Newton steps, then (HopfOptions::retry) a line search with
// the setup refreshed every step at retry_level.
std::vector<Attempt> attempt_ladder(const HopfOptions& options) {
  // KINSOL stops at ftol: the step to 1e-3 ftol that it would take next is at the round-off floor
  // (AGARD coarse M 0.96: 3.7e-13 -> 1.6e-13 for 98 of the solve's 259 GMRES iterations); a last
  // step above step_tol is caught by solve_hopf's Newton (continued past stalls).
  NewtonOptions newton = options.newton;
  newton.stop_at_ftol = true;
  std::vector<Attempt> ladder{{newton, options.preconditioner_level, "full Newton steps"}};
  if (options.retry) {
    Attempt a{newton, options.retry_level,
              options.retry_level == JacobianLevel::Exact ? "line search, exact shifted solver refreshed every step"
                                                          : "line search, preconditioner refreshed every step"};
    a.newton.line_search = true;
    a.newton.max_setup_calls = 1;
    ladder.push_back(a);
  }
  return ladder;
}

}  // namespace

HopfResult solve_hopf(const DynamicalSystem& sys, const std::vector<double>& p, const HopfGuess& guess,
                      const HopfOptions& options) {
  check_input(sys, p, guess, options);
  HopfResult out;
  if (options.form == HopfForm::Reduced) {
    const double e = detail::equilibrium_residual(sys, guess.w, p, options.k_mu, guess.mu);
    if (e > options.equilibrium_tol) {
      out.message = fmt::format(
          "solve_hopf: the reduced form needs w0 to be an equilibrium for every {}, but ||R(w0, {})||_inf = {:.2e} > "
          "{:.1e}: "
          "solve the steady state first, or use HopfForm::Full",
          sys.param_name(options.k_mu), guess.mu, e, options.equilibrium_tol);
      return out;
    }
  }
  const std::vector<Attempt> ladder = attempt_ladder(options);
  std::string reasons;
  for (const auto& att : ladder) {
    ++out.attempts;
    std::string why;
    try {
      detail::HopfOperator op(sys, p, guess, options, att.level, /*borrow=*/true);  // guess outlives op
      std::vector<double> u = op.pack(guess);
      memory_probe("Hopf operator allocated");
      NewtonProblem prob;
      prob.residual = [&](const double* x, double* f) { op.residual(x, f); };
      prob.jacobian_times = [&](const double* x, const double* v, double* jv) { op.jacobian_times(x, v, jv); };
      prob.setup = [&](const double* x) { op.setup(x); };
      prob.precondition = [&](const double*, const double* r, double* z) { op.precondition(r, z); };
      prob.precondition_in_place = options.form == HopfForm::Reduced;  // HopfOperator::precondition
      prob.on_step = options.progress;
      sun::Context ctx;
      // Continued past stalls (newton_krylov_past_stalls): the step still needed can be below
      // step_tol when the start is already that close (the p-k start matches the Hopf point to
      // 1e-8). AGARD coarse: M 0.678 stalled at 2.2e-10, M 0.5 at 1.5e-7 after one step of 9e-11.
      const NewtonResult nr = newton_krylov_past_stalls(ctx, u, prob, att.newton);
      out.newton_steps = nr.iterations;
      out.linear_iterations = nr.linear_iterations_per_step;
      out.residual_history = nr.residual_history;
      op.unpack(u, out);
      why = nr.converged ? verify(sys, p, options, out) : nr.message;
      if (nr.converged && why.empty()) {
        out.converged = true;
        out.message.clear();
        out.earlier_attempts = reasons;
        return out;
      }
    } catch (const Error& e) {
      why = e.what();
    }
    reasons += fmt::format("{}attempt {} ({}): {}", reasons.empty() ? "" : "; ", out.attempts, att.label, why);
  }
  out.message = "solve_hopf: no Hopf point: " + reasons;
  return out;
}

}  // namespace aerohopf::stability
