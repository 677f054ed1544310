#include "aerohopf/grid/grid_options.hpp"

#include <filesystem>

#include "aerohopf/core/error.hpp"
#include "aerohopf/grid/metrics.hpp"
#include "aerohopf/grid/quality.hpp"
#include "aerohopf/grid/boundary_file.hpp"
#include "aerohopf/grid/plot3d.hpp"

namespace aerohopf::grid {

namespace {

void read_o_params(const Section& s, OGridParams& o, const char* far_key) {
  o.n_around = s.get_int("n_around", o.n_around, 9, 100001);
  if (o.n_around % 2 == 0) fail("{}: key 'grid.n_around' = {} must be odd", s.where("n_around"), o.n_around);
  o.n_normal = s.get_int("n_normal", o.n_normal, 3, 100001);
  o.far_radius = s.get_double(far_key, o.far_radius, 2.0, 1e4);
  o.first_spacing = s.get_double("first_spacing", o.first_spacing, 1e-7, 0.5);
}

}  // namespace

GridOptions read_grid_options(const Section& s) {
  GridOptions o;
  const std::string type = s.get_choice("type", "agard445", {"agard445", "aerofoil", "plot3d"});
  if (type == "agard445") {
    o.source = GridSource::Agard445;
    o.preset = s.get_choice("preset", "coarse", {"tiny", "coarse", "medium", "fine"});
    AgardWingParams& p = o.agard;
    p = agard_preset(o.preset);
    p.root_chord_m = s.get_double("root_chord_m", p.root_chord_m, 1e-6, 1e6);
    p.tip_chord_m = s.get_double("tip_chord_m", p.tip_chord_m, 1e-6, 1e6);
    p.semispan_m = s.get_double("semispan_m", p.semispan_m, 1e-6, 1e6);
    p.quarter_chord_sweep_deg = s.get_double("quarter_chord_sweep_deg", p.quarter_chord_sweep_deg, -70.0, 70.0);
    p.section = s.get_string("section", p.section);
    read_o_params(s, p.o, "far_field");
    p.n_span_wing = s.get_int("n_span_wing", p.n_span_wing, 3, 100000);
    p.n_span_beyond = s.get_int("n_span_beyond", p.n_span_beyond, 2, 100000);
    p.span_far_field = s.get_double("span_far_field", p.span_far_field, 10.0, 1e4);
    p.span_clustering = s.get_double("span_clustering", p.span_clustering, 0.0, 1.0);
    p.tip_cap = s.get_double("tip_cap", p.tip_cap, 0.0, 0.49);
    p.split_blocks = s.get_bool("split_blocks", p.split_blocks);
  } else if (type == "aerofoil") {
    o.source = GridSource::Aerofoil;
    AerofoilSlabParams& p = o.aerofoil;
    p.section = s.get_string("section", p.section);
    read_o_params(s, p.o, "far_field");
    p.n_span = s.get_int("n_span", p.n_span, 1, 10000);
    p.span_width = s.get_double("span_width", p.span_width, 1e-6, 1e3);
    p.split_blocks = s.get_bool("split_blocks", p.split_blocks);
  } else {
    o.source = GridSource::Plot3d;
    o.plot3d_file = s.get_path("file", "");
    o.boundary_file = s.get_path("boundary_file", "");
    o.reference_length_m = s.get_double("reference_length_m", 1.0, 1e-9, 1e9);
    if (o.plot3d_file.empty() || o.boundary_file.empty())
      fail("{}: grid.type = \"plot3d\" needs grid.file and grid.boundary_file", s.where("type"));
  }
  s.finish();
  return o;
}

MultiBlockGrid build_grid(const GridOptions& o) {
  MultiBlockGrid g;
  switch (o.source) {
    case GridSource::Agard445: g = make_agard_wing(o.agard); break;
    case GridSource::Aerofoil: g = make_aerofoil_slab(o.aerofoil); break;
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
    case GridSource::Aerofoil: return o_points(o.aerofoil.o) * static_cast<std::size_t>(o.aerofoil.n_span + 1);
    case GridSource::Plot3d: {
      std::error_code ec;
      const auto bytes = std::filesystem::file_size(o.plot3d_file, ec);
      return ec ? 0 : static_cast<std::size_t>(bytes / 12);  // at least 3 single-precision values a point
    }
  }
  return 0;
}

}  // namespace aerohopf::grid
