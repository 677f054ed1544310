// Reading the [structure] table and building the ModeSet it describes. Defaults are the
// AGARD 445.6 plate model (G12 calibrated, see examples/agard445/structure_calibration.md).
#include "aerohopf/structure/structure_options.hpp"

#include "aerohopf/core/error.hpp"
#include "aerohopf/structure/mode_files.hpp"

namespace aerohopf::structure {

StructureOptions read_structure_options(const Section& s) {
  StructureOptions o;
  o.model = s.get_choice("model", "plate_fe", {"plate_fe", "mode_file"}) == "plate_fe" ? StructureModel::plate_fe
                                                                                       : StructureModel::mode_file;
  o.mode_file = s.get_path("mode_file", "");
  o.mode_file_format =
      s.get_choice("mode_file_format", "tecplot11", {"tecplot11", "csv"}) == "csv" ? ModeFileFormat::csv
                                                                                   : ModeFileFormat::tecplot11;
  o.length_unit_m = s.get_choice("length_unit", "in", {"in", "m"}) == "in" ? 0.0254 : 1.0;
  o.frequencies_hz = s.get_doubles("frequencies_hz", {}, 0.0, 1e6);
  o.generalized_mass = s.get_double("generalized_mass", 1.0, 1e-300, 1e300);
  o.n_modes = s.get_int("n_modes", 4, 1, 200);
  o.damping_ratios =
      s.get_doubles("damping_ratios", std::vector<double>(static_cast<std::size_t>(o.n_modes), 0.0), 0.0, 0.999999);
  PlateFeSpec& p = o.plate;
  p.n_chord = s.get_int("n_chord", p.n_chord, 1, 2000);
  p.n_span = s.get_int("n_span", p.n_span, 1, 2000);
  OrthotropicMaterial& m = p.material;
  m.e1_pa = s.get_double("e1_pa", m.e1_pa, 1.0, 1e13);
  m.e2_pa = s.get_double("e2_pa", m.e2_pa, 1.0, 1e13);
  m.g12_pa = s.get_double("g12_pa", m.g12_pa, 1.0, 1e13);
  m.g13_pa = s.get_double("g13_pa", m.g13_pa, 1.0, 1e13);
  m.g23_pa = s.get_double("g23_pa", m.g23_pa, 1.0, 1e13);
  m.nu12 = s.get_double("nu12", m.nu12, -0.99, 0.99);
  m.density_kg_m3 = s.get_double("density_kg_m3", m.density_kg_m3, 1e-6, 1e6);
  p.min_thickness_m = s.get_double("min_thickness_m", p.min_thickness_m, 1e-9, 1.0);
  s.finish();

  if (o.damping_ratios.size() != static_cast<std::size_t>(o.n_modes))
    fail("{}: structure.damping_ratios has {} values for n_modes = {}", s.where("damping_ratios"),
         o.damping_ratios.size(), o.n_modes);
  for (double z : o.damping_ratios)
    if (z < 0.0 || z >= 1.0)
      fail("{}: structure.damping_ratios value {} outside [0, 1)", s.where("damping_ratios"), z);
  if (o.model == StructureModel::mode_file) {
    if (o.mode_file.empty()) fail("{}: structure.model = \"mode_file\" needs structure.mode_file", s.where("model"));
    const bool tecplot = o.mode_file_format == ModeFileFormat::tecplot11;
    if (tecplot && o.frequencies_hz.size() < static_cast<std::size_t>(o.n_modes))
      fail("{}: a tecplot11 mode file has no frequencies: structure.frequencies_hz needs {} values, has {}",
           s.where("frequencies_hz"), o.n_modes, o.frequencies_hz.size());
  } else if (o.plate.n_chord % 5 != 0) {
    fail("{}: structure.n_chord = {} must be a multiple of 5 so that nodes fall on the clamp ends x/c = 0.2, 0.8",
         s.where("n_chord"), o.plate.n_chord);
  }
  return o;
}

ModeSet make_mode_set(const StructureOptions& o) {
  ModeSet m;
  if (o.model == StructureModel::plate_fe) {
    m = PlateFeModel(o.plate).solve(o.n_modes).modes;
  } else if (o.mode_file_format == ModeFileFormat::csv) {
    m = read_csv_modes(o.mode_file);
  } else {
    const ModeFileUnits u = o.length_unit_m == 1.0 ? ModeFileUnits::metres() : ModeFileUnits::inches();
    m = read_tecplot_modes(o.mode_file, u, o.frequencies_hz, o.generalized_mass);
  }
  truncate_modes(m, o.n_modes);
  return m;
}

}  // namespace aerohopf::structure
