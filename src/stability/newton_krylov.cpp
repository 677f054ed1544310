// newton_krylov on KINSOL + SUNLinSol SPGMR/SPFGMR. A Session holds the C++ callbacks and a
// CallbackGuard; the C trampolines reach it through KINSOL's user data. The session also keeps
// the per-step history KINSOL does not expose: a new Newton step starts whenever a linear-solver
// callback sees a new iterate u.
#include "aerohopf/stability/newton_krylov.hpp"

#include <kinsol/kinsol.h>
#include <kinsol/kinsol_ls.h>
#include <sunlinsol/sunlinsol_spfgmr.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "aerohopf/core/error.hpp"
#include "aerohopf/core/resources.hpp"
#include "aerohopf/sundials/float_gmres.hpp"
#include "aerohopf/sundials/nvector.hpp"
#include "aerohopf/sundials/trampoline.hpp"
#include "fingerprint.hpp"
#include "kinsol_flags.hpp"

namespace aerohopf::stability {

namespace sun = aerohopf::sundials;

namespace {

struct KinDeleter {
  void operator()(void* mem) const noexcept { KINFree(&mem); }
};
struct LsDeleter {
  void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};

struct Session {
  const NewtonProblem* problem = nullptr;
  std::size_t n = 0;
  std::vector<double> fscale, uscale;  // uscale is empty when it equals fscale (both all ones by default)
  void* mem = nullptr;
  sun::CallbackGuard guard;
  NewtonResult* result = nullptr;
  std::string kinsol_message;
  std::vector<double> step_start, z;
  std::uint64_t last_f_hash = 0;  // fingerprint of the point of the latest residual evaluation
  double last_f_norm = 0.0;
  bool has_f = false;  // last_f_hash is set
  long lin_at_step_start = 0;
  bool in_step = false;

