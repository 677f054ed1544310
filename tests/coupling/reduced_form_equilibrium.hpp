#pragma once
// The steady flow that a reduced-form Hopf solve starts from, for tests on small grids.
#include <vector>

#include "aerohopf/coupling/aeroelastic_system.hpp"
#include "aerohopf/flow/steady_solver.hpp"

namespace aerohopf::testing {

/// The steady flow of `sys` from its free stream, into wf, to 12 orders: the reduced Hopf form
/// checks ||dw/dt||_inf <= 1e-8 at w0, which the wall's small cells make larger than the rms
/// residual that the default 10 orders bound.
inline flow::SteadyResult steady_for_reduced_form(const coupling::AeroelasticSystem& sys, std::vector<double>& wf) {
  flow::EulerSystem flow = sys.flow();
  wf.assign(flow.size(), 0.0);
  flow.set_free_stream(wf.data());
  flow::SteadyOptions so;
  so.drop_orders = 12.0;
  return flow::solve_steady(flow, wf, so, {});
}

}  // namespace aerohopf::testing
