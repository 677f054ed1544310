// The [trace] table: its schema and its reader.
#include <algorithm>

#include "aerohopf/core/error.hpp"
#include "aerohopf/flutter/boundary_trace.hpp"

namespace aerohopf::flutter {

// Kept whole: the [trace] keys as one list, in the order docs/case_file.md shows them.
const TableSchema& trace_schema() {
  const TraceCase d;
  static const TableSchema t{
      "trace",
      "The flutter boundary against Mach (`trace`; see [solvers.md](solvers.md#the-flutter-boundary)).",
      {
          choice("method", "natural", {"natural", "arclength", "sequenced"},
                 "natural-parameter steps in Mach; pseudo-arclength continuation with the fully coupled corrector; "
                 "pseudo-arclength with the sequenced corrector"),
          number("mach_start", d.mach_start, "the first Mach number").range(0.05, 5.0),
          number("mach_end", d.mach_end, "the last Mach number").range(0.05, 5.0),
          number("mach_step", d.step, "the first step").range(1e-6, 1.0),
          number("min_step", d.min_step, "the step's lower bound")
              .range(1e-8, 1.0)
              .computed_default(fmt::format("{} (or `mach_step` if smaller)", number_text(d.min_step))),
          number("max_step", d.max_step, "the step's upper bound")
              .range(1e-6, 1.0)
              .computed_default(fmt::format("{} (or `mach_step` if larger)", number_text(d.max_step))),
          integer("target_newton_steps", d.target_newton_steps,
                  "the step is multiplied by target / steps taken, within 0.5 to 2")
              .range(1, 50),
          integer("max_points", d.max_points, "points at most").range(1, 100000),
          number("max_jump", d.max_jump,
                 "a step whose Hopf parameter or frequency differs, relative, by more than this from both the last "
                 "point's and the secant prediction's is rejected as a jump to another branch, and halved")
              .range(1e-6, 10.0)
              .was("max_change"),
          number("mach_scale", d.mach_scale,
                 "arclength: Mach's unit in the step length and the secant's turn; 0: `mach_start` (the Isogai case "
                 "sets 0.01, since its boundary's features are 0.001 to 0.003 wide in Mach)")
              .range(0.0, 10.0),
          number("warm_cfl_start", d.warm_cfl,
                 "the CFL a later point's steady solve starts at (see [solvers.md](solvers.md#the-flutter-boundary))")
              .range(1e-3, 1e12),
          integer("warm_startup_order", d.warm_order,
                  "2: the warm solves go straight to the second-order residual; 1 puts them through the first-order "
                  "start-up, which undoes most of the predictor")
              .range(1, 2),
          integer("warm_preconditioner_interval", d.warm_preconditioner_interval,
                  "`steady.preconditioner_interval` of the natural steps' warm solves (from a predicted flow the "
                  "first-order Jacobian hardly moves)")
              .range(1, 1000),
          number("newton_forcing", d.newton_forcing,
                 "the later points' Hopf Newton steps solve each linear system to this relative tolerance; 0: "
                 "Eisenstat-Walker")
              .range(0.0, 0.5),
          boolean("flow_ahead", d.flow_ahead,
                  "natural steps: solve the next point's steady flow (and the blocks its Hopf solve is made from) on "
                  "a second thread while this point's Hopf solve runs; the rows are the same either way")
              .computed_default("true on a machine with two cores or more"),
          numbers("speed_of_sound_mach", {},
                  "wings: U_inf = a(M) M with a(M) linear between the table's points and constant beyond; empty: "
                  "`aeroelastic.speed_m_s` throughout; Mach increasing")
              .range(0.0, 10.0),
          numbers("speed_of_sound_m_s", {}, "a(M) at `speed_of_sound_mach`, as many values").range(0.0, 1e6).in("m/s"),
          numbers("experiment_mach", {}, "experimental points drawn on `boundary.png`: Mach").range(0.0, 10.0),
          numbers("experiment_fsi", {}, "their flutter speed index, as many values").range(0.0, 1e6),
          numbers("experiment_freq_ratio", {}, "their frequency ratio, as many values").range(0.0, 1e6),
      }};
  return t;
}

namespace {

std::vector<double> same_length(const Section& s, const char* key, std::size_t n) {
  std::vector<double> v = s.numbers(key);
  if (v.size() != n) fail("{}: trace.{} has {} values, its Mach list {}", s.where(key), key, v.size(), n);
  return v;
}

}  // namespace

TraceCase read_trace_case(const CaseFile& cf) {
  TraceCase t;
  const Section s = cf.section(trace_schema());
  t.mach_start = s.number("mach_start");
  t.mach_end = s.number("mach_end");
  t.step = s.number("mach_step");
  t.min_step = s.number("min_step", std::min(t.min_step, t.step));
  t.max_step = s.number("max_step", std::max(t.max_step, t.step));
  if (t.min_step > t.step)
    fail("{}: trace.min_step = {} exceeds trace.mach_step = {}", s.where("min_step"), t.min_step, t.step);
  if (t.max_step < t.step)
    fail("{}: trace.max_step = {} is below trace.mach_step = {}", s.where("max_step"), t.max_step, t.step);
  t.mach_scale = s.number("mach_scale");
  t.target_newton_steps = s.integer("target_newton_steps");
  t.max_points = s.integer("max_points");
  t.max_jump = s.number("max_jump");
  const std::string method = s.choice("method");
  t.arclength = method != "natural";
  t.sequenced = method == "sequenced";
  t.warm_cfl = s.number("warm_cfl_start");
  t.warm_order = s.integer("warm_startup_order");
  t.warm_preconditioner_interval = s.integer("warm_preconditioner_interval");
  t.newton_forcing = s.number("newton_forcing");
  t.flow_ahead = s.boolean("flow_ahead", default_threads() > 1);
  t.sos_mach = s.numbers("speed_of_sound_mach");
  t.sos_m_s = same_length(s, "speed_of_sound_m_s", t.sos_mach.size());
  for (std::size_t i = 1; i < t.sos_mach.size(); ++i)
    if (!(t.sos_mach[i] > t.sos_mach[i - 1]))
      fail("{}: trace.speed_of_sound_mach must increase", s.where("speed_of_sound_mach"));
  t.exp_mach = s.numbers("experiment_mach");
  t.exp_fsi = same_length(s, "experiment_fsi", t.exp_mach.size());
  t.exp_freq = same_length(s, "experiment_freq_ratio", t.exp_mach.size());
  s.finish();
  if (t.mach_end == t.mach_start) fail("{}: trace.mach_end equals trace.mach_start", s.where("mach_end"));
  return t;
}

}  // namespace aerohopf::flutter
