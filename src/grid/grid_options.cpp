#include "aerohopf/grid/grid_options.hpp"

#include <filesystem>

#include "aerohopf/core/error.hpp"
#include "aerohopf/grid/boundary_file.hpp"
#include "aerohopf/grid/metrics.hpp"
#include "aerohopf/grid/plot3d.hpp"
#include "aerohopf/grid/quality.hpp"

namespace aerohopf::grid {

namespace {

constexpr const char* kGridDoc =
    "Every command builds its grid through the checks of `aerohopf grid` (topology, connections\n"
    "against their donors, no inverted cell or non-positive volume), so no command computes on a grid\n"
    "that `grid` rejects.";

constexpr const char* kAgardDoc =
    "An O-H grid: O-grid stations around the section from the root to the tip, the thickness closed\n"
    "elliptically over the last `tip_cap` of the span, a flat sheet beyond the tip to the spanwise far\n"
    "field, the root on a symmetry plane. L is the root chord. `preset` sets the grid size; the other\n"
    "keys override single parameters of it.\n"
    "\n"
    "| preset | `n_around` | `n_normal` | `first_spacing` | `n_span_wing` + `n_span_beyond` | cells | points (counted "
    "per block) | wall points |\n"
    "|---|---|---|---|---|---|---|---|\n"
    "| `tiny` (for tests) | 25 | 9 | 0.01 | 10 + 5 | 2,688 | 3,744 | |\n"
    "| `coarse` | 49 | 17 | 0.004 | 24 + 8 | 23,808 | 28,050 | 1,129 |\n"
    "| `medium` | 97 | 32 | 0.002 | 47 + 14 | 178,560 | 194,432 | 4,465 |\n"
    "| `fine` (the paper's fine grid) | 193 | 62 | 0.001 | 92 + 27 | 1,382,016 | 1,443,360 | 17,569 |";

constexpr const char* kSectionsNotes =
    "### Sections\n"
    "\n"
    "- `naca00tt`: the analytic NACA 4-digit symmetric section of thickness tt % chord, in its\n"
    "  closed-trailing-edge form (`naca0012`).\n"
    "- `naca64a010`: NACA Report 824 ordinates.\n"
    "- `naca65a004`: AGARD R-765 ordinates.\n"
    "- `ellipsett`: an ellipse of thickness tt % chord, z_t = t sqrt(x (1 - x)) (`ellipse20`).\n"
    "\n"
    "Tabulated sections are interpolated monotonically (PCHIP) in sqrt(x/c), which resolves the round\n"
    "leading edge, and their trailing edges are closed by subtracting (x/c) z_TE (0.021 % c for\n"
    "NACA 64A010, 0.009 % c for NACA 65A004).";

/// The O-grid keys of a generator; `by_preset`: their defaults come from the AGARD preset.
std::vector<KeySpec> o_keys(const OGridParams& d, const std::string& group, bool by_preset) {
  const auto preset = [&](KeySpec k) { return by_preset ? k.computed_default("by preset") : k; };
  return {
      preset(integer("n_around", d.n_around, "O-grid points around the section (odd)").range(9, 100001)).only(group),
      preset(integer("n_normal", d.n_normal, "points from the wall to the far field").range(3, 100001)).only(group),
      number("far_field", d.far_radius, "far-field radius about mid-chord (10 or more for results)")
          .range(2.0, 1e4)
          .in("L")
          .only(group),
      preset(
          number("first_spacing", d.first_spacing, "first wall-normal spacing at mid-chord").range(1e-7, 0.5).in("L"))
          .only(group),
  };
}

void read_o_params(const Section& s, OGridParams& o, bool by_preset) {
  o.n_around = by_preset ? s.integer("n_around", o.n_around) : s.integer("n_around");
  if (o.n_around % 2 == 0) fail("{}: key 'grid.n_around' = {} must be odd", s.where("n_around"), o.n_around);
  o.n_normal = by_preset ? s.integer("n_normal", o.n_normal) : s.integer("n_normal");
  o.far_radius = s.number("far_field");
  o.first_spacing = by_preset ? s.number("first_spacing", o.first_spacing) : s.number("first_spacing");
}

}  // namespace

// Kept whole: the [grid] keys as one list, in the order docs/case_file.md shows them.
const TableSchema& grid_schema() {
  const AgardWingParams w;
  const AerofoilSlabParams a;
  const std::string g1 = "agard445", g2 = "aerofoil", g3 = "plot3d";
  static const TableSchema t{
      "grid",
      kGridDoc,
      concat({
          {
              choice("type", "agard445", {"agard445", "aerofoil", "plot3d"},
                     "which generator builds the grid, or a user's Plot3D grid"),
              choice("preset", "coarse", {"tiny", "coarse", "medium", "fine"}, "the grid size (table above)").only(g1),
              number("root_chord_m", w.root_chord_m, "root chord (L)").range(1e-6, 1e6).in("m").only(g1),
              number("tip_chord_m", w.tip_chord_m, "tip chord").range(1e-6, 1e6).in("m").only(g1),
              number("semispan_m", w.semispan_m, "semispan").range(1e-6, 1e6).in("m").only(g1),
              number("quarter_chord_sweep_deg", w.quarter_chord_sweep_deg, "quarter-chord sweep")
                  .range(-70.0, 70.0)
                  .in("deg")
                  .only(g1),
              text("section", w.section, "the section (see Sections below)").only(g1),
          },
          o_keys(w.o, g1, true),
          {
              integer("n_span_wing", w.n_span_wing, "span stations from the root to the tip, both included")
                  .range(3, 100000)
                  .computed_default("by preset")
                  .only(g1),
              integer("n_span_beyond", w.n_span_beyond, "span stations beyond the tip")
                  .range(2, 100000)
                  .computed_default("by preset")
                  .only(g1),
              number("span_far_field", w.span_far_field, "far-field distance beyond the tip")
                  .range(10.0, 1e4)
                  .in("L")
                  .only(g1),
              number("span_clustering", w.span_clustering, "0: uniform span stations; 1: sine clustering at the tip")
                  .range(0.0, 1.0)
                  .only(g1),
              number("tip_cap", w.tip_cap, "span fraction over which the thickness closes elliptically")
                  .range(0.0, 0.49)
                  .only(g1),
              boolean("split_blocks", w.split_blocks,
                      "four blocks (wing and beyond the tip, times upper and lower) instead of one")
                  .only(g1),
              text("section", a.section, "the section (see Sections below)").only(g2),
          },
          o_keys(a.o, g2, false),
          {
              integer("n_span", a.n_span, "cells across the slab").range(1, 10000).only(g2),
              number("span_width", a.span_width, "slab width").range(1e-6, 1e3).in("L").only(g2),
              boolean("split_blocks", a.split_blocks, "split at the leading edge into an upper and a lower block")
                  .only(g2),
              path("file",
                   "the grid: Plot3D, whole, multiblock, 3D; ASCII, Fortran-unformatted or C binary, "
                   "detected (required)")
                  .only(g3),
              path("boundary_file",
                   "boundary conditions and connections, format in "
                   "[boundary_file.md](boundary_file.md) (required)")
                  .only(g3),
              number("reference_length_m", 1.0, "the length of one grid unit").range(1e-9, 1e9).in("m").only(g3),
          },
      }),
      {{g1, "`type = \"agard445\"`: the AGARD 445.6 wing", kAgardDoc},
       {g2, "`type = \"aerofoil\"`: an O-grid slab",
        "An O-grid around a section between two symmetry planes, chord 1, for two-dimensional cases in the\n"
        "three-dimensional code (the pitch-plunge section needs it)."},
       {g3, "`type = \"plot3d\"`: a user's grid", ""}},
      kSectionsNotes,
  };
  return t;
}

GridOptions read_grid_options(const Section& s) {
  GridOptions o;
  const std::string type = s.choice("type");
  s.use_group(type);
  if (type == "agard445") {
    o.source = GridSource::Agard445;
    o.preset = s.choice("preset");
    AgardWingParams& p = o.agard;
    p = agard_preset(o.preset);
    p.root_chord_m = s.number("root_chord_m");
    p.tip_chord_m = s.number("tip_chord_m");
    p.semispan_m = s.number("semispan_m");
    p.quarter_chord_sweep_deg = s.number("quarter_chord_sweep_deg");
    p.section = s.text("section");
    read_o_params(s, p.o, true);
    p.n_span_wing = s.integer("n_span_wing", p.n_span_wing);
    p.n_span_beyond = s.integer("n_span_beyond", p.n_span_beyond);
    p.span_far_field = s.number("span_far_field");
    p.span_clustering = s.number("span_clustering");
    p.tip_cap = s.number("tip_cap");
    p.split_blocks = s.boolean("split_blocks");
  } else if (type == "aerofoil") {
    o.source = GridSource::Aerofoil;
    AerofoilSlabParams& p = o.aerofoil;
    p.section = s.text("section");
    read_o_params(s, p.o, false);
    p.n_span = s.integer("n_span");
    p.span_width = s.number("span_width");
    p.split_blocks = s.boolean("split_blocks");
  } else {
    o.source = GridSource::Plot3d;
    o.plot3d_file = s.path("file");
    o.boundary_file = s.path("boundary_file");
    o.reference_length_m = s.number("reference_length_m");
    if (o.plot3d_file.empty() || o.boundary_file.empty())
      fail("{}: grid.type = \"plot3d\" needs grid.file and grid.boundary_file", s.where("type"));
  }
  s.finish();
  return o;
}

MultiBlockGrid build_grid(const GridOptions& o) {
  MultiBlockGrid g;
  switch (o.source) {
    case GridSource::Agard445:
      g = make_agard_wing(o.agard);
      break;
    case GridSource::Aerofoil:
      g = make_aerofoil_slab(o.aerofoil);
      break;
    case GridSource::Plot3d:
      g = read_plot3d(o.plot3d_file);
      read_boundary_file(o.boundary_file, g);
      g.reference_length_m = o.reference_length_m;
      break;
  }
  check_topology(g);
  std::vector<BlockMetrics> metrics;
  metrics.reserve(g.blocks.size());
  for (const auto& b : g.blocks) metrics.push_back(compute_metrics(b));
  const QualityReport q = check_quality(g, metrics);  // throws for a cell or connection `grid` rejects
  (void)q;
  return g;
}

std::size_t estimated_point_count(const GridOptions& o) {
  const auto o_points = [](const OGridParams& p) {
    return static_cast<std::size_t>(p.n_around) * static_cast<std::size_t>(p.n_normal);
  };
  switch (o.source) {
    case GridSource::Agard445:
      return o_points(o.agard.o) * static_cast<std::size_t>(o.agard.n_span_wing + o.agard.n_span_beyond);
    case GridSource::Aerofoil:
      return o_points(o.aerofoil.o) * static_cast<std::size_t>(o.aerofoil.n_span + 1);
    case GridSource::Plot3d: {
      std::error_code ec;
      const auto bytes = std::filesystem::file_size(o.plot3d_file, ec);
      return ec ? 0 : static_cast<std::size_t>(bytes / 12);  // at least 3 single-precision values a point
    }
  }
  return 0;
}

}  // namespace aerohopf::grid
