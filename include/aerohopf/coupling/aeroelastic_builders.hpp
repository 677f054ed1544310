#pragma once
// Assembling an AeroelasticSystem for the two structural models: a wing with normal modes (CVT
// surface modes, TFI motion, virtual-work forces) and a rigid pitch-plunge section on an
// aerofoil slab (rigid surface modes, forces scaled to [-C_L, 2 C_m], time unit changed from
// b / U to c / U).
#include "aerohopf/coupling/aeroelastic_system.hpp"
#include "aerohopf/structure/pitch_plunge.hpp"

namespace aerohopf::coupling {

/// A wing: `modal` from structure::modal_structure (modes rescaled to m_ref, SI); the grid in
/// units of modal.length_m with the wing tip at y = y_tip (grid units) and its spanwise far field
/// at the largest y of the grid.
AeroelasticSystem make_wing_system(grid::MultiBlockGrid grid, const flow::FlowOptions& flow,
                                   const structure::ModalStructure& modal, double y_tip);

/// A pitch-plunge section on a slab of chord 1 (grid unit = chord, leading edge at x = 0, the
/// elastic axis at x = b (1 + a), z = 0), spanning `span_width`. The generalized forces are
/// virtual work of the rigid plunge (0, 0, -b) and pitch (z, 0, -(x - x_ea)) motions divided by
/// b^2 s, which is [-C_L, 2 C_m]; the model's time unit becomes c / U (structure::change_time_unit
/// by c / b = 2) so it shares the flow's time.
AeroelasticSystem make_pitch_plunge_system(grid::MultiBlockGrid grid, const flow::FlowOptions& flow,
                                           const structure::PitchPlungeParams& params, double span_width);

}  // namespace aerohopf::coupling
