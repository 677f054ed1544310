// Natural-parameter steps in Mach (the paper's method): the steady flow re-solved at the new Mach
// number from the previous ones, and the reduced Hopf system from the previous point's mode,
// parameter and frequency. The Mach step adapts to the Newton steps taken, and a failed point
// halves it. With trace.flow_ahead, the next point's steady flow (and the blocks its Hopf solve is
// made from) is solved on a second thread while this point's Hopf solve runs: it depends only on
// the last two flows, so the rows are the same either way.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <memory>

#include "aerohopf/core/error.hpp"
#include "aerohopf/flutter/trace_rules.hpp"
#include "trace_steps.hpp"

namespace aerohopf::flutter::detail {

namespace {

/// x(mach) = x + a (x - x_prev) on the secant through the last two points (a = 0 at the second).
double secant_factor(const TraceState& s, double mach) {
  return s.prev_mach != 0.0 ? (mach - s.mach) / (s.mach - s.prev_mach) : 0.0;
}
double secant(double x, double x_prev, double a) { return x + a * (x - x_prev); }
/// secant() of each entry (x itself where there is no x_prev).
std::vector<double> extrapolate(const std::vector<double>& x, const std::vector<double>& x_prev, double a) {
  std::vector<double> y = x;
  if (a != 0.0 && x_prev.size() == x.size())
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = secant(x[i], x_prev[i], a);
  return y;
}

/// One point's steady flow: the system at its Mach number, the rest state on the converged flow,
/// and the flow (the next point's predictor). Depends only on the last two points' flows, so the
/// next point's flow can be solved while this point's Hopf solve runs (trace.flow_ahead).
struct PointFlow {
  double mach = 0.0;
  std::unique_ptr<coupling::AeroelasticSystem> sys;
  /// The dynamics on sys for the Hopf solve; on the flow-ahead thread, with its products' blocks
  /// at w0 already built (AeroelasticDynamics::prepare).
  std::unique_ptr<coupling::AeroelasticDynamics> dyn;
  std::vector<double> w0, wf;
  FlowStart flow_start;  ///< s.flow_start after this flow's starts
  std::string error;     ///< why the flow failed (empty: it converged)
};

/// Shifts w, a flow at s.mach (a_used = 0) or the secant with factor a_used through the flows at
/// s.mach and s.prev_mach, to the free stream at `mach` exactly (flow::shift_state says why): the
/// secant alone leaves an O(dM^2) uniform offset, the last flow an O(dM) one.
void shift_to_mach(const HopfModel& model, const TraceState& s, double mach, double a_used, std::vector<double>& w) {
  const flow::Cons<double> u = free_stream_at(model, mach), uk = free_stream_at(model, s.mach);
  const flow::Cons<double> ukm = a_used != 0.0 ? free_stream_at(model, s.prev_mach) : uk;
  flow::Cons<double> d;
  for (int v = 0; v < flow::kNumVars; ++v) d[v] = u[v] - uk[v] - a_used * (uk[v] - ukm[v]);
  flow::shift_state(w, d);
}

/// Where the flow at `mach` starts: the secant through the last two flows (the error O(dM^2),
/// not O(dM)) when s.flow_start allows it and it is physical (a shock that moved a cell may make
/// it not), else the last flow; both shifted to the new free stream. `first` gets its FlowStart level.
std::vector<double> predicted_flow(const HopfModel& model, const TraceState& s, double mach, int& first) {
  std::vector<double> wf = s.wf;
  shift_to_mach(model, s, mach, 0.0, wf);
  first = std::max(s.flow_start.level, 1);
  if (s.flow_start.level == 0 && !s.prev_wf.empty()) {
    const double a = secant_factor(s, mach);
    std::vector<double> x = extrapolate(s.wf, s.prev_wf, a);
    shift_to_mach(model, s, mach, a, x);
    if (flow::physical_state(x)) {
      wf = std::move(x);
      first = 0;
    }
  }
  return wf;
}

/// The steady flow at `mach` from the flows in s (s.wf at s.mach, s.prev_wf at s.prev_mach):
/// reads only s.mach, s.prev_mach, s.wf, s.prev_wf, s.flow_start and s.steady_target.
PointFlow solve_point_flow(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts, double mach,
                           const TraceState& s) {
  PointFlow f;
  f.mach = mach;
  f.flow_start = s.flow_start;
  try {
    f.sys = model.system(mach);
    int first = 0;
    std::vector<double> wf = predicted_flow(model, s, mach, first);
    flow::SteadyOptions warm = warm_steady_options(sopts, t, s.steady_target);
    // Only here, not in the arclength correctors' equilibria. There a kept Jacobian cut the first
    // step of the incidence case on AGARD tiny (M 0.60 -> 0.62 became 0.61): the sequenced
    // corrector's 7th step found no line-search step below a scaled Hopf residual of 8.5e-8, most
    // likely the floor its static equilibria leave: they stop anywhere in the two orders below
    // their target, which moves with the solver's path (with a Jacobian every step, below ftol).
    warm.preconditioner_interval = t.warm_preconditioner_interval;
    warm.startup_order = t.warm_order;
    // From the predicted flow; if that fails, from the last flow itself (and no predictor from
    // then on); last, from the free stream.
    for (int start = first; start <= 2 && f.w0.empty(); ++start) {
      if (start == 2) {
        wf.clear();
        f.w0 = steady_equilibrium(*f.sys, wf, sopts);
        break;
      }
      if (start == 1 && first == 0) {
        wf = s.wf;
        shift_to_mach(model, s, mach, 0.0, wf);
      }
      try {
        f.w0 = steady_equilibrium(*f.sys, wf, warm);
        f.flow_start.converged(start);
      } catch (const Error& e) {  // e.g. a shock that moves too far at once
        f.flow_start.stalled(start);
        spdlog::warn("trace: the steady flow at M {:.4f} from the {} (CFL {:g}) failed ({}); again from the {}{}", mach,
                     start == 0 ? "secant through the last two flows" : "last point's flow", warm.cfl_start, e.what(),
                     start == 0 ? "last point's flow" : "free stream",
                     start == 0                ? ", and without the secant from here on"
                     : f.flow_start.level == 2 ? ", as all later points will be (two stalls in a row)"
                                               : "");
      }
    }
    f.wf = std::move(wf);
    f.dyn = std::make_unique<coupling::AeroelasticDynamics>(*f.sys, model.hc.dynamics);
  } catch (const Error& e) {
    f.error = e.what();
    f.w0.clear();
  }
  return f;
}

/// One traced point: the Hopf solve from s on the point's flow f (solve_point_flow). Returns false
/// (with the reason) if the flow or the Hopf solve failed.
bool solve_point(const HopfModel& model, const TraceCase& t, PointFlow& f, TraceState& s, stability::HopfResult& h,
                 std::vector<double>& p, std::string& why) {
  s.flow_start = f.flow_start;
  if (!f.error.empty()) {
    why = f.error;
    return false;
  }
  const double mach = f.mach;
  try {
    const std::vector<double>& w0 = f.w0;
    const double a = secant_factor(s, mach);
    const std::size_t k = model.hc.sweep_speed ? 1 : 0;
    p = {model.mu_fixed, speed_ratio_at(t, model.hc, mach)};
    stability::HopfGuess g;
    g.w = w0;
    g.P1 = extrapolate(s.P1, s.prev_P1, a);
    g.P2 = extrapolate(s.P2, s.prev_P2, a);
    g.q = s.q;
    g.mu = secant(s.value, s.prev_value, a);
    g.omega = secant(s.omega, s.prev_omega, a);
    Stopwatch hopf_clock;
    stability::HopfOptions ho = hopf_options(model.hc, *f.dyn, w0, p, k);
    if (t.newton_forcing > 0.0) {
      ho.newton.forcing = stability::NewtonOptions::Forcing::Constant;
      ho.newton.eta = t.newton_forcing;
    }
    h = stability::solve_hopf(*f.dyn, p, g, ho);
    if (spdlog::should_log(spdlog::level::debug)) {
      std::string hist, lin;
      for (double r : h.residual_history) hist += fmt::format(" {:.1e}", r);
      for (long l : h.linear_iterations) lin += fmt::format(" {}", l);
      spdlog::debug("trace: M {:.4f}: Hopf solve {:.1f} s, {} attempt(s), Newton residuals{}; GMRES per step{}", mach,
                    hopf_clock.seconds(), h.attempts, hist, lin);
    }
    if (!h.converged) {
      why = h.message;
      return false;
    }
    s.prev_wf = std::move(s.wf);
    s.wf = std::move(f.wf);
    return true;
  } catch (const Error& e) {
    why = e.what();
    return false;
  }
}

/// The Mach number a step of `step` from `from` reaches, stopping at trace.mach_end. The flow
/// solved ahead is used only where its Mach number equals the point's, so both come from here.
double step_end(const TraceCase& t, double from, double step) {
  const double dir = t.mach_end > t.mach_start ? 1.0 : -1.0;
  return from + dir * std::min(step, dir * (t.mach_end - from));
}

/// solve_point_flow(model, t, sopts, mach, after) on a second thread.
std::future<PointFlow> flow_ahead(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts,
                                  double mach, TraceState after) {
  spdlog::debug("trace: solving the flow at M {:.4f} ahead, on a second thread", mach);
  return std::async(std::launch::async, [&model, &t, &sopts, mach, after = std::move(after)] {
    PointFlow f = solve_point_flow(model, t, sopts, mach, after);
    if (f.error.empty()) f.dyn->prepare(f.w0.data());  // off the Hopf solve's path too
    return f;
  });
}

/// The step after a point that took `step` and row["newton_steps"] Newton steps: toward
/// trace.target_newton_steps, by a factor 0.5-1.5, within [min_step, max_step].
double next_step(const TraceCase& t, double step, const nlohmann::json& row) {
  const long newton = row.at("newton_steps").get<long>();
  const double grow =
      std::clamp(static_cast<double>(t.target_newton_steps) / static_cast<double>(std::max(1L, newton)), 0.5, 1.5);
  return std::clamp(step * grow, t.min_step, t.max_step);
}

/// The natural trace: its state between points, the flow solved ahead, the rows and the checkpoint.
class NaturalTrace {
 public:
  NaturalTrace(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts, const TraceRun& run,
               nlohmann::json& rows)
      : model_(model), t_(t), sopts_(sopts), run_(run), rows_(rows), dir_(t.mach_end > t.mach_start ? 1.0 : -1.0) {}
  TraceStop run();

