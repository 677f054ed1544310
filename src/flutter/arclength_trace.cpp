// Pseudo-arclength continuation of the boundary in (M, Hopf parameter), by the stability layer
// (stability::continue_hopf_branch), on the aeroelastic system with the Mach number as a
// parameter (MachDynamics). It follows folds in M. Fully coupled: the full Hopf system
// [w, P1, P2, mu, omega] with the equilibrium at each Mach number solved with it, each corrector
// started from the predictor's flow re-solved by the steady solver. Sequenced: at each corrector
// step the equilibrium by the flow's steady solver (at incidence the static aeroelastic one) at
// the current (M, mu), then a Newton step on the reduced Hopf rows about it. The checkpoint keeps
// the last two points (the secant) and the arclength scales, so a resumed trace continues as the
// uninterrupted one would.
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <optional>

#include "aerohopf/core/error.hpp"
#include "aerohopf/core/input_file.hpp"
#include "aerohopf/flutter/mach_dynamics.hpp"
#include "trace_steps.hpp"

namespace aerohopf::flutter::detail {

namespace {

/// The continuation's options from [trace]: steps in units of trace.mach_scale (or mach_start),
/// the Hopf parameter p[k] solved for, Mach as p[2].
stability::ContinuationOptions arclength_options(const TraceCase& t, std::size_t k) {
  stability::ContinuationOptions o;
  o.k_mu = k;
  o.k_lambda = 2;
  o.lambda_end = t.mach_end;
  const double mach_unit = t.mach_scale > 0.0 ? t.mach_scale : t.mach_start;
  o.ds0 = t.step / mach_unit;
  o.ds_min = t.min_step / mach_unit;
  o.ds_max = t.max_step / mach_unit;
  o.target_newton_steps = t.target_newton_steps;
  o.max_points = t.max_points;
  return o;
}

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

/// The arclength trace: its start (or resumed secant), the continuation's hooks, the rows and the
/// checkpoint after every point.
class ArclengthTrace {
 public:
  ArclengthTrace(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts, const TraceRun& run,
                 nlohmann::json& rows)
      : model_(model),
        t_(t),
        sopts_(sopts),
        run_(run),
        rows_(rows),
        md_(model, model.hc.pitch_plunge || t.sos_mach.empty() ? std::function<double(double)>()
                                                               : std::function<double(double)>([&t, &model](double m) {
                                                                   return speed_ratio_at(t, model.hc, m);
                                                                 })),
        k_(model.hc.sweep_speed ? 1 : 0),
        o_(arclength_options(t, k_)),
        p_{model.mu_fixed, speed_ratio_at(t, model.hc, t.mach_start), t.mach_start} {}
  TraceStop run();

 private:
  void resume();
  void first();
  void set_hooks();
  bool on_point(const stability::HopfBranchPoint& pt);

