// The arclength methods of the boundary trace: pseudo-arclength continuation in (M, Hopf
// parameter), which follows folds in M, and the equilibria its correctors start from. Fully
// coupled: the full Hopf system [w, P1, P2, mu, omega] with the equilibrium at each Mach number
// solved with it, each corrector
// started from the predictor's flow re-solved by the steady solver. Sequenced: at each corrector
// step the equilibrium by the flow's steady solver (at incidence the static aeroelastic one) at
// the current (M, mu), then a Newton step on the reduced Hopf rows about it.
#include <spdlog/spdlog.h>

#include <cmath>

#include "aerohopf/core/error.hpp"
#include "aerohopf/flutter/mach_dynamics.hpp"
#include "trace_steps.hpp"

namespace aerohopf::flutter::detail {

namespace {

/// dw/dM ~ the change of free stream in every cell, the structure held: the preconditioner's Mach
/// column (stability::HopfOptions::equilibrium_direction says why).
stability::EquilibriumDirection mach_direction(const HopfModel& model, std::size_t n_flow) {
  return [&model, n_flow](const std::vector<double>&, const std::vector<double>& pp, std::size_t kk,
                          std::vector<double>& dw) {
    if (kk != 2) return false;
    const double h = 1e-6 * std::max(1.0, std::abs(pp[2]));
    const flow::Cons<double> up = free_stream_at(model, pp[2] + h), um = free_stream_at(model, pp[2] - h);
    const std::size_t cells = n_flow / flow::kNumVars;
    std::fill(dw.begin(), dw.end(), 0.0);
    for (std::size_t c = 0; c < cells; ++c)
      for (int v = 0; v < flow::kNumVars; ++v) dw[flow::kNumVars * c + v] = (up[v] - um[v]) / (2.0 * h);
    return true;
  };
}

/// The rigid flow's equilibrium of the sequenced corrector at step `step` from w: warm, and if
/// that fails again with the first-order start-up (a later step) or from the free stream (the
/// first step). Throws aerohopf::Error when the last try fails.
std::vector<double> sequenced_flow(const coupling::AeroelasticSystem& sys, const std::vector<double>& w, double mach,
                                   int step, const flow::SteadyOptions& warm, const flow::SteadyOptions& restart,
                                   const flow::SteadyOptions& sopts) {
  const auto nf = static_cast<std::ptrdiff_t>(sys.n_flow());
  std::vector<double> wf(w.begin(), w.begin() + nf);
  try {
    return steady_equilibrium(sys, wf, warm);
  } catch (const Error& e) {
    if (step > 0) {
      // AGARD coarse: from the flow at M, at M + 6e-5, second-order GMRES at CFL 1e3 makes no
      // progress (drop 0.99 in 120 iterations, every step); the first-order start-up does. The
      // cause is the old free stream's uniform offset (flow::shift_state); this hook is not told
      // the Mach number w was solved at, so it cannot shift w as the natural trace does.
      spdlog::warn(
          "trace: the steady flow at M {:.6f} from the last one failed ({}); again with the first-order start-up", mach,
          e.what());
      wf.assign(w.begin(), w.begin() + nf);
      return steady_equilibrium(sys, wf, restart);
    }
    spdlog::warn("trace: the steady flow at M {:.4f} from the predicted flow failed ({}); again from the free stream",
                 mach, e.what());
    wf.clear();
    return steady_equilibrium(sys, wf, sopts);
  }
}

/// The sequenced corrector's equilibrium at (M, mu) = pp: the flow's steady solver, or at
/// incidence (hopf.form = full) the static aeroelastic equilibrium.
stability::EquilibriumSolver sequenced_equilibrium(const HopfModel& model, const MachDynamics& md, const TraceCase& t,
                                                   const flow::SteadyOptions& sopts, double steady_target,
                                                   std::size_t k) {
  return [&model, &md, &t, &sopts, steady_target, k](std::vector<double>& w, const std::vector<double>& pp, int step,
                                                     std::string& why) {
    const coupling::AeroelasticDynamics& dyn = md.at(pp[2]);
    flow::SteadyOptions warm = warm_steady_options(sopts, t, steady_target);
    // After the first step the guess is the last equilibrium moved along its tangent by a Newton
    // correction: no first-order start-up, which would undo most of that accuracy.
    // And a tenth of the first point's residual: a flow moved along its tangent often starts just
    // below that residual, and kept as it is, it would leave the corrector's last Mach change
    // unresolved (2.5e-8 in U/U_ref against a fresh Hopf point on the Isogai slab).
    // Such a solve either converges in a few steps or not at all (AGARD coarse): it counts as
    // stalled after 3 steps without a new minimum from the start, and stops after 20.
    if (step > 0) {
      warm.startup_order = 2;
      warm.target_residual = 0.1 * steady_target;
      warm.stall_cfl = warm.cfl_start;
      warm.stall_steps = 3;
      warm.max_steps = 20;
    }
    try {
      if (model.hc.full_form)
        w = static_equilibrium(dyn, w, md.inner_params(pp), k, warm);
      else
        w = sequenced_flow(dyn.system(), w, pp[2], step, warm, warm_steady_options(sopts, t, 0.1 * steady_target),
                           sopts);
      return true;
    } catch (const Error& e) {
      why = e.what();
      return false;
    }
  };
}

/// The coupled corrector starts from the predictor's flow re-solved at its Mach number (on the
/// grid at its deflection), shifted to that free stream first (flow::shift_state says why).
stability::PredictorEquilibrium predictor_equilibrium(const HopfModel& model, const MachDynamics& md,
                                                      const TraceCase& t, const flow::SteadyOptions& sopts,
                                                      double steady_target) {
  return [&model, &md, &t, &sopts, steady_target](std::vector<double>& w,
                                                  const std::vector<std::pair<double, double>>& blend,
                                                  const std::vector<double>& pp, std::string& why) {
    const coupling::AeroelasticSystem& sys = md.at(pp[2]).system();
    const auto nf = static_cast<std::ptrdiff_t>(sys.n_flow());
    std::vector<double> wf(w.begin(), w.begin() + nf);
    flow::Cons<double> d = free_stream_at(model, pp[2]);  // minus the blend's free stream
    for (const auto& [m, c] : blend) {
      const flow::Cons<double> u = free_stream_at(model, m);
      for (int v = 0; v < flow::kNumVars; ++v) d[v] -= c * u[v];
    }
    flow::shift_state(wf, d);
    if (!flow::physical_state(wf)) wf.assign(w.begin(), w.begin() + nf);
    sys.set_structure_state(w.data() + nf);  // the grid at the predictor's deflection
    flow::EulerSystem flow = sys.flow();
    flow::SteadyOptions warm = warm_steady_options(sopts, t, steady_target);
    warm.startup_order = t.warm_order;
    Stopwatch clock;
    const flow::SteadyResult st = flow::solve_steady(flow, wf, warm, {});
    if (!st.converged) {
      why = fmt::format("the predictor's flow at M {:.6f}: {}", pp[2], st.message);
      spdlog::warn("trace: {}; the corrector starts from the predictor as it is", why);
      return false;
    }
    spdlog::debug("trace: the predictor's flow at M {:.6f}: {:.1f} orders in {} steps ({:.1f} s)", pp[2],
                  st.drop_orders, st.steps, clock.seconds());
    std::copy(wf.begin(), wf.end(), w.begin());
    return true;
  };
}

}  // namespace

void set_arclength_hooks(stability::ContinuationOptions& o, const HopfModel& model, const MachDynamics& md,
                         const TraceCase& t, const flow::SteadyOptions& sopts, double steady_target, std::size_t k) {
  o.hopf.form = stability::HopfForm::Full;
  o.hopf.k_mu = k;
  o.hopf.equilibrium_direction = mach_direction(model, md.n_flow());
  if (t.sequenced)
    o.equilibrium = sequenced_equilibrium(model, md, t, sopts, steady_target, k);
  else
    o.predict_equilibrium = predictor_equilibrium(model, md, t, sopts, steady_target);
  o.on_failure = [](double ds, const stability::HopfBranchPoint& from, double wall_s, const std::string& why) {
    spdlog::info(
        "trace: the corrector from M {:.5f} with arclength step {:.4g} failed after {:.1f} s ({}); cutting the step",
        from.lambda, ds, wall_s, why);
  };
}

}  // namespace aerohopf::flutter::detail
