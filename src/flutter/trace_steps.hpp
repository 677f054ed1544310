#pragma once
// Internal to the flutter module: what the natural and the arclength boundary traces share (the
// first point, the free stream and speed along the trace, the warm steady solves, the checkpoint
// and the progress line), and the two traces themselves (natural_trace.cpp, arclength_trace.cpp).
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "aerohopf/core/resources.hpp"
#include "aerohopf/flow/euler_system.hpp"
#include "aerohopf/flutter/boundary_trace.hpp"
#include "aerohopf/flutter/trace_checkpoint.hpp"

namespace aerohopf::flutter::detail {

/// U(M) / U_ref: the speed of sound table times M over the case's speed (wings), or 1.
double speed_ratio_at(const TraceCase& t, const HopfCase& hc, double mach);
/// The free stream of the model's flow at Mach `mach`.
flow::Cons<double> free_stream_at(const HopfModel& model, double mach);
/// The steady solver's options for a flow started from a nearby one (the previous point's),
/// converged to `target` (the first point's final residual).
flow::SteadyOptions warm_steady_options(const flow::SteadyOptions& sopts, const TraceCase& t, double target);

/// The first point, found from scratch as a flutter point is: the steady flow, run.start's eigen
/// start, and the Hopf solve (h, at the parameters p). on_flow sees the state as soon as the
/// steady flow is solved (the natural trace starts the next point's flow from it).
TraceState first_point(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts,
                       const TraceRun& run, stability::HopfResult& h, std::vector<double>& p,
                       const std::function<void(const TraceState&)>& on_flow = {});

/// Writes the checkpoint after a point: the point's state to state_N.bin before trace.json
/// (atomic) names it, the previous state file removed only after, so that a kill at any moment
/// leaves a consistent pair; then boundary.csv. `head` gets the rows, the state's name and the
/// problem's identity.
void checkpoint(const TraceRun& run, const nlohmann::json& rows, nlohmann::json head,
                const std::function<void(std::ostream&)>& write_point_state);

/// How far the trace is in Mach, and the time left at the rate so far.
void trace_progress(const TraceCase& t, double mach, std::size_t points, double elapsed_s);

/// Natural-parameter steps in Mach (the paper's method).
TraceStop trace_natural(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts,
                        const TraceRun& run, nlohmann::json& rows);
/// Pseudo-arclength continuation in (M, Hopf parameter), fully coupled or sequenced.
TraceStop trace_arclength(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts,
                          const TraceRun& run, nlohmann::json& rows);

}  // namespace aerohopf::flutter::detail
