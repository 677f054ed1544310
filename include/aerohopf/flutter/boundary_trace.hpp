#pragma once
// The flutter boundary against Mach number (`aerohopf trace`). The first point is found as a
// flutter point is (steady flow, eigen start, Hopf solve); the later ones by the stability layer's
// continuation (stability::continue_hopf_branch) in (M, Hopf parameter): natural steps in Mach
// (the paper's method: the steady flow at each Mach number, then the reduced Hopf system on it),
// or pseudo-arclength with the fully coupled or the sequenced corrector. After every point
// the trace writes boundary.csv and a checkpoint (checkpoint/trace.json with the rows,
// checkpoint/state_N.bin with the state) that a resumed trace continues from, giving the same
// rows as an uninterrupted one.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aerohopf/core/case_file.hpp"
#include "aerohopf/core/option_schema.hpp"
#include "aerohopf/flow/steady_solver.hpp"
#include "aerohopf/flutter/flutter_point.hpp"
#include "aerohopf/stability/hopf_continuation.hpp"

namespace aerohopf::flutter {

/// [trace]: the Mach range and step control, the free-stream speed along the trace, and the
/// experimental points drawn on the plot.
struct TraceCase {
  double mach_start = 0.9, mach_end = 0.98, step = 0.02, min_step = 0.0025, max_step = 0.05;
  int target_newton_steps = 6, max_points = 100;
  double max_jump = 0.1;  ///< relative change of the Hopf parameter or frequency per step above which a point is a jump
  bool arclength = false;  ///< pseudo-arclength in (M, mu); else natural steps in M
  bool sequenced = false;  ///< arclength with the sequenced corrector (equilibrium, then Hopf); else fully coupled
  /// Arclength: the Mach number's unit in the step length and the secant's turn (0: mach_start).
  /// The Hopf parameter's and frequency's units are their first point's values. A boundary whose
  /// features are narrow in Mach (the Isogai dip: a peak 0.003 wide) wants a smaller unit, or it
  /// looks like a spike whose tip only steps of 1e-5 get round.
  double mach_scale = 0.0;
  double warm_cfl = 1000.0;  ///< steady.cfl_start for a steady flow started from the previous point's
  /// The natural steps' warm steady solves: 2, straight on the second-order residual; 1, through
  /// the first-order start-up, which moves the flow to the first-order solution and so throws
  /// most of the predictor's accuracy away (AGARD coarse: 9 steps a point, where 2 takes 5-6).
  int warm_order = 2;
  /// The natural steps' warm steady solves: steps between first-order Jacobian assemblies for the
  /// block ILU (steady.preconditioner_interval): from a predicted flow the Jacobian hardly moves.
  int warm_preconditioner_interval = 3;
  /// The later points' Hopf Newton: linear solves to this constant relative tolerance (0:
  /// Eisenstat-Walker, whose first tolerance of 0.5 wastes a step on the predictor's O(0.1) residual).
  double newton_forcing = 1e-2;
  /// Natural steps: solve the next point's steady flow on a second thread while this point's Hopf
  /// solve runs (it depends only on the last two flows). The rows are the same either way.
  /// The case's default: on where the machine has two cores or more.
  bool flow_ahead = true;
  std::vector<double> sos_mach, sos_m_s;  ///< speed of sound against Mach (wings); empty: constant speed
  std::vector<double> exp_mach, exp_fsi, exp_freq;
};

const TableSchema& trace_schema();
TraceCase read_trace_case(const CaseFile& cf);

/// Why a trace stopped: the reason, and the message that says it in words.
struct TraceStop {
  stability::BranchStop reason = stability::BranchStop::completed;
  std::string message = "reached trace.mach_end";
};

/// The first point's eigen start at its steady equilibrium w0 and parameters p (the Hopf
/// parameter p[k]); the caller chooses what it writes (the app: sweep.csv and sweep.png).
using TraceStart =
    std::function<stability::HopfGuess(const coupling::AeroelasticDynamics& dyn, const std::vector<double>& w0,
                                       const std::vector<double>& p, std::size_t k)>;

/// Where and how a trace runs: its output directory (boundary.csv, checkpoint/), whether it
/// continues the checkpoint there, the problem's identity the checkpoint must match
/// (problem_identity in trace_checkpoint.hpp) and the first point's eigen start.
struct TraceRun {
  std::string out;
  bool resume = false;
  nlohmann::json identity;
  TraceStart start;
};

/// Traces the boundary of `model` over [t.mach_start, t.mach_end]; `rows` gets one object of
/// flutter quantities (flutter_quantities) per point, with the solver's counts. Throws
/// aerohopf::Error when the first point fails or a checkpoint is refused.
TraceStop trace_boundary(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts,
                         const TraceRun& run, nlohmann::json& rows);

}  // namespace aerohopf::flutter
