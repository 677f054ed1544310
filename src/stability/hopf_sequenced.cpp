// The sequenced corrector of the Hopf-branch continuation (hopf_continuation_detail.hpp): the
// equilibrium first at each step, then a Newton step on the reduced extended system about it.
#include <algorithm>
#include <cmath>
#include <memory>

#include "aerohopf/core/error.hpp"
#include "aerohopf/stability/steady_state.hpp"
#include "aerohopf/sundials/krylov.hpp"
#include "hopf_continuation_detail.hpp"

namespace aerohopf::stability::detail {

namespace {

namespace sun = aerohopf::sundials;

bool default_equilibrium(const DynamicalSystem& sys, std::vector<double>& w, const std::vector<double>& p,
                         std::string& why) {
  SteadyStateResult r = solve_steady_state(sys, w, p);
  if (!r.converged) {
    why = r.message;
    return false;
  }
  w = std::move(r.w);
  return true;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// dw/dp = -A^{-1} r_p at the equilibrium w, r_p = dR/dp there (GMRES, right-preconditioned by the
// system's solver for A when it has one; z holds the initial guess unless empty, e.g. the last
// corrector step's tangent); empty when max |r_p| <= floor (R does not depend on p).
std::vector<double> equilibrium_tangent(const DynamicalSystem& sys, const std::vector<double>& w,
                                        const std::vector<double>& p, std::vector<double> r_p, double floor,
                                        ShiftedSolver* a0, double tol, long& iterations, std::vector<double> z) {
  if (!(max_abs(r_p) > floor)) return {};
  const std::size_t n = w.size();
  if (z.size() != n) z.assign(n, 0.0);
  for (double& v : r_p) v = -v;
  sun::Context ctx;
  sun::KrylovOptions ko;
  ko.rel_tol = tol;
  ko.max_iters = 120;  // beyond that, the difference of equilibria below is cheaper
  sun::KrylovSolver gmres(ctx, static_cast<sun::index>(n), ko);
  std::vector<double> zero(n, 0.0), scratch(n);
  const sun::KrylovSolver::Apply apply = [&](const double* x, double* y) { sys.jacobian_times(w.data(), p, x, y); };
  sun::KrylovSolver::Apply pre;
  if (a0 != nullptr) pre = [&](const double* r, double* y) { a0->solve(r, zero.data(), y, scratch.data()); };
  const sun::KrylovResult res = gmres.solve(apply, pre, r_p.data(), z.data());
  iterations += res.iterations;
  if (!res.converged) fail("the equilibrium's tangent: {}", res.message);
  return z;
}

// dw/dp_k by a forward difference of equilibria, (w(p + h e_k) - w(p)) / h with h = 1e-4 |p_k|,
// the second from w + h z (z: a previous tangent, or none) as a later corrector step's: for when
// GMRES on A z = -R_p stalls (its preconditioner for A itself is weak where the steady solver's
// pseudo-time shift is what makes it work: the 65 x 33 Isogai slab).
template <class Solve>
std::vector<double> difference_tangent(const Solve& equilibrium, const std::vector<double>& w, std::vector<double> p,
                                       std::size_t k, const std::vector<double>& z, int step) {
  const double h = 1e-4 * (p[k] != 0.0 ? std::abs(p[k]) : 1.0);
  std::vector<double> wh = w;
  if (z.size() == w.size())
    for (std::size_t i = 0; i < w.size(); ++i) wh[i] += h * z[i];
  p[k] += h;
  std::string why;
  if (!equilibrium(wh, p, step, why)) fail("the equilibrium's tangent by differences (at p{} + {:.2e}): {}", k, h, why);
  for (std::size_t i = 0; i < w.size(); ++i) wh[i] = (wh[i] - w[i]) / h;
  return wh;
}

}  // namespace

// The sequenced corrector from pt: at each step the equilibrium at (lambda, mu) first, then one
// Newton step on the reduced extended system about it. The columns of the two parameters are
// their total derivatives along the equilibrium, dR_A/dp + (A P)_w dw/dp, in the product and in
// the preconditioner. A step that does not reduce the scaled residual is halved, up to 3 times (on
// the Isogai slab, full steps cycled near the corners of the discrete branch as the shock forms).
// Never throws for a failed solve.
Outcome correct_sequenced(const DynamicalSystem& sys, const std::vector<double>& p0, const ContinuationOptions& o,
                          Point pt, const std::vector<double>& q, Roles r, const Coords& weight) {
  Outcome out;
  const NewtonOptions& no = o.hopf.newton;
  const std::size_t n = sys.size();
  std::vector<double> x_ref, z_b, z_op;
  long steps = 0, krylov = 0;
  struct Iterate {
    Point pt;  // its w the equilibrium at its (lambda, mu) once evaluated
    std::unique_ptr<Extended> ex;
    std::vector<double> x, f;
    double norm = 0.0;
  };
  const auto params = [&](const Point& c) {
    std::vector<double> p = p0;
    p[o.k_lambda] = c.lambda;
    p[o.k_mu] = c.mu;
    return p;
  };
  const auto solve = [&](std::vector<double>& w, const std::vector<double>& p, int step, std::string& why) {
    return o.equilibrium ? o.equilibrium(w, p, step, why) : default_equilibrium(sys, w, p, why);
  };
  bool gmres_stalled = false;
  // The equilibrium at c's parameters from c.w, and the extended residual about it.
  const auto evaluate = [&](Iterate& c, int step) {
    std::string why;
    if (!solve(c.pt.w, params(c.pt), step, why)) {
      out.why = fmt::format("sequenced corrector, step {}: the equilibrium at lambda = {:.6g}, mu = {:.6g} failed: {}",
                            step + 1, c.pt.lambda, c.pt.mu, why);
      return false;
    }
    c.ex = std::make_unique<Extended>(sys, p0, c.pt, q, o, r);
    c.x = c.ex->pack(c.pt, q);
    const std::size_t nx = c.x.size();
    if (x_ref.empty()) x_ref = c.x;
    c.ex->set_constraint(weight, x_ref);
    c.f.assign(nx, 0.0);
    c.ex->residual(c.x.data(), c.f.data());
    const std::vector<double>& fs = extended_newton(no, nx - 1).f_scale;
    c.norm = 0.0;
    for (std::size_t i = 0; i < nx; ++i) c.norm = std::max(c.norm, std::abs(c.f[i]) * (fs.size() == nx ? fs[i] : 1.0));
    if (!std::isfinite(c.norm)) {
      out.why =
          fmt::format("sequenced corrector, step {}: the Hopf residual is not finite at lambda = {:.6g}, mu = {:.6g}",
                      step + 1, c.pt.lambda, c.pt.mu);
      return false;
    }
    return true;
  };
  try {
    Iterate cur;
    cur.pt = std::move(pt);
    if (!evaluate(cur, 0)) return out;
    for (int it = 0;; ++it) {
      Extended& ex = *cur.ex;
      const std::size_t nx = cur.x.size();
      if (cur.norm <= no.ftol) {
        out.pt = ex.unpack(cur.x);
        out.pt.newton_steps = steps;
        out.pt.linear_iterations = krylov;
        out.why = verify(sys, p0, o, out.pt);
        out.ok = out.why.empty();
        return out;
      }
      if (it >= no.max_iters) {
        out.why =
            fmt::format("sequenced corrector: no convergence in {} steps (scaled Hopf residual {:.2e} > ftol {:.1e})",
                        it, cur.norm, no.ftol);
        return out;
      }
      // The equilibrium's tangents in the two parameters, and what they do to the eigenvector rows.
      const std::vector<double> p = params(cur.pt);
      const std::vector<double>& w = cur.pt.w;
      std::vector<double> rb(n), ro(n);
      sys.param_derivative(w.data(), p, r.k_border, rb.data());
      sys.param_derivative(w.data(), p, r.k_op, ro.data());
      // A parameter whose R_p moves R by less than the equilibrium's own residual over a unit
      // relative change (|R_p| (1 + |p|) <= ||R(w)||) has no tangent worth the name: e.g. mu at a
      // symmetric rest state, where R_mu is the round-off of the generalized forces (1e-11 on AGARD).
      std::vector<double> r0(n);
      sys.rhs(w.data(), p, r0.data());
      const double level = std::max(1e-14 * std::max({1.0, max_abs(rb), max_abs(ro)}), max_abs(r0));
      const double floor_b = level / (1.0 + std::abs(p[r.k_border])), floor_op = level / (1.0 + std::abs(p[r.k_op]));
      std::unique_ptr<ShiftedSolver> a0;  // GMRES's preconditioner, built only if a tangent needs it
      const auto tangent = [&](std::vector<double> rp, double floor, std::size_t k, std::vector<double> z) {
        if (!(max_abs(rp) > floor)) return std::vector<double>();
        if (!gmres_stalled) {
          try {
            if (!a0) a0 = sys.shifted_solver(w.data(), p, 0.0, o.hopf.preconditioner_level);
            return equilibrium_tangent(sys, w, p, std::move(rp), floor, a0.get(), o.tangent_tol, krylov, z);
          } catch (const Error&) {
            gmres_stalled = true;  // and so for the rest of this corrector
          }
        }
        return difference_tangent(solve, w, p, k, z, it + 1);
      };
      z_b = tangent(std::move(rb), floor_b, r.k_border, std::move(z_b));
      z_op = tangent(std::move(ro), floor_op, r.k_op, std::move(z_op));
      a0.reset();
      const auto rows = [&](const std::vector<double>& z) {
        std::vector<double> c;
        if (z.empty()) return c;
        c.assign(nx, 0.0);
        ex.state_derivative(cur.x.data(), z.data(), c.data(), c.data() + n);
        return c;
      };
      ex.add_to_border_column(rows(z_b));
      if (!z_op.empty()) ex.add_to_op_column(rows(z_op));
      ex.setup(cur.x.data());
      sun::Context ctx;
      sun::KrylovOptions ko;
      ko.restart = no.krylov_dim;
      ko.max_iters = no.krylov_dim * (no.max_restarts + 1);
      ko.rel_tol = no.forcing == NewtonOptions::Forcing::Constant ? no.eta : 1e-4;
      sun::KrylovSolver gmres(ctx, static_cast<sun::index>(nx), ko);
      const sun::KrylovSolver::Apply apply = [&](const double* v, double* jv) {
        ex.jacobian_times(cur.x.data(), v, jv);
      };
      const sun::KrylovSolver::Apply pre = [&](const double* rr, double* z) { ex.precondition(rr, z); };
      std::vector<double> dx(nx, 0.0), b(nx);
      for (std::size_t i = 0; i < nx; ++i) b[i] = -cur.f[i];
      const sun::KrylovResult res = gmres.solve(apply, pre, b.data(), dx.data());
      krylov += res.iterations;
      ++steps;
      if (!res.converged && !(res.final_residual < 0.5 * res.initial_residual))
        fail("sequenced corrector, step {}: GMRES made no progress ({})", it + 1, res.message);
      // Backtracking: x + t dx with the equilibrium moved along its tangents, t = 1, 1/2, 1/4, 1/8.
      double t = 1.0;
      for (int ls = 0;; ++ls, t *= 0.5) {
        Iterate trial;
        std::vector<double> xt = cur.x;
        for (std::size_t i = 0; i < nx; ++i) xt[i] += t * dx[i];
        trial.pt = ex.unpack(xt);
        for (std::size_t i = 0; i < n; ++i) {
          if (!z_op.empty()) trial.pt.w[i] += t * z_op[i] * dx[nx - 3];
          if (!z_b.empty()) trial.pt.w[i] += t * z_b[i] * dx[nx - 1];
        }
        const bool ok = evaluate(trial, it + 1);
        if (ok && trial.norm < (1.0 - 1e-4 * t) * cur.norm) {
          cur = std::move(trial);
          break;
        }
        if (ls == 3) {
          if (ok)
            out.why = fmt::format(
                "sequenced corrector, step {}: no step of the line search (down to t = {}) reduced "
                "the scaled Hopf residual {:.2e}",
                it + 1, t, cur.norm);
          return out;
        }
      }
    }
  } catch (const Error& e) {
    out.why = e.what();
  }
  return out;
}

}  // namespace aerohopf::stability::detail
