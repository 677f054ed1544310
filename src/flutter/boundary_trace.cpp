// The boundary trace's entry point and what its two methods share.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "aerohopf/core/atomic_file.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/core/progress.hpp"
#include "trace_steps.hpp"

namespace aerohopf::flutter {

namespace detail {

namespace {

const char* kColumns[] = {"mach",  "mu",    "rho_inf",     "U_inf",      "fsi",          "freq_ratio",
                          "omega", "k",     "speed_ratio", "mass_ratio", "newton_steps", "linear_iterations",
                          "step",  "wall_s"};

std::string boundary_csv(const nlohmann::json& rows) {
  std::ostringstream o;
  for (std::size_t c = 0; c < std::size(kColumns); ++c) o << (c ? "," : "") << kColumns[c];
  o << "\n";
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < std::size(kColumns); ++c) {
      o << (c ? "," : "");
      const auto it = r.find(kColumns[c]);
      if (it == r.end()) continue;  // e.g. rho_inf for the pitch-plunge model
      if (it->is_number_integer())
        o << it->get<long>();
      else
        o << fmt::format("{:.10g}", it->get<double>());
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace

/// U(M) / U_ref: the speed of sound table times M over the case's speed (wings), or 1.
double speed_ratio_at(const TraceCase& t, const HopfCase& hc, double mach) {
  if (hc.pitch_plunge || t.sos_mach.empty()) return 1.0;
  const auto& x = t.sos_mach;
  const auto& y = t.sos_m_s;
  double a = y.front();
  if (mach >= x.back())
    a = y.back();
  else if (mach > x.front()) {
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), mach) - x.begin());
    a = y[i - 1] + (mach - x[i - 1]) * (y[i] - y[i - 1]) / (x[i] - x[i - 1]);
  }
  return a * mach / hc.speed_m_s;
}

/// The steady solver's options for a flow started from a nearby one (the previous point's).
flow::SteadyOptions warm_steady_options(const flow::SteadyOptions& sopts, const TraceCase& t, double target) {
  flow::SteadyOptions warm = sopts;  // start at a large CFL
  warm.cfl_start = std::max(sopts.cfl_start, t.warm_cfl);
  warm.target_residual = target;  // as accurate as the first point's, not 10 orders below its start
  // A warm start that stops improving is abandoned early: the free-stream start costs less than
  // the 15 default stall steps at the largest CFL (AGARD coarse beyond M 1).
  warm.stall_steps = std::min(sopts.stall_steps, 5);
  // ... and counted from CFL 1e5, not 1e7: a stalled warm start beyond M 1 cycles at a residual
  // of ~1e-2 from CFL ~3e5 on (AGARD coarse), and 1e7 took another 9 steps to reach.
  if (sopts.stall_cfl == 0.0) warm.stall_cfl = 100.0 * warm.cfl_start;
  return warm;
}

flow::Cons<double> free_stream_at(const HopfModel& model, double mach) {
  flow::FlowOptions fo = model.fopts;
  fo.mach = mach;
  return flow::free_stream(fo);
}

TraceState first_point(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts,
                       const TraceRun& run, stability::HopfResult& h, std::vector<double>& p,
                       const std::function<void(const TraceState&)>& on_flow) {
  const HopfCase& hc = model.hc;
  const auto sys = model.system(t.mach_start);
  TraceState s;
  flow::SteadyResult st;
  const std::vector<double> w0 = steady_equilibrium(*sys, s.wf, sopts, &st);
  s.steady_target = st.residual;
  if (on_flow) on_flow(s);
  const coupling::AeroelasticDynamics dyn(*sys, hc.dynamics);
  const std::size_t k = hc.sweep_speed ? 1 : 0;
  p = {model.mu_fixed, speed_ratio_at(t, hc, t.mach_start)};
  const stability::HopfGuess g = run.start(dyn, w0, p, k);
  nlohmann::json first_order;
  h = solve_flutter_point(hc, dyn, p, g, point_options(hc, hopf_options(hc, dyn, w0, p, k)), sopts, first_order);
  if (!h.converged) fail("the first point of the trace (M = {}) did not converge: {}", t.mach_start, h.message);
  s.q = g.q;
  return s;
}

void checkpoint(const TraceRun& run, const nlohmann::json& rows, nlohmann::json head,
                const std::function<void(std::ostream&)>& write_point_state) {
  const std::string& out = run.out;
  make_directories(out + "/checkpoint");
  head["problem"] = run.identity;
  const std::string state = fmt::format("state_{}.bin", rows.size());
  write_file_atomically(out + "/checkpoint/" + state, write_point_state);
  head["rows"] = rows;
  head["state"] = state;
  write_text_atomically(out + "/checkpoint/trace.json", head.dump(1));
  std::remove(fmt::format("{}/checkpoint/state_{}.bin", out, rows.size() - 1).c_str());
  write_text_atomically(out + "/boundary.csv", boundary_csv(rows));
}

/// How far the trace is in Mach, and the time left at the rate so far.
void trace_progress(const TraceCase& t, double mach, std::size_t points, double elapsed_s) {
  const double frac = std::clamp((mach - t.mach_start) / (t.mach_end - t.mach_start), 0.0, 1.0);
  const std::string left = time_left(elapsed_s, frac, 1.0);
  spdlog::info("trace: {} point{} to M {:.4f}, {:.0f} % of M {:.4f} to {:.4f}, {:.1f} s{}{}", points,
               points == 1 ? "" : "s", mach, 100.0 * frac, t.mach_start, t.mach_end, elapsed_s,
               left.empty() ? "" : "; ", left);
}

}  // namespace detail

TraceStop trace_boundary(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts,
                         const TraceRun& run, nlohmann::json& rows) {
  AEROHOPF_CHECK(static_cast<bool>(run.start), "trace_boundary: no eigen start given");
  rows = nlohmann::json::array();
  return t.arclength ? detail::trace_arclength(model, t, sopts, run, rows)
                     : detail::trace_natural(model, t, sopts, run, rows);
}

}  // namespace aerohopf::flutter
