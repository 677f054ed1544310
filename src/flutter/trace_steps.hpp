#pragma once
// Internal to the flutter module: the boundary trace's pieces. Both methods run the stability
// layer's continuation (stability::continue_hopf_branch) on the system with the Mach number as a
// parameter (MachDynamics); boundary_trace.cpp drives it (the first point, the rows, the
// checkpoint), natural_trace.cpp supplies the natural steps' steady flows, arclength_trace.cpp
// the arclength correctors' equilibria.
#include <functional>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "aerohopf/core/resources.hpp"
#include "aerohopf/flow/euler_system.hpp"
#include "aerohopf/flutter/boundary_trace.hpp"
#include "aerohopf/flutter/mach_dynamics.hpp"
#include "aerohopf/flutter/trace_checkpoint.hpp"
#include "aerohopf/flutter/trace_rules.hpp"

namespace aerohopf::flutter::detail {

/// U(M) / U_ref: the speed of sound table times M over the case's speed (wings), or 1.
double speed_ratio_at(const TraceCase& t, const HopfCase& hc, double mach);
/// The free stream of the model's flow at Mach `mach`.
flow::Cons<double> free_stream_at(const HopfModel& model, double mach);
/// The steady solver's options for a flow started from a nearby one (the previous point's),
/// converged to `target` (the first point's final residual).
flow::SteadyOptions warm_steady_options(const flow::SteadyOptions& sopts, const TraceCase& t, double target);

/// The steady flows a natural step starts from: the last point's (wf at mach) and the one
/// before (prev_wf at prev_mach; prev_mach = 0 when there is none), where the next one starts
/// (flow_start) and the residual it is converged to (steady_target).
struct FlowHistory {
  double mach = 0.0, prev_mach = 0.0;
  std::vector<double> wf, prev_wf;
  FlowStart flow_start;
  double steady_target = 0.0;  ///< the first point's final steady residual: the warm solves' target
};

/// The first point, found from scratch as a flutter point is: the steady flow, run.start's eigen
/// start, and the Hopf solve (h, at the parameters p). Returns the flow (mach, wf, steady_target);
/// on_flow sees it as soon as it is solved (the natural trace starts the next point's flow from it).
FlowHistory first_point(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts,
                        const TraceRun& run, stability::HopfResult& h, std::vector<double>& p,
                        const std::function<void(const FlowHistory&)>& on_flow = {});

/// Writes the checkpoint after a point: the point's state to state_N.bin before trace.json
/// (atomic) names it, the previous state file removed only after, so that a kill at any moment
/// leaves a consistent pair; then boundary.csv. `head` gets the rows, the state's name and the
/// problem's identity.
void checkpoint(const TraceRun& run, const nlohmann::json& rows, nlohmann::json head,
                const std::function<void(std::ostream&)>& write_point_state);

/// How far the trace is in Mach, and the time left at the rate so far.
void trace_progress(const TraceCase& t, double mach, std::size_t points, double elapsed_s);

/// The arclength methods' hooks: the equilibria their correctors start from (the Hopf parameter
/// p[k], Mach as p[2]).
void set_arclength_hooks(stability::ContinuationOptions& o, const HopfModel& model, const MachDynamics& md,
                         const TraceCase& t, const flow::SteadyOptions& sopts, double steady_target, std::size_t k);

/// One point's steady flow: the system at its Mach number, its dynamics (with the products'
/// blocks at w0 built when solved ahead), the equilibrium w0 and the flow wf.
struct PointFlow {
  double mach = 0.0;
  std::unique_ptr<coupling::AeroelasticSystem> sys;
  std::unique_ptr<coupling::AeroelasticDynamics> dyn;
  std::vector<double> w0, wf;
  FlowStart flow_start;  ///< the history's flow_start after this flow's starts
  std::string error;     ///< why the flow failed (empty: it converged)
};

/// The natural steps' steady flows (ContinuationOptions::natural_equilibrium): each from the
/// secant through the last two flows, else the last flow, else the free stream (FlowStart), put
/// in md for the Hopf solve. With trace.flow_ahead the next point's flow is solved on a second
/// thread while this point's Hopf solve runs: it depends only on the last two flows, so the rows
/// are the same either way.
class NaturalFlows {
 public:
  NaturalFlows(const HopfModel& model, const TraceCase& t, const flow::SteadyOptions& sopts, MachDynamics& md)
      : model_(model), t_(t), sopts_(sopts), md_(md) {}
  double steady_target = 0.0;
  FlowStart flow_start;  ///< where the next flow starts (kept in the checkpoint)

  /// Starts solving the flow at `mach` from `from` on a second thread.
  void ahead(double mach, FlowHistory from);
  /// The equilibrium at step.p from the branch's last two points' flows.
  bool solve(const stability::NaturalStep& step, const std::vector<stability::HopfBranchPoint>& branch,
             std::vector<double>& w, std::string& why);

 private:
  PointFlow flow_at(double mach, const FlowHistory& h);
  PointFlow prepared_flow(double mach, const FlowHistory& h) const;

  const HopfModel& model_;
  const TraceCase& t_;
  const flow::SteadyOptions& sopts_;
  MachDynamics& md_;
  std::future<PointFlow> ahead_;
};

}  // namespace aerohopf::flutter::detail
