// The steady stage of a flutter point with its checkpoint (point_checkpoint.hpp).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "aerohopf/core/resources.hpp"
#include "aerohopf/flutter/flutter_point.hpp"
#include "aerohopf/flutter/point_checkpoint.hpp"

namespace aerohopf::flutter {

std::vector<double> checkpointed_steady(const coupling::AeroelasticSystem& sys, const flow::SteadyOptions& sopts,
                                        PointCheckpoint& ck, double interval_s, double& before_s) {
  Stopwatch clock;
  std::vector<double> wf = ck.take_steady_flow();
  const PointCheckpoint::Steady saved = ck.steady();  // its scalars (the flow is handed over, not copied)
  if (!wf.empty() && saved.converged) {
    spdlog::info("steady flow at M = {:.6g}: from the checkpoint ({:.1f} s when it was solved)",
                 sys.flow().options().mach, saved.elapsed_s);
    before_s = saved.elapsed_s;
    return sys.rest_state(&wf);
  }
  flow::SteadyOptions so = sopts;
  SteadyHooks hooks;
  before_s = wf.empty() ? 0.0 : saved.elapsed_s;
  if (!wf.empty()) {
    // On from the saved iterate: at its CFL and order, to the accuracy the whole solve asked for.
    spdlog::info(
        "steady flow at M = {:.6g}: resumed from the checkpoint's iterate (order {}, CFL {:.3g}, {:.1f} s "
        "solved before)",
        sys.flow().options().mach, saved.order, saved.cfl, saved.elapsed_s);
    so.startup_order = saved.order;
    so.cfl_start = saved.cfl;
    so.stall_cfl = sopts.stall_cfl > 0.0 ? sopts.stall_cfl : 1e4 * sopts.cfl_start;
    so.target_residual = std::max(sopts.target_residual, saved.residual0 * std::pow(10.0, -sopts.drop_orders));
    hooks.residual0 = saved.residual0;
  }
  double residual0 = saved.residual0, last_save = 0.0;
  hooks.on_step = [&](const flow::SteadyStep& s, const std::vector<double>& w) {
    residual0 = std::max(residual0, s.residual);
    if (ck.on() && s.wall_s - last_save >= interval_s) {
      last_save = s.wall_s;
      ck.save_steady(w, false, s.order, s.cfl, residual0, before_s + s.wall_s);
    }
  };
  std::vector<double> w0 = steady_equilibrium(sys, wf, so, nullptr, hooks);
  ck.save_steady(wf, true, sys.flow().options().order, so.cfl_start, std::max(residual0, 1e-300),
                 before_s + clock.seconds());
  return w0;
}

}  // namespace aerohopf::flutter