 private:
  void resume();
  void first();
  PointFlow flow_at(double mach);
  void start_ahead(double mach, double step, const PointFlow& f);
  bool jumped(const stability::HopfResult& h, double mach, std::string& why) const;
  void accept(double mach, const stability::HopfResult& h, const std::vector<double>& p, double step, double seconds,
              TraceState& s);
  void save() const;

  const HopfModel& model_;
  const TraceCase& t_;
  const flow::SteadyOptions& sopts_;
  const TraceRun& run_;
  nlohmann::json& rows_;
  const double dir_;
  Stopwatch clock_;
  TraceState s_;
  std::future<PointFlow> ahead_;  // the next point's flow, solved on a second thread (trace.flow_ahead)
};

void NaturalTrace::resume() {
  const std::string ck = run_.out + "/checkpoint/trace.json";
  const auto sys = model_.system(t_.mach_start);
  const nlohmann::json j = read_checkpoint_head(ck, run_.identity, {"steady_target"}, {"flow_start", "warm_stalls"});
  rows_ = j.at("rows");
  s_ = read_state(run_.out + "/checkpoint/" + j.at("state").get<std::string>(), sys->n_flow(), sys->size());
  s_.steady_target = j.value("steady_target", 0.0);
  s_.flow_start.level = j.value("flow_start", 0);
  s_.flow_start.warm_stalls = j.value("warm_stalls", 0);
  spdlog::info("trace: resuming after {} points (M = {:.4f}) from {}", rows_.size(), s_.mach, ck);
}

void NaturalTrace::first() {
  stability::HopfResult h;
  std::vector<double> p;
  s_ = first_point(model_, t_, sopts_, run_, h, p, [&](const TraceState& s) {
    if (!t_.flow_ahead || t_.max_points <= 1) return;
    TraceState after;  // as the loop in run() will start the second point (step t.step)
    after.mach = t_.mach_start;
    after.wf = s.wf;
    after.steady_target = s.steady_target;
    ahead_ = flow_ahead(model_, t_, sopts_, step_end(t_, t_.mach_start, t_.step), std::move(after));
  });
  s_.step = t_.step;
  accept(t_.mach_start, h, p, 0.0, clock_.seconds(), s_);
  save();
}

/// The flow at `mach`: the one solved ahead if it is at this Mach number, else solved now.
PointFlow NaturalTrace::flow_at(double mach) {
  if (ahead_.valid()) {  // solved during the last point's Hopf solve
    PointFlow g = ahead_.get();
    if (g.mach == mach) {
      spdlog::debug("trace: M {:.4f}: the flow solved ahead is used", mach);
      return g;
    }
    spdlog::debug("trace: the flow solved ahead at M {:.4f} is not used (the next point is at M {:.4f})", g.mach, mach);
  }
  return solve_point_flow(model_, t_, sopts_, mach, s_);
}

/// The next point's flow, while this one's Hopf solve runs: from this flow f and the last one, at
/// the Mach number the step control will most likely choose (the step as after the last point).
void NaturalTrace::start_ahead(double mach, double step, const PointFlow& f) {
  if (!t_.flow_ahead || !f.error.empty() || static_cast<int>(rows_.size()) + 1 >= t_.max_points ||
      dir_ * (t_.mach_end - mach) <= 1e-12)
    return;
  TraceState after;  // the flow part of the state after this point (solve_point_flow reads no more)
  after.mach = mach;
  after.prev_mach = s_.mach;
  after.wf = f.wf;
  after.prev_wf = s_.wf;
  after.flow_start = f.flow_start;
  after.steady_target = s_.steady_target;
  ahead_ = flow_ahead(model_, t_, sopts_, step_end(t_, mach, next_step(t_, step, rows_.back())), std::move(after));
}

/// Natural steps cannot follow a fold in Mach: past one, Newton lands on another branch.
bool NaturalTrace::jumped(const stability::HopfResult& h, double mach, std::string& why) const {
  const TraceState& s = s_;
  const double a = secant_factor(s, mach);
  const double mu_pred = secant(s.value, s.prev_value, a), om_pred = secant(s.omega, s.prev_omega, a);
  if (!is_jump(h.mu, s.value, mu_pred, t_.max_jump) && !is_jump(h.omega, s.omega, om_pred, t_.max_jump)) return false;
  why = fmt::format(
      "the point jumped ({} {:.6g} -> {:.6g}, predicted {:.6g}; omega {:.6g} -> {:.6g}, predicted "
      "{:.6g}; trace.max_jump = {}): another branch, or a fold in Mach",
      model_.hc.sweep_speed ? "U/U_ref" : "mu", s.value, h.mu, mu_pred, s.omega, h.omega, om_pred, t_.max_jump);
  return true;
}

void NaturalTrace::accept(double mach, const stability::HopfResult& h, const std::vector<double>& p, double step,
                          double seconds, TraceState& s) {
  const bool speed = model_.hc.sweep_speed;
  nlohmann::json r = flutter_quantities(model_, mach, speed ? p[0] : h.mu, speed ? h.mu : p[1], h.omega);
  long gmres = 0;
  for (long it : h.linear_iterations) gmres += it;
  r["newton_steps"] = h.newton_steps;
  r["linear_iterations"] = gmres;
  r["step"] = step;
  r["wall_s"] = seconds;
  rows_.push_back(r);
  spdlog::info(
      "trace point {}: M {:.4f}, FSI {:.5f}, frequency ratio {:.5f}, step {:.4g}, {} Newton / {} GMRES, "
      "{:.1f} s",
      rows_.size(), mach, r["fsi"].get<double>(), r["freq_ratio"].get<double>(), step, h.newton_steps, gmres, seconds);
  if (!s.P1.empty()) {
    s.prev_mach = s.mach;
    s.prev_value = s.value;
    s.prev_omega = s.omega;
    s.prev_P1 = std::move(s.P1);
    s.prev_P2 = std::move(s.P2);
  }
  s.mach = mach;
  s.value = h.mu;
  s.omega = h.omega;
  s.P1 = h.P1;
  s.P2 = h.P2;
}

/// The natural trace's checkpoint: the point's state (flow, mode, the point before).
void NaturalTrace::save() const {
  checkpoint(run_, rows_,
             {{"mach", s_.mach},
              {"steady_target", s_.steady_target},
              {"flow_start", s_.flow_start.level},
              {"warm_stalls", s_.flow_start.warm_stalls}},
             [&](std::ostream& o) { write_state(o, s_); });
}

TraceStop NaturalTrace::run() {
  if (run_.resume)
    resume();
  else
    first();
  while (dir_ * (t_.mach_end - s_.mach) > 1e-12) {
    if (static_cast<int>(rows_.size()) >= t_.max_points)
      return {stability::BranchStop::max_points, fmt::format("trace.max_points = {} reached", t_.max_points)};
    const double step = std::min(s_.step, dir_ * (t_.mach_end - s_.mach));
    const double mach = step_end(t_, s_.mach, s_.step);
    Stopwatch point_clock;
    PointFlow f = flow_at(mach);
    start_ahead(mach, step, f);
    TraceState next = s_;
    stability::HopfResult h;
    std::vector<double> p;
    std::string why;
    bool ok = solve_point(model_, t_, f, next, h, p, why);
    s_.flow_start = next.flow_start;  // a stalled start is not tried again, whatever the point did
    if (ok && jumped(h, mach, why)) ok = false;
    if (!ok) {
      spdlog::warn("trace: M {:.4f} failed with step {:.4g} ({}); halving the step", mach, step, why);
      s_.step = 0.5 * step;
      if (s_.step < t_.min_step)
        return {stability::BranchStop::step_too_small,
                fmt::format("the step fell below trace.min_step = {} at M = {:.4f}: {}", t_.min_step, mach, why)};
      continue;
    }
    accept(mach, h, p, step, point_clock.seconds(), next);
    trace_progress(t_, mach, rows_.size(), clock_.seconds());
    next.step = next_step(t_, step, rows_.back());
    s_ = std::move(next);
    save();
  }
  return {};
}

}  // namespace

TraceStop trace_natural(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts,
                        const TraceRun& run, nlohmann::json& rows) {
  return NaturalTrace(model, t, sopts, run, rows).run();
}

}  // namespace aerohopf::flutter::detail
