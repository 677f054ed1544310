#include "aerohopf/grid/split.hpp"

#include <algorithm>

#include "aerohopf/core/error.hpp"

namespace aerohopf::grid {

namespace {

/// Cuts a patch at own index `at` along own direction `dir` if the range strictly straddles it;
/// the donor range is cut correspondingly.
std::vector<Patch> cut(const Patch& p, int dir, int at) {
  if (!(p.range.begin[dir] < at && at < p.range.end[dir])) return {p};
  Patch lo = p, hi = p;
  lo.range.end[dir] = at;
  hi.range.begin[dir] = at;
  if (p.type == BcType::Connection) {
    lo.donor_range.end = p.donor_point(lo.range.end);
    hi.donor_range.begin = p.donor_point(hi.range.begin);
  }
  return {lo, hi};
}

/// Own-block direction and index of a connection patch that correspond to donor index `s`
/// along donor direction `ddir`.
std::pair<int, int> own_index_for_donor(const Patch& p, int ddir, int s) {
  for (int a = 0; a < 3; ++a)
    if (p.transform.donor_dir(a) == ddir)
      return {a, p.range.begin[a] + p.transform.sign(a) * (s - p.donor_range.begin[ddir])};
  return {-1, 0};
}

/// Cuts every connection of blocks 0..nb-1 that points at b so that each piece lies on one side
/// of donor index s along dir, and retargets the pieces beyond s to block nb (b's upper half).
/// This includes b's own self-connections, whose donor is b.
void retarget_connections(MultiBlockGrid& g, int b, int dir, int s, int nb) {
  for (int bi = 0; bi < nb; ++bi) {
    std::vector<Patch> out;
    for (const auto& p : g.blocks[bi].patches()) {
      if (p.type != BcType::Connection || p.donor_block != b) {
        out.push_back(p);
        continue;
      }
      const auto [own_dir, own_at] = own_index_for_donor(p, dir, s);
      for (Patch q : cut(p, own_dir, own_at)) {
        if (std::max(q.donor_range.begin[dir], q.donor_range.end[dir]) > s) {
          q.donor_block = nb;
          q.donor_range.begin[dir] -= s;
          q.donor_range.end[dir] -= s;
        }
        out.push_back(q);
      }
    }
    g.blocks[bi].patches() = out;
  }
}

}  // namespace

int split_block(MultiBlockGrid& g, int b, int dir, int s, const std::string& suffix) {
  const Block orig = g.blocks[b];
  const Ijk np = orig.n_points();
  AEROHOPF_CHECK(s > 0 && s < np[dir] - 1, "cannot split block '{}' at index {} along direction {}", orig.name(), s,
                 dir);
  const int nb = static_cast<int>(g.blocks.size());

  // 1. Cut and retarget every connection that points at b.
  retarget_connections(g, b, dir, s, nb);

  // 2. Split the points and b's own patches.
  Ijk na = np, nhi = np;
  na[dir] = s + 1;
  nhi[dir] = np[dir] - s;
  Block lo(orig.name(), na), hi(orig.name() + "_" + suffix, nhi);
  Ijk p;
  for (p[2] = 0; p[2] < np[2]; ++p[2])
    for (p[1] = 0; p[1] < np[1]; ++p[1])
      for (p[0] = 0; p[0] < np[0]; ++p[0]) {
        if (p[dir] <= s) lo.x(p) = orig.x(p);
        if (p[dir] >= s) {
          Ijk q = p;
          q[dir] -= s;
          hi.x(q) = orig.x(p);
        }
      }
  for (const auto& patch : g.blocks[b].patches()) {
    for (Patch q : cut(patch, dir, s)) {
      if (q.range.end[dir] <= s) {
        lo.add_patch(q);
      } else {
        q.range.begin[dir] -= s;
        q.range.end[dir] -= s;
        hi.add_patch(q);
      }
    }
  }
  g.blocks[b] = std::move(lo);
  g.blocks.push_back(std::move(hi));

  // 3. Join the halves.
  PointRange ra = g.blocks[b].face_range(make_face(dir, true));
  PointRange rb = g.blocks[nb].face_range(make_face(dir, false));
  add_connection_pair(g, b, ra, nb, rb, Transform({1, 2, 3}), "split");
  return nb;
}

}  // namespace aerohopf::grid
