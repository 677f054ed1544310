#pragma once
// Internal to the flow module: the one loop over a block's faces that the residual, the
// Jacobian products, the assembled Jacobians and the grid derivative all use, so that each adds
// its face terms in the same order, and the scatter of a face's flux to the cells on either side.
#include <array>
#include <cstddef>

#include "aerohopf/grid/cell_field.hpp"
#include "aerohopf/grid/metrics.hpp"

namespace aerohopf::flow::detail {

/// One face of a block: normal to direction d, at position ijk (the index of its right cell),
/// at `face` in the face layout of d. In a padded cell layout (two ghost layers) its stencil is
/// right - 2 stride, right - stride (the left cell), right and right + stride.
struct FaceVisit {
  int d = 0;
  std::size_t face = 0;
  grid::Ijk ijk{};
  std::size_t right = 0;      ///< the right cell's index in the padded layout
  std::ptrdiff_t stride = 0;  ///< between neighbouring cells along d in the padded layout

  /// The stencil cells L2, L1, R1, R2 as block cell coordinates (ghosts outside 0..n-1).
  std::array<grid::Ijk, 4> stencil() const {
    std::array<grid::Ijk, 4> st;
    for (int s = 0; s < 4; ++s) {
      st[s] = ijk;
      st[s][d] += s - 2;
    }
    return st;
  }
};

/// Calls f(const FaceVisit&) for every face of a block of the padded layout `lay`: direction 0,
/// 1, 2, and within each k, j, i with i fastest.
template <class F>
void for_each_face(const grid::CellLayout& lay, const F& f) {
  const std::ptrdiff_t strides[3] = {1, static_cast<std::ptrdiff_t>(lay.stride_j),
                                     static_cast<std::ptrdiff_t>(lay.stride_k)};
  FaceVisit v;
  for (int d = 0; d < 3; ++d) {
    grid::FaceLayout fl;
    fl.n = lay.n;
    fl.n[d] += 1;
    v.d = d;
    v.stride = strides[d];
    for (int k = 0; k < fl.n[2]; ++k)
      for (int j = 0; j < fl.n[1]; ++j)
        for (int i = 0; i < fl.n[0]; ++i) {
          v.face = fl.index(i, j, k);
          v.ijk = {i, j, k};
          v.right = lay.index(i, j, k);
          f(static_cast<const FaceVisit&>(v));
        }
  }
}

/// The interior cells of a face: add(left cell, -1.0) if the face has one on its left, then
/// add(right cell, +1.0) if on its right (a face on the block's boundary has one of them).
template <class Add>
void scatter_to_cells(const FaceVisit& v, const grid::Ijk& n_cells, const Add& add) {
  if (v.ijk[v.d] > 0) {
    grid::Ijk l = v.ijk;
    l[v.d] -= 1;
    add(l, -1.0);
  }
  if (v.ijk[v.d] < n_cells[v.d]) add(v.ijk, 1.0);
}

}  // namespace aerohopf::flow::detail