  double scaled_max(const double* f) const {
    double m = 0.0;
    for (std::size_t i = 0; i < n; ++i) m = std::max(m, std::abs(fscale[i] * f[i]));
    return m;
  }
  long lin_iters() const {
    long nli = 0;
    KINGetNumLinIters(mem, &nli);
    return nli;
  }
  // Called from every linear-solver callback: records the start of a new Newton step.
  void note_iterate(const double* u) {
    if (in_step && std::equal(u, u + n, step_start.begin())) return;
    const long nli = lin_iters();
    if (in_step) result->linear_iterations_per_step.push_back(nli - lin_at_step_start);
    lin_at_step_start = nli;
    step_start.assign(u, u + n);
    in_step = true;
    if (!has_f || detail::fingerprint(u, n) != last_f_hash) {  // not seen by the residual: evaluate it
      std::vector<double> f(n);
      problem->residual(u, f.data());
      last_f_norm = scaled_max(f.data());
    }
    result->residual_history.push_back(last_f_norm);
    if (problem->on_step)
      problem->on_step(static_cast<long>(result->residual_history.size()) - 1, last_f_norm,
                       result->linear_iterations_per_step.empty() ? 0L : result->linear_iterations_per_step.back());
    memory_probe("Newton step start");
  }
};

Session& session(void* user) { return *static_cast<Session*>(user); }

int sys_fn(N_Vector u, N_Vector f, void* user) {
  Session& s = session(user);
  return s.guard.run(sun::CallbackKind::Residual, [&] {
    const double* uu = sun::data(u);
    double* ff = sun::data(f);
    s.problem->residual(uu, ff);
    for (std::size_t i = 0; i < s.n; ++i) {
      if (!std::isfinite(ff[i])) throw sun::RecoverableError(fmt::format("residual component {} is not finite", i));
    }
    s.last_f_hash = detail::fingerprint(uu, s.n);
    s.has_f = true;
    s.last_f_norm = s.scaled_max(ff);
  });
}

int jtimes_fn(N_Vector v, N_Vector jv, N_Vector u, sun::boolean* new_u, void* user) {
  Session& s = session(user);
  return s.guard.run(sun::CallbackKind::Other, [&] {
    s.note_iterate(sun::data(u));
    s.problem->jacobian_times(sun::data(u), sun::data(v), sun::data(jv));
    *new_u = SUNFALSE;
  });
}

int psetup_fn(N_Vector u, N_Vector, N_Vector, N_Vector, void* user) {
  Session& s = session(user);
  return s.guard.run(sun::CallbackKind::Other, [&] {
    s.note_iterate(sun::data(u));
    if (s.problem->setup) s.problem->setup(sun::data(u));
    ++s.result->setups;
  });
}

int psolve_fn(N_Vector u, N_Vector, N_Vector, N_Vector, N_Vector v, void* user) {
  Session& s = session(user);
  return s.guard.run(sun::CallbackKind::Other, [&] {
    s.note_iterate(sun::data(u));
    double* vv = sun::data(v);
    if (s.problem->precondition_in_place) {
      s.problem->precondition(sun::data(u), vv, vv);
      return;
    }
    s.problem->precondition(sun::data(u), vv, s.z.data());
    std::copy(s.z.begin(), s.z.end(), vv);
  });
}

void err_handler(int /*code*/, const char* /*module*/, const char* function, char* msg, void* user) {
  auto& text = *static_cast<std::string*>(user);
  text = fmt::format("{}: {}", function, msg);
}

void check(int flag, const char* what) {
  if (flag != KIN_SUCCESS) fail("newton_krylov: {} failed: {} ({})", what, kinsol_flag_name(flag), flag);
}

SUNLinearSolver make_krylov(N_Vector tmpl, const NewtonOptions& o, bool precond, SUNContext ctx) {
  const int pretype = precond ? SUN_PREC_RIGHT : SUN_PREC_NONE;
  if (o.krylov == NewtonOptions::Krylov::FloatGmres) {
    SUNLinearSolver ls = sun::make_float_gmres(tmpl, pretype, o.krylov_dim, ctx);
    sun::float_gmres_set_max_restarts(ls, o.max_restarts);
    return ls;
  }
  SUNLinearSolver ls = o.krylov == NewtonOptions::Krylov::Gmres ? SUNLinSol_SPGMR(tmpl, pretype, o.krylov_dim, ctx)
                                                                : SUNLinSol_SPFGMR(tmpl, pretype, o.krylov_dim, ctx);
  if (ls == nullptr) fail("newton_krylov: could not create the Krylov solver (dimension {})", o.krylov_dim);
  const int flag = o.krylov == NewtonOptions::Krylov::Gmres ? SUNLinSol_SPGMRSetMaxRestarts(ls, o.max_restarts)
                                                            : SUNLinSol_SPFGMRSetMaxRestarts(ls, o.max_restarts);
  if (flag != SUNLS_SUCCESS) {
    SUNLinSolFree(ls);
    fail("newton_krylov: SetMaxRestarts({}) failed ({})", o.max_restarts, flag);
  }
  // Classical Gram-Schmidt (with SUNDIALS's conditional second pass) reads each basis vector
  // twice per iteration instead of four times: the orthogonalisation is memory bound here.
  const int gs = o.krylov == NewtonOptions::Krylov::Gmres ? SUNLinSol_SPGMRSetGSType(ls, SUN_CLASSICAL_GS)
                                                          : SUNLinSol_SPFGMRSetGSType(ls, SUN_CLASSICAL_GS);
  if (gs != SUNLS_SUCCESS) {
    SUNLinSolFree(ls);
    fail("newton_krylov: SetGSType(classical) failed ({})", gs);
  }
  return ls;
}

void configure(void* mem, const NewtonOptions& o) {
  check(KINSetNumMaxIters(mem, o.max_iters), "KINSetNumMaxIters");
  check(KINSetFuncNormTol(mem, o.stop_at_ftol ? o.ftol : 1e-3 * o.ftol), "KINSetFuncNormTol");
  check(KINSetScaledStepTol(mem, o.step_tol), "KINSetScaledStepTol");
  check(KINSetMaxSetupCalls(mem, o.max_setup_calls), "KINSetMaxSetupCalls");
  if (o.reuse_setup) check(KINSetNoInitSetup(mem, SUNTRUE), "KINSetNoInitSetup");
  if (o.forcing == NewtonOptions::Forcing::Constant) {
    check(KINSetEtaForm(mem, KIN_ETACONSTANT), "KINSetEtaForm");
    check(KINSetEtaConstValue(mem, o.eta), "KINSetEtaConstValue");
  } else {
    check(KINSetEtaForm(mem, KIN_ETACHOICE2), "KINSetEtaForm");
  }
  check(KINSetPrintLevel(mem, 0), "KINSetPrintLevel");
}

// The outcome after KINSol returned: counters, the recomputed residual and last step, verdict.
void summarise(Session& s, const std::vector<double>& u, const NewtonOptions& o, NewtonResult& r) {
  KINGetNumNonlinSolvIters(s.mem, &r.iterations);
  KINGetNumLinIters(s.mem, &r.linear_iterations);
  KINGetNumFuncEvals(s.mem, &r.residual_evals);
  if (s.in_step) r.linear_iterations_per_step.push_back(r.linear_iterations - s.lin_at_step_start);
  std::vector<double> f(s.n);
  s.problem->residual(u.data(), f.data());
  r.final_residual = s.scaled_max(f.data());
  if (!s.in_step || !std::equal(u.begin(), u.end(), s.step_start.begin()))
    r.residual_history.push_back(r.final_residual);
  r.last_step = 0.0;
  if (s.in_step) {
    for (std::size_t i = 0; i < s.n; ++i) {
      const double us = s.uscale.empty() ? s.fscale[i] : s.uscale[i];
      const double d = std::abs(u[i] - s.step_start[i]) / (std::abs(u[i]) + 1.0 / us);
      r.last_step = std::max(r.last_step, d);
    }
  }
  // A Newton step that cannot be found (the Krylov solve fails, or the line search finds no
  // better point) from a point already 10 times below ftol has met the round-off floor of the
  // residual and its products: the point stands. The Hopf solve meets this when its start is
  // within round-off of the point (Isogai slab, exact A_fs: p-k starts at 9e-12 and 6e-13 with
  // ftol 1e-10).
  const bool at_floor =
      (r.flag == KIN_LINSOLV_NO_RECOVERY || r.flag == KIN_LINESEARCH_NONCONV) && r.final_residual <= 0.1 * o.ftol;
  // The next step would be about theta times the last, theta the last step's contraction of the
  // residual (Deuflhard's estimate); when that is below step_tol, so is the error left. Trusted
  // only in the Newton regime (theta < 0.1). AGARD coarse trace, M 0.98: 5.8e-9 -> 5.1e-11 with
  // theta 8.8e-3 at ftol 1e-10; the step that used to follow, to 1.3e-13 with linear solves to
  // 1e-4, cost a quarter of the point's GMRES iterations and moved nothing at 1e-10.
  const std::size_t nh = r.residual_history.size();
  const double theta =
      nh >= 2 && r.residual_history[nh - 2] > 0.0 ? r.residual_history[nh - 1] / r.residual_history[nh - 2] : 1.0;
  const bool step_resolved = r.last_step <= o.step_tol || (theta < 0.1 && theta * r.last_step <= o.step_tol);
  r.converged =
      (r.flag >= 0 && r.final_residual <= o.ftol && (step_resolved || r.final_residual <= 1e-3 * o.ftol)) || at_floor;
  if (r.converged) return;
  r.message =
      fmt::format("{} after {} Newton steps ({} Krylov iterations): residual {:.2e} (asked {:.1e}), last step {:.1e}",
                  r.flag_name, r.iterations, r.linear_iterations, r.final_residual, o.ftol, r.last_step);
  if (*detail::kinsol_flag_meaning(r.flag) != '\0')
    r.message += fmt::format(": {}", detail::kinsol_flag_meaning(r.flag));
  if (!s.kinsol_message.empty()) r.message += fmt::format(" [KINSOL {}]", s.kinsol_message);
  long lin_flag = 0;
  if (KINGetLastLinFlag(s.mem, &lin_flag) == KIN_SUCCESS && lin_flag != 0) {
    char* name = KINGetLinReturnFlagName(lin_flag);  // malloc'd by KINSOL
    r.message += fmt::format(" [last linear solve: {} ({})]", name != nullptr ? name : "?", lin_flag);
    std::free(name);
  }
}

}  // namespace

NewtonResult newton_krylov(sun::Context& ctx, std::vector<double>& u, const NewtonProblem& problem,
                           const NewtonOptions& options) {
  AEROHOPF_CHECK(problem.residual && problem.jacobian_times, "newton_krylov: residual and jacobian_times are required");
  AEROHOPF_CHECK(!u.empty(), "newton_krylov: empty unknown vector");
  AEROHOPF_CHECK(options.u_scale.empty() || options.u_scale.size() == u.size(),
                 "newton_krylov: u_scale has {} entries, need {}", options.u_scale.size(), u.size());
  AEROHOPF_CHECK(options.f_scale.empty() || options.f_scale.size() == u.size(),
                 "newton_krylov: f_scale has {} entries, need {}", options.f_scale.size(), u.size());
  NewtonResult result;
  Session s;
  s.problem = &problem;
  s.n = u.size();
  s.result = &result;
  s.fscale = options.f_scale.empty() ? std::vector<double>(s.n, 1.0) : options.f_scale;
  if (!(options.u_scale.empty() && options.f_scale.empty()))  // else one vector of ones serves both
    s.uscale = options.u_scale.empty() ? std::vector<double>(s.n, 1.0) : options.u_scale;
  if (!problem.precondition_in_place) s.z.resize(s.n);
  const auto n = static_cast<sun::index>(s.n);
  auto u_view = sun::make_view(ctx, u.data(), n);
  auto us_view = sun::make_view(ctx, s.uscale.empty() ? s.fscale.data() : s.uscale.data(), n);
  auto fs_view = sun::make_view(ctx, s.fscale.data(), n);
  const bool precond = static_cast<bool>(problem.precondition);
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LsDeleter> ls(
      make_krylov(u_view.get(), options, precond, ctx));
  std::unique_ptr<void, KinDeleter> mem(KINCreate(ctx));  // freed before ls
  if (!mem) fail("newton_krylov: KINCreate failed");
  s.mem = mem.get();
  check(KINSetErrHandlerFn(s.mem, err_handler, &s.kinsol_message), "KINSetErrHandlerFn");
  check(KINInit(s.mem, sys_fn, u_view.get()), "KINInit");
  check(KINSetUserData(s.mem, &s), "KINSetUserData");
  check(KINSetLinearSolver(s.mem, ls.get(), nullptr), "KINSetLinearSolver");
  check(KINSetJacTimesVecFn(s.mem, jtimes_fn), "KINSetJacTimesVecFn");
  if (precond) check(KINSetPreconditioner(s.mem, psetup_fn, psolve_fn), "KINSetPreconditioner");
  configure(s.mem, options);
  memory_probe("Newton solver allocated");

  result.flag =
      KINSol(s.mem, u_view.get(), options.line_search ? KIN_LINESEARCH : KIN_NONE, us_view.get(), fs_view.get());
  result.flag_name = kinsol_flag_name(result.flag);
  if (result.flag < 0 && s.guard.has_pending()) s.guard.rethrow_if_failed();
  s.guard.clear();
  memory_probe("Newton solve returned");
  summarise(s, u, options, result);
  return result;
}

NewtonResult newton_krylov_past_stalls(sun::Context& ctx, std::vector<double>& u, const NewtonProblem& problem,
                                       const NewtonOptions& options, int retries) {
  NewtonResult total = newton_krylov(ctx, u, problem, options);
  double before = total.final_residual;
  const auto stalled = [](const NewtonResult& r) {
    return !r.converged && (r.flag == KIN_STEP_LT_STPTOL || r.flag == KIN_SUCCESS);
  };
  for (int more = 0; more < retries && stalled(total); ++more) {
    if (more > 0 && !(total.final_residual < 0.5 * before)) break;
    before = total.final_residual;
    NewtonOptions tight = options;
    tight.forcing = NewtonOptions::Forcing::Constant;
    tight.eta = 1e-4;
    // From a point already at ftol, at least one more step; from above it, KINSOL's own stop at
    // ftol (going on to 1e-3 ftol costs a step that gains nothing: AGARD medium, M 0.96, 150
    // GMRES iterations from 4.9e-12 at ftol 1e-10).
    tight.stop_at_ftol = options.stop_at_ftol && total.final_residual > options.ftol;
    // The stalled run's preconditioner was set up at most a few steps back; a new setup at the
    // same point costs as much as a dozen GMRES iterations (AGARD medium Hopf: 15 s).
    tight.reuse_setup = static_cast<bool>(problem.setup);
    // The progress callback numbers the steps on from the stalled run's: its step 0 is the point
    // the stalled run stopped at, which that run never reported (unless it is the initial guess).
    NewtonProblem more_steps = problem;
    if (problem.on_step) {
      more_steps.on_step = [&problem, offset = total.iterations](long step, double residual, long gmres) {
        if (step + offset > 0) problem.on_step(step + offset, residual, gmres);
      };
    }
    NewtonResult nr = newton_krylov(ctx, u, more_steps, tight);
    nr.iterations += total.iterations;
    nr.linear_iterations += total.linear_iterations;
    nr.residual_evals += total.residual_evals;
    nr.setups += total.setups;
    std::vector<long>& per_step = nr.linear_iterations_per_step;
    per_step.insert(per_step.begin(), total.linear_iterations_per_step.begin(), total.linear_iterations_per_step.end());
    // The new history's first entry is the stalled point's, already in the old one.
    std::vector<double> history = total.residual_history;
    if (nr.residual_history.size() > 1)
      history.insert(history.end(), nr.residual_history.begin() + 1, nr.residual_history.end());
    nr.residual_history = std::move(history);
    total = std::move(nr);
  }
  return total;
}

}  // namespace aerohopf::stability
