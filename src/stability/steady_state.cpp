// solve_steady_state: optional pseudo-transient continuation (the pseudo_transient driver, GMRES
// on A - I/dt preconditioned by the shifted solver at sigma = 1/dt), then KINSOL Newton-Krylov
// preconditioned at sigma = 0.
#include "aerohopf/stability/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "aerohopf/core/error.hpp"
#include "aerohopf/stability/pseudo_transient.hpp"
#include "aerohopf/sundials/krylov.hpp"

namespace aerohopf::stability {

namespace sun = aerohopf::sundials;

namespace {

/// max |v_i| and its entry (a NaN entry is passed over).
PtcNorm max_norm(const std::vector<double>& v) {
  PtcNorm m;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::abs(v[i]) > m.value) {
      m.value = std::abs(v[i]);
      m.worst = i;
    }
  return m;
}

/// Real solve z = (A - sigma I)^{-1} r with a real sigma through a (complex) shifted solver.
void real_solve(ShiftedSolver& s, const double* r, double* z, std::vector<double>& zero, std::vector<double>& zi) {
  s.solve(r, zero.data(), z, zi.data());
}

/// The PTC phase on the pseudo_transient driver: GMRES on A - I/dt preconditioned by the shifted
/// solver at sigma = 1/dt, dt by switched evolution relaxation, the max norm. Returns the steps
/// taken; throws aerohopf::Error if a linear solve fails or the driver gives up.
int pseudo_transient_phase(const DynamicalSystem& sys, std::vector<double>& w, const std::vector<double>& p,
                           const SteadyStateOptions& o, sun::Context& ctx) {
  const std::size_t n = sys.size();
  std::vector<double> rhs(n), zero(n, 0.0), zi(n);
  sun::KrylovOptions ko;
  ko.rel_tol = 1e-3;
  sun::KrylovSolver gmres(ctx, static_cast<sun::index>(n), ko);
  PseudoTransientProblem pb;
  pb.residual = [&](const std::vector<double>& x, std::vector<double>& r) { sys.rhs(x.data(), p, r.data()); };
  pb.norm = max_norm;
  pb.describe = [](const std::vector<double>&, const PtcNorm& m) {
    return fmt::format("largest |R| in entry {}", m.worst);
  };
  pb.solve = [&](const std::vector<double>& x, const std::vector<double>& r, const PtcStepInfo& info,
                 std::vector<double>& dw) {
    const double dt = info.size;
    auto pre = sys.shifted_solver(x.data(), p, 1.0 / dt, o.preconditioner_level);
    const auto a = [&](const double* v, double* y) {
      sys.jacobian_times(x.data(), p, v, y);
      for (std::size_t i = 0; i < n; ++i) y[i] -= v[i] / dt;
    };
    sun::KrylovSolver::Apply m;
    if (pre) m = [&](const double* v, double* y) { real_solve(*pre, v, y, zero, zi); };
    for (std::size_t i = 0; i < n; ++i) rhs[i] = -r[i];
    const auto lin = gmres.solve(a, m, rhs.data(), dw.data());
    if (!lin.converged)
      fail("solve_steady_state: pseudo-time step {} (dt = {:.3g}): {}", info.step - 1, dt, lin.message);
    return PtcLinearResult{
        true, lin.iterations, lin.initial_residual > 0 ? lin.final_residual / lin.initial_residual : 0.0, {}};
  };
  pb.next_size = [&](const PtcAccepted& a) {
    return std::min(o.dt_max, a.size * a.residual_old / std::max(a.residual_new, 1e-300));
  };
  PseudoTransientOptions po;
  po.size_start = o.dt_start;
  po.max_steps = o.max_ptc_steps;
  po.drop_orders = -std::log10(o.ptc_drop);
  po.target_residual = o.newton.ftol;
  po.size_name = "dt";
  po.linear_name = "GMRES";
  const PseudoTransientResult res = pseudo_transient(pb, w, po);
  if (res.status == PtcStatus::Failed) fail("solve_steady_state: pseudo-transient continuation: {}", res.message);
  return res.steps;
}

}  // namespace

SteadyStateResult solve_steady_state(const DynamicalSystem& sys, std::vector<double> w0, const std::vector<double>& p,
                                     const SteadyStateOptions& options) {
  AEROHOPF_CHECK(w0.size() == sys.size(), "solve_steady_state: w0 has {} entries, the system {}", w0.size(),
                 sys.size());
  SteadyStateResult out;
  sun::Context ctx;
  try {
    if (options.pseudo_transient) out.ptc_steps = pseudo_transient_phase(sys, w0, p, options, ctx);
  } catch (const Error& e) {
    out.w = std::move(w0);
    out.message = e.what();
    return out;
  }
  const std::size_t n = sys.size();
  std::unique_ptr<ShiftedSolver> pre;
  std::vector<double> zero(n, 0.0), zi(n);
  NewtonProblem prob;
  prob.residual = [&](const double* w, double* f) { sys.rhs(w, p, f); };
  prob.jacobian_times = [&](const double* w, const double* v, double* jv) { sys.jacobian_times(w, p, v, jv); };
  // No shifted solver from the system (a large one without a preconditioner): identity.
  prob.setup = [&](const double* w) { pre = sys.shifted_solver(w, p, 0.0, options.preconditioner_level); };
  prob.precondition = [&](const double*, const double* r, double* z) {
    if (pre) {
      real_solve(*pre, r, z, zero, zi);
    } else {
      std::copy(r, r + n, z);
    }
  };
  try {
    out.newton = newton_krylov(ctx, w0, prob, options.newton);
    out.converged = out.newton.converged;
    if (!out.converged) out.message = "solve_steady_state: " + out.newton.message;
  } catch (const Error& e) {
    out.message = fmt::format("solve_steady_state: {}", e.what());
  }
  out.w = std::move(w0);
  return out;
}

}  // namespace aerohopf::stability
