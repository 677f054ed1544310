#include "aerohopf/flow/multigrid_levels.hpp"

#include <string>

#include <algorithm>

namespace aerohopf::flow {

MultigridSettings read_multigrid_settings(const Section& s, const char* key, const MultigridSettings& defaults) {
  MultigridSettings m = defaults;
  const std::string fallback = !m.on ? "ilu" : m.min_cells > 0 ? "auto" : "multigrid";
  const std::string choice = s.get_choice(key, fallback, {"multigrid", "ilu", "auto"});
  m.on = choice != "ilu";
  m.min_cells = choice == "auto" ? MultigridSettings::kAutoMinCells : 0;
  m.max_levels = s.get_int("multigrid_levels", m.max_levels, 1, 30);
  m.coarsest_cells = s.get_int("multigrid_coarsest", m.coarsest_cells, 1, 1000000);
  m.cycle.smoothing = s.get_int("multigrid_smoothing", m.cycle.smoothing, 1, 10);
  m.cycle.correction_scale = s.get_double("multigrid_correction", m.cycle.correction_scale, 0.1, 4.0);
  m.cycle.cycle_index = s.get_int("multigrid_cycle", m.cycle.cycle_index, 1, 2);
  return m;
}

std::vector<linalg::Aggregation> multigrid_levels(const EulerSystem& sys, int max_levels, int coarsest_cells) {
  std::vector<linalg::Aggregation> levels;
  const auto& blocks = sys.grid().blocks;
  std::vector<grid::Ijk> dims;
  for (const auto& b : blocks) dims.push_back(b.n_cells());
  std::vector<double> volume(sys.n_cells());
  for (std::size_t c = 0; c < sys.n_cells(); ++c) volume[c] = sys.volume(c);
  int cells = static_cast<int>(sys.n_cells());
  while (static_cast<int>(levels.size()) < max_levels && cells > coarsest_cells) {
    std::vector<grid::Ijk> coarse_dims(dims.size());
    bool coarsened = false;
    for (std::size_t b = 0; b < dims.size(); ++b)
      for (int d = 0; d < 3; ++d) {
        coarse_dims[b][d] = std::max(1, dims[b][d] / 2);
        coarsened = coarsened || coarse_dims[b][d] < dims[b][d];
      }
    if (!coarsened) break;
    linalg::Aggregation agg;
    agg.coarse.resize(static_cast<std::size_t>(cells));
    std::size_t fine_offset = 0;
    int coarse_offset = 0;
    for (std::size_t b = 0; b < dims.size(); ++b) {
      const grid::Ijk& n = dims[b];
      const grid::Ijk& nc = coarse_dims[b];
      for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
          for (int i = 0; i < n[0]; ++i) {
            const int I = std::min(i / 2, nc[0] - 1), J = std::min(j / 2, nc[1] - 1), K = std::min(k / 2, nc[2] - 1);
            agg.coarse[fine_offset + static_cast<std::size_t>(i + n[0] * (j + n[1] * k))] =
                coarse_offset + I + nc[0] * (J + nc[1] * K);
          }
      fine_offset += static_cast<std::size_t>(n[0]) * n[1] * n[2];
      coarse_offset += nc[0] * nc[1] * nc[2];
    }
    agg.n_coarse = coarse_offset;
    std::vector<double> coarse_volume(static_cast<std::size_t>(coarse_offset), 0.0);
    for (std::size_t c = 0; c < agg.coarse.size(); ++c) coarse_volume[agg.coarse[c]] += volume[c];
    agg.weight.resize(agg.coarse.size());
    for (std::size_t c = 0; c < agg.coarse.size(); ++c) agg.weight[c] = volume[c] / coarse_volume[agg.coarse[c]];
    levels.push_back(std::move(agg));
    volume.swap(coarse_volume);
    dims.swap(coarse_dims);
    cells = coarse_offset;
  }
  return levels;
}

}  // namespace aerohopf::flow
