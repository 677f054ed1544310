// Coupled aeroelastic residual on the AGARD grids against the flow-only residual (issue 4's
// target: at most 1.5 times), plus the parts of the coupled cost: moving the grid (positions,
// velocities, metrics, swept volumes, ghost rules) and the generalized forces. Results as JSON.
// Usage: bench_coupling [preset ...] (default: coarse) > results.json
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aerohopf/core/resources.hpp"
#include "aerohopf/coupling/aeroelastic_builders.hpp"
#include "aerohopf/grid/generators.hpp"
#include "aerohopf/structure/structure_options.hpp"
#include "bench_support.hpp"

using namespace aerohopf;

namespace {

using bench::time_best;

nlohmann::json bench_preset(const std::string& preset) {
  const grid::AgardWingParams gp = grid::agard_preset(preset);
  const structure::StructureOptions so;  // plate FE, 4 modes
  const structure::ModeSet modes = structure::make_mode_set(so);
  const structure::ModalStructure modal = structure::modal_structure(
      modes, std::vector<double>(4, 0.005), modes.generalized_masses[0], gp.root_chord_m, 300.0);
  flow::FlowOptions fo;
  fo.mach = 0.96;
  const coupling::AeroelasticSystem sys =
      coupling::make_wing_system(grid::make_agard_wing(gp), fo, modal, gp.semispan_m / gp.root_chord_m);
  const auto& flow = sys.flow();
  std::vector<double> w = sys.rest_state(), r(sys.size());
  flow.residual(w.data(), r.data());
  for (std::size_t i = 0; i < sys.n_flow(); ++i) w[i] += 1e-3 * r[i] * flow.volume(i / 5);  // non-uniform state
  const std::size_t nf = sys.n_flow();
  nlohmann::json j;
  j["preset"] = preset;
  j["n_cells"] = flow.n_cells();
  j["n_modes"] = sys.n_modes();
  const double t_flow = time_best(5, [&] { flow.residual(w.data(), r.data()); });
  // Every call at a new structural state, so the grid moves each time.
  int call = 0;
  const double t_coupled = time_best(5, [&] {
    for (int m = 0; m < 2 * sys.n_modes(); ++m)
      w[nf + m] = 1e-3 * (++call % 7 + m) / sys.motion().max_surface_displacement(m % 4);
    sys.rhs(w.data(), 0.1, r.data());
  });
  // The same structural state (a flow-direction product): the grid stays put.
  const double t_same = time_best(5, [&] { sys.rhs(w.data(), 0.1, r.data()); });
  const double t_forces = time_best(5, [&] { (void)sys.generalized_forces(w.data()); });
  // The parts of a moving-grid evaluation.
  coupling::BlockPoints x, v;
  const double* s = w.data() + nf;
  j["motion_positions_velocities_s"] = time_best(5, [&] {
    sys.motion().positions(s, x);
    sys.motion().velocities(s + sys.n_modes(), v);
  });
  flow::EulerSystem moving = flow;
  j["flow_set_grid_motion_s"] =
      time_best(getenv("AH_REPS") ? atoi(getenv("AH_REPS")) : 5, [&] { moving.set_grid_motion(&x, &v); });
  j["wall_faces_s"] = time_best(5, [&] { (void)flow::wall_faces(flow, w.data()); });
  j["flow_residual_s"] = t_flow;
  j["coupled_rhs_moving_grid_s"] = t_coupled;
  j["coupled_rhs_same_grid_s"] = t_same;
  j["generalized_forces_s"] = t_forces;
  j["coupled_over_flow"] = t_coupled / t_flow;
  j["coupled_same_grid_over_flow"] = t_same / t_flow;
  j["peak_rss_mb"] = peak_rss_mb();
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> presets;
  for (int a = 1; a < argc; ++a) presets.emplace_back(argv[a]);
  if (presets.empty()) presets.emplace_back("coarse");
  nlohmann::json out;
  for (const auto& p : presets) {
    out[p] = bench_preset(p);
    std::fprintf(stderr, "%s done\n", p.c_str());
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}
