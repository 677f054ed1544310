// Natural-parameter steps in Mach (the paper's method), by the stability layer's continuation:
// here the steady flow at each new Mach number, from the previous ones, on which the reduced Hopf
// system is solved. With trace.flow_ahead, the next point's steady flow (and the blocks its Hopf
// solve is made from) is solved on a second thread while this point's Hopf solve runs.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "aerohopf/core/error.hpp"
#include "trace_steps.hpp"

namespace aerohopf::flutter::detail {

namespace {

/// x(mach) = x + a (x - x_prev) on the secant through the last two points (a = 0 at the second).
double secant_factor(const FlowHistory& s, double mach) {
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

/// Shifts w, a flow at s.mach (a_used = 0) or the secant with factor a_used through the flows at
/// s.mach and s.prev_mach, to the free stream at `mach` exactly (flow::shift_state says why): the
/// secant alone leaves an O(dM^2) uniform offset, the last flow an O(dM) one.
void shift_to_mach(const HopfModel& model, const FlowHistory& s, double mach, double a_used, std::vector<double>& w) {
  const flow::Cons<double> u = free_stream_at(model, mach), uk = free_stream_at(model, s.mach);
  const flow::Cons<double> ukm = a_used != 0.0 ? free_stream_at(model, s.prev_mach) : uk;
  flow::Cons<double> d;
  for (int v = 0; v < flow::kNumVars; ++v) d[v] = u[v] - uk[v] - a_used * (uk[v] - ukm[v]);
  flow::shift_state(w, d);
}

/// Where the flow at `mach` starts: the secant through the last two flows (the error O(dM^2),
/// not O(dM)) when s.flow_start allows it and it is physical (a shock that moved a cell may make
/// it not), else the last flow; both shifted to the new free stream. `first` gets its FlowStart level.
std::vector<double> predicted_flow(const HopfModel& model, const FlowHistory& s, double mach, int& first) {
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
                           const FlowHistory& s) {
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

}  // namespace

/// The flow at `mach` from h, with the blocks of its Hopf solve built (on the flow-ahead thread,
/// off the Hopf solve's path; the same operations either way, so the rows are the same).
PointFlow NaturalFlows::prepared_flow(double mach, const FlowHistory& h) const {
  PointFlow f = solve_point_flow(model_, t_, sopts_, mach, h);
  if (f.error.empty()) f.dyn->prepare(f.w0.data());
  return f;
}

void NaturalFlows::ahead(double mach, FlowHistory from) {
  spdlog::debug("trace: solving the flow at M {:.4f} ahead, on a second thread", mach);
  ahead_ = std::async(std::launch::async, [this, mach, from = std::move(from)] { return prepared_flow(mach, from); });
}

/// The flow at `mach`: the one solved ahead if it is at this Mach number, else solved now.
PointFlow NaturalFlows::flow_at(double mach, const FlowHistory& h) {
  if (ahead_.valid()) {  // solved during the last point's Hopf solve
    PointFlow g = ahead_.get();
    if (g.mach == mach) {
      spdlog::debug("trace: M {:.4f}: the flow solved ahead is used", mach);
      return g;
    }
    spdlog::debug("trace: the flow solved ahead at M {:.4f} is not used (the next point is at M {:.4f})", g.mach, mach);
  }
  return prepared_flow(mach, h);
}

bool NaturalFlows::solve(const stability::NaturalStep& step, const std::vector<stability::HopfBranchPoint>& branch,
                         std::vector<double>& w, std::string& why) {
  const auto nf = static_cast<std::ptrdiff_t>(md_.n_flow());
  FlowHistory h;
  h.mach = branch.back().lambda;
  h.wf.assign(branch.back().w.begin(), branch.back().w.begin() + nf);
  if (branch.size() >= 2) {
    const stability::HopfBranchPoint& prev = branch[branch.size() - 2];
    h.prev_mach = prev.lambda;
    h.prev_wf.assign(prev.w.begin(), prev.w.begin() + nf);
  }
  h.flow_start = flow_start;
  h.steady_target = steady_target;
  PointFlow f = flow_at(step.lambda, h);
  flow_start = f.flow_start;  // a stalled start is not tried again, whatever the point does
  if (!f.error.empty()) {
    why = f.error;
    return false;
  }
  if (t_.flow_ahead && step.lambda_next != 0.0 && static_cast<int>(branch.size()) + 1 < t_.max_points) {
    FlowHistory after;  // as the next step will start, if this point converges
    after.mach = step.lambda;
    after.prev_mach = h.mach;
    after.wf = f.wf;
    after.prev_wf = std::move(h.wf);
    after.flow_start = f.flow_start;
    after.steady_target = steady_target;
    ahead(step.lambda_next, std::move(after));
  }
  w = std::move(f.w0);
  md_.adopt(step.lambda, std::move(f.sys), std::move(f.dyn));
  return true;
}

}  // namespace aerohopf::flutter::detail