  const HopfModel& model_;
  const TraceCase& t_;
  const flow::SteadyOptions& sopts_;
  const TraceRun& run_;
  nlohmann::json& rows_;
  const MachDynamics md_;
  const std::size_t k_;
  stability::ContinuationOptions o_;
  std::vector<double> p_;
  std::vector<stability::HopfBranchPoint> previous_;  // the resumed secant
  stability::HopfResult start_;                       // the first point (a new trace)
  std::optional<Stopwatch> first_clock_;              // from the first point's steady solve on
  double steady_target_ = 0.0;  // the first point's steady residual: the sequenced equilibria's target
  std::vector<stability::HopfBranchPoint> last_;  // the checkpoint's secant
};

void ArclengthTrace::resume() {
  const std::string ck = run_.out + "/checkpoint/trace.json";
  const nlohmann::json j = read_checkpoint_head(ck, run_.identity, {"steady_target", "scale"}, {"points"});
  rows_ = j.at("rows");
  steady_target_ = j.value("steady_target", 0.0);
  const nlohmann::json& scale = j.at("scale");
  if (!scale.is_array() || scale.size() != 3) fail("{}: the checkpoint's 'scale' must hold 3 numbers", ck);
  for (std::size_t c = 0; c < 3; ++c) {
    o_.scale[c] = scale.at(c).get<double>();
    if (!(o_.scale[c] > 0.0)) fail("{}: the checkpoint's arclength scale {} is not positive", ck, o_.scale[c]);
  }
  const int points = j.at("points").get<int>();
  if (points < 1 || points > 2) fail("{}: the checkpoint's 'points' = {} must be 1 or 2", ck, points);
  const std::string path = run_.out + "/checkpoint/" + j.at("state").get<std::string>();
  check_input_file(path, "trace checkpoint state", kMaxGridInputBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("{}: cannot read the trace checkpoint", path);
  for (int i = 0; i < points; ++i) previous_.push_back(read_branch_point(in, md_.size(), path));
  if (in.peek() != std::char_traits<char>::eof())
    fail("{}: the trace checkpoint has unexpected bytes at its end", path);
  spdlog::info("trace: resuming after {} points (M = {:.4f}) from {}", rows_.size(), previous_.back().lambda, ck);
}

void ArclengthTrace::first() {
  std::vector<double> p2;
  first_clock_.emplace();
  const TraceState s = first_point(model_, t_, sopts_, run_, start_, p2);
  steady_target_ = s.steady_target;
  if (!model_.hc.full_form) start_.w = model_.system(t_.mach_start)->rest_state(&s.wf);  // the full form has its own
  p_[0] = p2[0];
  p_[1] = p2[1];
  o_.scale[0] = t_.mach_scale > 0.0 ? t_.mach_scale : t_.mach_start;
  o_.scale[1] = std::abs(start_.mu);
  o_.scale[2] = std::abs(start_.omega);
}

void ArclengthTrace::set_hooks() {
  const std::vector<double>& w0 = previous_.empty() ? start_.w : previous_.back().w;
  const double m0 = previous_.empty() ? t_.mach_start : previous_.back().lambda;
  const coupling::AeroelasticDynamics& d0 = md_.at(m0);
  o_.hopf = hopf_options(model_.hc, d0, w0, md_.inner_params({p_[0], p_[1], m0}), k_);
  o_.hopf.form = stability::HopfForm::Full;
  o_.hopf.k_mu = k_;
  o_.hopf.equilibrium_direction = mach_direction(model_, d0.system().n_flow());
  if (t_.sequenced) {
    o_.method = stability::ContinuationMethod::Sequenced;
    o_.equilibrium = sequenced_equilibrium(model_, md_, t_, sopts_, steady_target_, k_);
  } else {
    o_.predict_equilibrium = predictor_equilibrium(model_, md_, t_, sopts_, steady_target_);
  }
  o_.on_failure = [](double ds, const stability::HopfBranchPoint& from, double wall_s, const std::string& why) {
    spdlog::info(
        "trace: the corrector from M {:.5f} with arclength step {:.4g} failed after {:.1f} s ({}); cutting the step",
        from.lambda, ds, wall_s, why);
  };
}

bool ArclengthTrace::on_point(const stability::HopfBranchPoint& pt) {
  std::vector<double> pp = p_;
  pp[k_] = pt.mu;
  pp[2] = pt.lambda;
  const std::vector<double> in = md_.inner_params(pp);
  nlohmann::json r = flutter_quantities(model_, pt.lambda, in[0], in[1], pt.omega);
  r["newton_steps"] = pt.newton_steps;
  r["linear_iterations"] = pt.linear_iterations;
  r["step"] = pt.ds;
  r["wall_s"] = pt.wall_s;
  r["fold"] = pt.fold;
  rows_.push_back(r);
  spdlog::info(
      "trace point {}: M {:.4f}, FSI {:.5f}, frequency ratio {:.5f}, arclength step {:.4g}{}, {} Newton / {} GMRES, "
      "{:.1f} s",
      rows_.size(), pt.lambda, r["fsi"].get<double>(), r["freq_ratio"].get<double>(), pt.ds,
      pt.fold ? " (fold in Mach)" : "", pt.newton_steps, pt.linear_iterations, pt.wall_s);
  if (first_clock_) trace_progress(t_, pt.lambda, rows_.size(), first_clock_->seconds());
  last_.push_back(pt);
  if (last_.size() > 2) last_.erase(last_.begin());
  checkpoint(run_, rows_,
             {{"mach", pt.lambda},
              {"points", last_.size()},
              {"scale", {o_.scale[0], o_.scale[1], o_.scale[2]}},
              {"steady_target", steady_target_}},
             [&](std::ostream& os) {
               for (const auto& q : last_) write_branch_point(os, q);
             });
  return true;
}

TraceStop ArclengthTrace::run() {
  if (run_.resume)
    resume();
  else
    first();
  set_hooks();
  const auto cb = [this](const stability::HopfBranchPoint& pt) { return on_point(pt); };
  stability::HopfBranch br;
  if (previous_.empty()) {
    std::vector<double> pp = p_;
    pp[k_] = start_.mu;
    stability::HopfBranchPoint first = stability::branch_start(start_, t_.mach_start, o_.ds0);
    first.newton_steps = start_.newton_steps;  // the row reports the first point's own solve
    first.wall_s = first_clock_->seconds();    // the eigen start included, as in the natural trace
    for (long it : start_.linear_iterations) first.linear_iterations += it;
    on_point(first);
    br = stability::continue_hopf_branch(md_, pp, {first}, o_, cb);
  } else {
    last_ = previous_;
    br = stability::continue_hopf_branch(md_, p_, previous_, o_, cb);
  }
  if (br.folds > 0) spdlog::info("trace: {} fold(s) in Mach followed", br.folds);
  if (br.completed) return {};
  return {br.stop, br.message};
}

}  // namespace

TraceStop trace_arclength(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts,
                          const TraceRun& run, nlohmann::json& rows) {
  return ArclengthTrace(model, t, sopts, run, rows).run();
}

}  // namespace aerohopf::flutter::detail
