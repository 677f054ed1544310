// Reading the [structure] table and building the ModeSet it describes. Defaults are the
// AGARD 445.6 plate model (G12 calibrated, see examples/agard445/structure_calibration.md).
#include "aerohopf/structure/structure_options.hpp"

#include "aerohopf/core/error.hpp"
#include "aerohopf/structure/mode_files.hpp"

namespace aerohopf::structure {

const TableSchema& structure_schema() {
  const StructureOptions d;
  const PlateFeSpec& p = d.plate;
  const OrthotropicMaterial& m = p.material;
  static const TableSchema t{
      "structure",
      "Where the wing's modes come from. The defaults are the calibrated plate model of AGARD 445.6\n"
      "([examples/agard445/structure_calibration.md](../examples/agard445/structure_calibration.md)).",
      {
          choice("model", "plate_fe", {"plate_fe", "mode_file"},
                 "the plate finite-element model of the wing, or a mode file"),
          path("mode_file", "with `mode_file`: the file ([mode_file.md](mode_file.md))"),
          choice("mode_file_format", "tecplot11", {"tecplot11", "csv"},
                 "the 11 x 11 Tecplot zones of Yates' modes, or aerohopf's CSV"),
          choice("length_unit", "in", {"in", "m"},
                 "Tecplot files: inches (with masses in lbf s^2/in) or metres (with kg)"),
          numbers("frequencies_hz", {}, "Tecplot files, which carry no frequencies: one per mode, at least `n_modes`")
              .range(0.0, 1e6)
              .in("Hz"),
          number("generalized_mass", d.generalized_mass,
                 "Tecplot files, which carry no masses: each mode's generalized mass in file units")
              .range(1e-300, 1e300),
          integer("n_modes", d.n_modes, "modes kept").range(1, 200),
          numbers("damping_ratios", {}, "structural damping ratio of each mode, one per mode")
              .range(0.0, 0.999999)
              .computed_default("`n_modes` zeros"),
          integer("n_chord", p.n_chord,
                  "plate elements chordwise (a multiple of 5, so that nodes fall on the root clamp's ends x/c = 0.2 "
                  "and 0.8)")
              .range(1, 2000),
          integer("n_span", p.n_span, "plate elements spanwise").range(1, 2000),
          number("e1_pa", m.e1_pa, "Young's modulus along the grain (the grain runs along the quarter-chord line)")
              .range(1.0, 1e13)
              .in("Pa"),
          number("e2_pa", m.e2_pa, "Young's modulus across the grain").range(1.0, 1e13).in("Pa"),
          number("g12_pa", m.g12_pa, "in-plane shear modulus, calibrated (0.86 x the published 0.4392 GPa)")
              .range(1.0, 1e13)
              .in("Pa"),
          number("g13_pa", m.g13_pa, "transverse shear modulus").range(1.0, 1e13).in("Pa"),
          number("g23_pa", m.g23_pa, "transverse shear modulus").range(1.0, 1e13).in("Pa"),
          number("nu12", m.nu12, "Poisson's ratio").range(-0.99, 0.99),
          number("density_kg_m3", m.density_kg_m3, "material density").range(1e-6, 1e6).in("kg/m^3"),
          number("min_thickness_m", p.min_thickness_m,
                 "thickness floor near the leading and trailing edges, where the section closes")
              .range(1e-9, 1.0)
              .in("m"),
      }};
  return t;
}

StructureOptions read_structure_options(const Section& s) {
  StructureOptions o;
  o.model = s.choice("model") == "plate_fe" ? StructureModel::plate_fe : StructureModel::mode_file;
  o.mode_file = s.path("mode_file");
  o.mode_file_format = s.choice("mode_file_format") == "csv" ? ModeFileFormat::csv : ModeFileFormat::tecplot11;
  o.length_unit_m = s.choice("length_unit") == "in" ? 0.0254 : 1.0;
  o.frequencies_hz = s.numbers("frequencies_hz");
  o.generalized_mass = s.number("generalized_mass");
  o.n_modes = s.integer("n_modes");
  o.damping_ratios = s.numbers("damping_ratios", std::vector<double>(static_cast<std::size_t>(o.n_modes), 0.0));
  PlateFeSpec& p = o.plate;
  p.n_chord = s.integer("n_chord");
  p.n_span = s.integer("n_span");
  OrthotropicMaterial& m = p.material;
  m.e1_pa = s.number("e1_pa");
  m.e2_pa = s.number("e2_pa");
  m.g12_pa = s.number("g12_pa");
  m.g13_pa = s.number("g13_pa");
  m.g23_pa = s.number("g23_pa");
  m.nu12 = s.number("nu12");
  m.density_kg_m3 = s.number("density_kg_m3");
  p.min_thickness_m = s.number("min_thickness_m");
  s.finish();

  if (o.damping_ratios.size() != static_cast<std::size_t>(o.n_modes))
    fail("{}: structure.damping_ratios has {} values for n_modes = {}", s.where("damping_ratios"),
         o.damping_ratios.size(), o.n_modes);
  for (double z : o.damping_ratios)
    if (z < 0.0 || z >= 1.0) fail("{}: structure.damping_ratios value {} outside [0, 1)", s.where("damping_ratios"), z);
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
