#pragma once
// The AGARD 445.6 aeroelastic system built in code for tests: a wing grid preset, plate FE modes
// (a small plate mesh, for speed), CVT surface modes, TFI mesh motion and virtual-work forces.
#include <memory>
#include <string>

#include "aerohopf/coupling/aeroelastic_builders.hpp"
#include "aerohopf/coupling/surface_modes.hpp"
#include "aerohopf/grid/generators.hpp"
#include "aerohopf/structure/structure_options.hpp"

namespace aerohopf::testing {

struct AgardCoupledCase {
  grid::AgardWingParams params;
  structure::ModalStructure modal;
  std::unique_ptr<coupling::AeroelasticSystem> system;
};

inline AgardCoupledCase agard_coupled(const std::string& preset, double mach, int order = 2, int n_modes = 4) {
  AgardCoupledCase c;
  c.params = grid::agard_preset(preset);
  grid::MultiBlockGrid g = grid::make_agard_wing(c.params);
  structure::StructureOptions so;
  so.n_modes = n_modes;
  so.plate.n_chord = 10;
  so.plate.n_span = 16;
  const structure::ModeSet modes = structure::make_mode_set(so);
  const double L = c.params.root_chord_m;
  c.modal = structure::modal_structure(modes, std::vector<double>(n_modes, 0.005), modes.generalized_masses[0], L,
                                       mach * 300.0);
  flow::FlowOptions fo;
  fo.mach = mach;
  fo.order = order;
  c.system = std::make_unique<coupling::AeroelasticSystem>(
      coupling::make_wing_system(std::move(g), fo, c.modal, c.params.semispan_m / L));
  return c;
}

}  // namespace aerohopf::testing
