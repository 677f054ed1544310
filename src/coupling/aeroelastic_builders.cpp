// Builders of the wing and pitch-plunge aeroelastic systems.
#include "aerohopf/coupling/aeroelastic_builders.hpp"

#include <algorithm>

#include "aerohopf/core/error.hpp"
#include "aerohopf/coupling/surface_modes.hpp"

namespace aerohopf::coupling {

AeroelasticSystem make_wing_system(grid::MultiBlockGrid grid, const flow::FlowOptions& flow,
                                   const structure::ModalStructure& modal, double y_tip) {
  double y_far = 0.0;
  for (const auto& b : grid.blocks)
    for (const auto& x : b.points()) y_far = std::max(y_far, x.y());
  const structure::ModeSet nd = to_grid_units(modal.modes, modal.length_m);
  MeshMotion motion(grid, nd.num_modes(), wing_surface_modes(nd, y_tip, y_far));
  flow::EulerSystem fs(std::move(grid), flow);
  GeneralizedForces forces(fs, motion);
  return AeroelasticSystem(std::move(fs), std::move(motion), std::move(forces), modal.model);
}

AeroelasticSystem make_pitch_plunge_system(grid::MultiBlockGrid grid, const flow::FlowOptions& flow,
                                           const structure::PitchPlungeParams& params, double span_width) {
  structure::check_pitch_plunge(params);
  AEROHOPF_CHECK(span_width > 0.0, "pitch-plunge: the slab width must be positive, got {}", span_width);
  const double b = 0.5, x_ea = b * (1.0 + params.a);
  MeshMotion motion(grid, 2, pitch_plunge_surface_modes(b, x_ea));
  flow::EulerSystem fs(std::move(grid), flow);
  GeneralizedForces forces(fs, motion, 1.0 / (b * b * span_width));
  return AeroelasticSystem(std::move(fs), std::move(motion), std::move(forces),
                           structure::change_time_unit(structure::pitch_plunge_structure(params), 1.0 / b));
}

}  // namespace aerohopf::coupling
