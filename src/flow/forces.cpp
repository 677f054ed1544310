#include "aerohopf/flow/forces.hpp"

#include <cmath>

#include "aerohopf/core/dual.hpp"
#include "aerohopf/flow/muscl.hpp"
#include "aerohopf/grid/face_cells.hpp"
#include "wall_stencil.hpp"

namespace aerohopf::flow {

using detail::face_pressure;
using detail::for_each_wall_face;
using detail::WallStencil;

namespace {

Cons<double> cons_at(const grid::CellField& field, const grid::Ijk& c) {
  const double* u = field.at(c);
  return {u[0], u[1], u[2], u[3], u[4]};
}

}  // namespace

std::vector<WallFace> wall_faces(const EulerSystem& sys, const double* w) {
  sys.load_state(w);
  std::vector<WallFace> out;
  const double pinf = pressure(sys.free_stream());
  const MusclParams mp{sys.options().kappa, sys.options().limiter_eps};
  for_each_wall_face(sys, [&](int b, int n, const grid::Ijk& fc, const WallStencil& st) {
    const grid::Block& blk = sys.grid().blocks[b];
    const auto& field = sys.state_field()[b];
    WallFace wf;
    wf.block = b;
    wf.face = fc;
    wf.dir = n;
    const Vec3& S = sys.geometry()[b].metrics.area(n, fc);
    const Vec3 A_out = st.at_max ? S : Vec3(-S);  // out of the flow, into the body
    grid::Ijk e1{0, 0, 0}, e2{0, 0, 0};
    e1[(n + 1) % 3] = 1;
    e2[(n + 2) % 3] = 1;
    wf.centre = 0.25 * (blk.x(fc) + blk.x(grid::operator+(fc, e1)) + blk.x(grid::operator+(fc, e2)) +
                        blk.x(grid::operator+(grid::operator+(fc, e1), e2)));
    wf.p = face_pressure(cons_at(field, st.c1), cons_at(field, st.c0), cons_at(field, st.g0), sys.options().order, mp);
    wf.cp = 2.0 * (wf.p - pinf);
    wf.force = (wf.p - pinf) * A_out;
    out.push_back(wf);
  });
  return out;
}

std::vector<WallPressureGradient> wall_pressure_gradients(const EulerSystem& sys, const double* w) {
  sys.load_state(w);
  const MusclParams mp{sys.options().kappa, sys.options().limiter_eps};
  // Ghost rule of each ghost cell, per block (layout index -> rule).
  std::vector<std::vector<int>> rule_of(sys.grid().blocks.size());
  for (std::size_t b = 0; b < rule_of.size(); ++b) {
    rule_of[b].assign(grid::CellLayout(sys.grid().blocks[b].n_cells()).size, -1);
    for (std::size_t r = 0; r < sys.ghost_rules()[b].size(); ++r)
      rule_of[b][sys.ghost_rules()[b][r].dst] = static_cast<int>(r);
  }
  using D = Dual<15>;
  std::vector<WallPressureGradient> out;
  for_each_wall_face(sys, [&](int b, int, const grid::Ijk&, const WallStencil& st) {
    const grid::Ijk nc = sys.grid().blocks[b].n_cells();
    const auto& field = sys.state_field()[b];
    const GhostRule& rule = sys.ghost_rules()[b][rule_of[b][field.layout().index(st.g0)]];
    const double* src = sys.state_field()[rule.src_block].data().data() + kNumVars * rule.src;
    Cons<D> u1, u0, us;
    const Cons<double> c1 = cons_at(field, st.c1), c0 = cons_at(field, st.c0);
    for (int v = 0; v < kNumVars; ++v) {
      u1[v] = D::variable(c1[v], v);
      u0[v] = D::variable(c0[v], 5 + v);
      us[v] = D::variable(src[v], 10 + v);
    }
    const D p = face_pressure(u1, u0, ghost_state(rule, us, sys.free_stream()), sys.options().order, mp);
    WallPressureGradient g;
    g.count = 3;
    g.cell = {sys.numbering().global(b, nc, st.c1[0], st.c1[1], st.c1[2]),
              sys.numbering().global(b, nc, st.c0[0], st.c0[1], st.c0[2]), rule.src_cell};
    for (int s = 0; s < 3; ++s)
      for (int v = 0; v < kNumVars; ++v) g.dp[s][v] = p.d[5 * s + v];
    out.push_back(g);
  });
  return out;
}

ForceCoefficients force_coefficients(const EulerSystem& sys, const std::vector<WallFace>& faces) {
  ForceCoefficients fc;
  fc.force.setZero();
  fc.moment.setZero();
  const FlowOptions& o = sys.options();
  const Vec3 ref(o.x_moment, 0.0, o.z_moment);
  double projected = 0.0;
  for (const auto& f : faces) {
    fc.force += f.force;
    fc.moment += (f.centre - ref).cross(f.force);
  }
  // Planform area: half the wall area projected on the x-y plane (upper plus lower surface).
  for (const auto& f : faces) {
    const Vec3& S = sys.geometry()[f.block].metrics.area(f.dir, f.face);
    projected += std::abs(S.z());
  }
  fc.reference_area = o.reference_area > 0.0 ? o.reference_area : 0.5 * projected;
  const double a = o.alpha_deg * 3.14159265358979323846 / 180.0;
  const Vec3 lift(-std::sin(a), 0.0, std::cos(a)), drag(std::cos(a), 0.0, std::sin(a));
  const double q = 0.5 * fc.reference_area;  // dynamic pressure 1/2 in these units
  fc.cl = fc.force.dot(lift) / q;
  fc.cd = fc.force.dot(drag) / q;
  fc.cm = fc.moment.y() / (q * o.reference_chord);  // +y moment turns +x towards -z: nose up
  return fc;
}

}  // namespace aerohopf::flow
