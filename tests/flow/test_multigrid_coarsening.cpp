// The multigrid's coarse levels on a box of cells: the pairwise coarsening agglomerates
// stretched cells along their short direction only, and isotropic ones in all three; both
// coarsenings give valid aggregations (every aggregate used, volume weights summing to 1).
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "aerohopf/flow/multigrid_levels.hpp"

using namespace aerohopf;
using namespace aerohopf::flow;

namespace {

/// One block of nx x ny x nz cells spaced hx, hy, hz, far field all round.
EulerSystem box(int nx, int ny, int nz, double hx, double hy, double hz) {
  grid::Block b("box", {nx + 1, ny + 1, nz + 1});
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) b.x(i, j, k) = {i * hx, j * hy, k * hz};
  for (int f = 0; f < 6; ++f) {
    grid::Patch p;
    p.type = grid::BcType::FarField;
    p.range = b.face_range(static_cast<grid::Face>(f));
    b.add_patch(p);
  }
  grid::MultiBlockGrid g;
  g.blocks.push_back(std::move(b));
  FlowOptions o;
  o.mach = 0.5;
  return EulerSystem(std::move(g), o);
}

/// The cells of each aggregate of the first level, as (i, j, k).
std::map<int, std::vector<grid::Ijk>> aggregates(const EulerSystem& sys, const linalg::Aggregation& a) {
  std::map<int, std::vector<grid::Ijk>> m;
  for (std::size_t c = 0; c < a.coarse.size(); ++c) m[a.coarse[c]].push_back(sys.locate(c).second);
  return m;
}

}  // namespace

TEST(MultigridCoarsening, PairwiseAgglomeratesStretchedCellsAlongTheirShortDirectionOnly) {
  // Cells 1000 times thinner in k than in i and j: every aggregate is a column of 8 cells in k
  // (three pairings, each along the largest faces), so 16 x 16 x 16 cells give 16 x 16 x 2.
  const EulerSystem sys = box(16, 16, 16, 1.0, 1.0, 1e-3);
  const auto levels = multigrid_levels(sys, 1, 1, MultigridSettings::Coarsening::Pairwise);
  ASSERT_EQ(levels.size(), 1u);
  linalg::check_aggregation(levels[0], static_cast<int>(sys.n_cells()));
  EXPECT_EQ(levels[0].n_coarse, 16 * 16 * 2);
  for (const auto& [id, cells] : aggregates(sys, levels[0])) {
    ASSERT_EQ(cells.size(), 8u) << "aggregate " << id;
    std::set<int> ks;
    for (const grid::Ijk& c : cells) {
      EXPECT_EQ(c[0], cells[0][0]) << "aggregate " << id << " spans i";
      EXPECT_EQ(c[1], cells[0][1]) << "aggregate " << id << " spans j";
      ks.insert(c[2]);
    }
    EXPECT_EQ(*ks.rbegin() - *ks.begin(), 7) << "aggregate " << id << " is not 8 consecutive cells in k";
  }
}

TEST(MultigridCoarsening, PairwiseAgglomeratesIsotropicCellsInEveryDirection) {
  // Cubes: each pass pairs across equal faces, so aggregates reach across all three indices
  // and the first level has about an eighth of the cells (at least a sixth).
  const EulerSystem sys = box(16, 16, 16, 1.0, 1.0, 1.0);
  const auto levels = multigrid_levels(sys, 1, 1, MultigridSettings::Coarsening::Pairwise);
  ASSERT_EQ(levels.size(), 1u);
  linalg::check_aggregation(levels[0], static_cast<int>(sys.n_cells()));
  EXPECT_LE(6 * levels[0].n_coarse, static_cast<int>(sys.n_cells()));
  int spans[3] = {0, 0, 0};
  for (const auto& [id, cells] : aggregates(sys, levels[0])) {
    EXPECT_LE(cells.size(), 8u);
    for (int d = 0; d < 3; ++d) {
      std::set<int> idx;
      for (const grid::Ijk& c : cells) idx.insert(c[d]);
      EXPECT_LE(*idx.rbegin() - *idx.begin(), 3) << "aggregate " << id << " is not compact in index " << d;
      if (idx.size() > 1) ++spans[d];
    }
  }
  for (int d = 0; d < 3; ++d) EXPECT_GT(spans[d], levels[0].n_coarse / 2) << "index " << d;
}

TEST(MultigridCoarsening, BothCoarseningsStopAtTheCoarsestSizeWithVolumeWeights) {
  // Stretched cells in a box of 32 x 16 x 8: level after level down to at most 50 cells, each a
  // valid aggregation of the one before (weights are volume shares: a column of equal cells
  // weighs 1/8 each).
  const EulerSystem sys = box(32, 16, 8, 1.0, 0.5, 1e-2);
  for (auto how : {MultigridSettings::Coarsening::Pairwise, MultigridSettings::Coarsening::Structured}) {
    const auto levels = multigrid_levels(sys, 10, 50, how);
    ASSERT_GE(levels.size(), 2u);
    int rows = static_cast<int>(sys.n_cells());
    for (const auto& a : levels) {
      linalg::check_aggregation(a, rows);
      EXPECT_LT(a.n_coarse, rows);
      rows = a.n_coarse;
    }
    EXPECT_LE(rows, 50);
    EXPECT_GT(levels[levels.size() - 2].n_coarse, 50);
  }
  const auto pairwise = multigrid_levels(sys, 1, 1, MultigridSettings::Coarsening::Pairwise);
  for (double w : pairwise[0].weight) EXPECT_NEAR(w, 1.0 / 8.0, 1e-12);
}
