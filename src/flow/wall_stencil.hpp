#pragma once
// The wall faces of the flow in their fixed order, and the cells each one's pressure is
// reconstructed from: shared by the surface output (forces.cpp) and the grid derivative
// (grid_derivative.cpp), which must visit the wall faces in the same order.
#include "aerohopf/flow/euler_system.hpp"
#include "aerohopf/flow/muscl.hpp"
#include "aerohopf/grid/face_cells.hpp"

namespace aerohopf::flow::detail {

/// The cells a wall face's pressure is reconstructed from: the two interior cells nearest the
/// wall (c0 nearest) and the first ghost beyond it, as block cell coordinates.
struct WallStencil {
  grid::Ijk c0, c1, g0;
  bool at_max = false;
};

inline WallStencil wall_stencil(const grid::Ijk& fc, int n, bool at_max) {
  WallStencil s{fc, fc, fc, at_max};
  if (at_max) {
    s.c0[n] -= 1;
    s.c1[n] -= 2;
  } else {
    s.c1[n] += 1;
    s.g0[n] -= 1;
  }
  return s;
}

/// Face pressure from conserved states: MUSCL towards the wall (order 2) or the nearest cell.
template <class T>
T face_pressure(const Cons<T>& u1, const Cons<T>& u0, const Cons<T>& ug, int order, const MusclParams& mp) {
  if (order != 2) return to_primitive(u0)[4];
  return muscl_face(to_primitive(u1), to_primitive(u0), to_primitive(ug), mp)[4];
}

/// Calls f(b, patch normal dir, face cell, stencil) for every wall face, in a fixed order.
template <class F>
void for_each_wall_face(const EulerSystem& sys, const F& f) {
  for (int b = 0; b < static_cast<int>(sys.grid().blocks.size()); ++b)
    for (const auto& p : sys.grid().blocks[b].patches()) {
      if (p.type != grid::BcType::Wall) continue;
      const int n = p.range.normal_dir();
      const bool at_max = p.range.begin[n] != 0;
      grid::for_each_face_cell(p.range, [&](const grid::Ijk& fc) { f(b, n, fc, wall_stencil(fc, n, at_max)); });
    }
}

}  // namespace aerohopf::flow::detail
