#include "aerohopf/flow/steady_solver.hpp"

#include <algorithm>
#include <cmath>

#include "aerohopf/core/error.hpp"
#include "aerohopf/core/resources.hpp"
#include "aerohopf/flow/multigrid_levels.hpp"
#include "aerohopf/stability/pseudo_transient.hpp"
#include "steady_linear.hpp"

namespace aerohopf::flow {

// Kept whole: the [steady] keys as one list, in the order docs/case_file.md shows them.
const TableSchema& steady_schema() {
  const SteadyOptions d;
  static const TableSchema t{
      "steady",
      "The steady solver (see [solvers.md](solvers.md#steady-flow)). Its multigrid keys are described in\n"
      "[performance.md](performance.md).",
      concat({
          {
              number("drop_orders", d.drop_orders, "converged when the rms residual has fallen by this many orders")
                  .range(0.1, 16.0),
              integer("max_steps", d.max_steps, "pseudo-time steps at most").range(1, 100000),
              number("cfl_start", d.cfl_start, "first CFL number").range(1e-3, 1e6),
              number("cfl_max", d.cfl_max, "largest CFL number").range(1.0, 1e20),
              number("cfl_exponent", d.cfl_exponent,
                     "CFL *= clamp(1.5 (r_old / r_new)^exponent, 0.5, 10) after each step")
                  .range(0.0, 3.0),
              integer("startup_order", d.startup_order, "order of the residual during the start-up").range(1, 2),
              number("startup_drop", d.startup_drop, "orders of drop before switching to the full scheme")
                  .range(0.0, 16.0),
              choice("operator", "matrix_free", {"matrix_free", "exact", "first_order"},
                     "the Newton operator: exact central-difference products of the second-order residual; the "
                     "assembled exact second-order Jacobian; or the first-order Jacobian"),
              preconditioner_key(
                  "preconditioner", d.multigrid,
                  "the aggregation multigrid cycle around block D-ILU of the first-order Jacobian, whose "
                  "GMRES counts hardly grow with the grid; or block ILU alone; `auto`: the cycle on grids "
                  "of 10,000 cells or more. With `operator = \"first_order\"` the steady solver uses block "
                  "ILU"),
          },
          multigrid_keys(d.multigrid),
          {
              integer("preconditioner_fill", d.preconditioner_fill,
                      "with `ilu`: 0, block ILU(0) of the first-order Jacobian; k, ILU(k)")
                  .range(0, 3),
              choice("preconditioner_precision", "single", {"single", "double"},
                     "the first-order Jacobian and its factors stored in float (half the memory, the same GMRES "
                     "iterations on AGARD coarse) or double; the multigrid cycle is always in float"),
              integer(
                  "preconditioner_interval", d.preconditioner_interval,
                  "with `matrix_free` or `exact`: steps between assemblies of the first-order Jacobian. 1 assembles "
                  "it every step and factors it in its own storage; more keeps it (one more block matrix in memory) "
                  "for that many steps, refactored with each step's pseudo-time shift, and reassembled early after "
                  "an order switch, a CFL cut or a missed linear tolerance")
                  .range(1, 1000),
              integer("jacobian_interval", d.jacobian_interval,
                      "with `first_order` only: steps between Jacobian updates")
                  .range(1, 1000),
              integer("krylov_dim", d.krylov_restart,
                      "GMRES(m); its m + 1 Krylov vectors are the largest item in memory")
                  .range(2, 1000)
                  .was("krylov_restart"),
              choice("krylov_basis", "auto", {"auto", "float", "double"},
                     "the Krylov basis in single precision (half its memory) on grids of 10,000 cells or more and in "
                     "double below; always float; always double"),
              integer("krylov_max_iters", d.krylov_max_iters, "GMRES iterations per Newton step at most")
                  .range(1, 100000),
              number("krylov_rtol", d.krylov_tol, "relative GMRES tolerance per step")
                  .range(1e-14, 0.99)
                  .was("krylov_tol"),
              number("max_update", d.max_change, "largest relative density or pressure change per step")
                  .range(1e-3, 10.0)
                  .was("max_change"),
              integer("max_retries", d.max_retries, "CFL cuts (x 0.1) after a failed step before the solve gives up")
                  .range(0, 50),
              integer("stall_steps", d.stall_steps,
                      "steps without a new residual minimum, counted from `stall_cfl`, before the solve stops as "
                      "stalled (the message gives its residual, best residual and target)")
                  .range(2, 100000),
              number("stall_cfl", d.stall_cfl, "the CFL from which stalls count; 0: 1e4 `cfl_start`").range(0.0, 1e20),
          },
      }),
  };
  return t;
}

SteadyOptions read_steady_options(const Section& s) {
  SteadyOptions o;
  o.cfl_start = s.number("cfl_start");
  o.cfl_max = s.number("cfl_max");
  o.cfl_exponent = s.number("cfl_exponent");
  o.max_steps = s.integer("max_steps");
  o.drop_orders = s.number("drop_orders");
  o.startup_order = s.integer("startup_order");
  o.startup_drop = s.number("startup_drop");
  const std::string op = s.choice("operator");
  o.op = op == "first_order" ? NewtonOperator::FirstOrder
         : op == "exact"     ? NewtonOperator::Exact
                             : NewtonOperator::MatrixFree;
  o.preconditioner_fill = s.integer("preconditioner_fill");
  o.multigrid = read_multigrid_settings(s, "preconditioner");
  o.krylov_restart = s.integer("krylov_dim");
  const std::string basis = s.choice("krylov_basis");
  o.float_basis_cells = basis == "float"    ? 0
                        : basis == "double" ? SteadyOptions::kNever
                                            : SteadyOptions::kFloatBasisCells;
  o.single_precision_preconditioner = s.choice("preconditioner_precision") == "single";
  o.krylov_max_iters = s.integer("krylov_max_iters");
  o.krylov_tol = s.number("krylov_rtol");
  o.max_change = s.number("max_update");
  o.max_retries = s.integer("max_retries");
  o.jacobian_interval = s.integer("jacobian_interval");
  o.preconditioner_interval = s.integer("preconditioner_interval");
  o.stall_steps = s.integer("stall_steps");
  o.stall_cfl = s.number("stall_cfl");
  s.finish();
  return o;
}

ResidualNorm residual_norm(const EulerSystem& sys, const std::vector<double>& r) {
  ResidualNorm n;
  double worst = -1.0, sum = 0.0;
  for (std::size_t c = 0; c < sys.n_cells(); ++c)
    for (int v = 0; v < kNumVars; ++v) {
      const double x = r[kNumVars * c + v];
      sum += x * x;
      if (!(std::abs(x) <= worst)) {  // also catches NaN
        worst = std::isnan(x) ? 1e300 : std::abs(x);
        n.worst_cell = c;
        n.worst_var = v;
      }
    }
  n.l2 = std::sqrt(sum / static_cast<double>(r.size()));
  return n;
}

std::vector<double> spectral_radius(const EulerSystem& sys, const double* w) {
  std::vector<double> lam(sys.n_cells(), 0.0);
  for (int b = 0; b < static_cast<int>(sys.grid().blocks.size()); ++b) {
    const auto& geo = sys.geometry()[b];
    const grid::Ijk nc = sys.grid().blocks[b].n_cells();
    for (int k = 0; k < nc[2]; ++k)
      for (int j = 0; j < nc[1]; ++j)
        for (int i = 0; i < nc[0]; ++i) {
          const std::size_t c = sys.numbering().global(b, nc, i, j, k);
          const double* u = w + kNumVars * c;
          const Cons<double> U{u[0], u[1], u[2], u[3], u[4]};
          const double cs = std::sqrt(kGamma * pressure(U) / U[0]);
          double sum = 0.0;
          for (int d = 0; d < 3; ++d)
            for (int side = 0; side < 2; ++side) {
              grid::Ijk f{i, j, k};
              f[d] += side;
              const std::size_t fi = geo.metrics.face_layout[d].index(f[0], f[1], f[2]);
              const Vec3& S = geo.metrics.face_area[d][fi];
              const double un = (U[1] * S[0] + U[2] * S[1] + U[3] * S[2]) / U[0] - geo.face_sweep[d][fi];
              sum += 0.5 * (std::abs(un) + cs * S.norm());
            }
          lam[c] = sum;
        }
  }
  return lam;
}

bool physical_state(const std::vector<double>& w) {
  for (std::size_t c = 0; c + kNumVars <= w.size(); c += kNumVars) {
    const Cons<double> U{w[c], w[c + 1], w[c + 2], w[c + 3], w[c + 4]};
    if (!(U[0] > 0.0) || !(pressure(U) > 0.0)) return false;
  }
  return true;
}

void shift_state(std::vector<double>& w, const Cons<double>& delta) {
  for (std::size_t c = 0; c + kNumVars <= w.size(); c += kNumVars)
    for (int v = 0; v < kNumVars; ++v) w[c + v] += delta[v];
}

namespace {

/// Largest step fraction keeping every cell's density and pressure within max_change of their
/// values (linearised), so a bad early Newton step cannot make the state non-physical.
double relaxation(const std::vector<double>& w, const std::vector<double>& dw, double max_change) {
  double alpha = 1.0;
  for (std::size_t c = 0; c + kNumVars <= w.size(); c += kNumVars) {
    const double rho = w[c], drho = dw[c];
    const Cons<double> U{w[c], w[c + 1], w[c + 2], w[c + 3], w[c + 4]};
    const double p = pressure(U);
    const double u2 = (U[1] * U[1] + U[2] * U[2] + U[3] * U[3]) / (rho * rho);
    // dp = (gamma-1) [dE - u . d(rho u) + u^2/2 drho]
    const double dp =
        (kGamma - 1.0) * (dw[c + 4] - (U[1] * dw[c + 1] + U[2] * dw[c + 2] + U[3] * dw[c + 3]) / rho + 0.5 * u2 * drho);
    if (std::abs(drho) > max_change * rho) alpha = std::min(alpha, max_change * rho / std::abs(drho));
    if (std::abs(dp) > max_change * p) alpha = std::min(alpha, max_change * p / std::abs(dp));
  }
  return alpha;
}

/// The cell and equation of a residual entry, for messages.
std::string where(const EulerSystem& sys, std::size_t entry) {
  static const char* names[] = {"mass", "x-momentum", "y-momentum", "z-momentum", "energy"};
  const auto [b, ijk] = sys.locate(entry / kNumVars);
  const auto& m = sys.geometry()[b].metrics;
  const Vec3 x = m.centroid[m.cell_index(ijk[0], ijk[1], ijk[2])];
  return fmt::format(
      "largest residual in the {} equation, block {} '{}' cell (i, j, k) = {} at x = ({:.4g}, {:.4g}, {:.4g})",
      names[entry % kNumVars], b + 1, sys.grid().blocks[b].name(), grid::to_string(ijk), x[0], x[1], x[2]);
}

/// Switched evolution relaxation, bounded: the CFL follows the residual's fall, keeps growing
/// through a mild transient rise, and shrinks only when the residual jumps. A linear solve that
/// missed its tolerance means the CFL outran the preconditioner: hold it. A relaxed update means
/// the linearisation was trusted too far: shrink the pseudo-time step.
double next_cfl(const SteadyOptions& opts, const stability::PtcAccepted& a) {
  const double ratio = a.residual_old / std::max(a.residual_new, 1e-300);
  double growth = std::clamp(1.5 * std::pow(ratio, opts.cfl_exponent), 0.5, 10.0);
  if (!a.linear->converged) growth = std::min(growth, 1.0);
  if (a.relaxation < 1.0) growth = std::min(growth, std::max(0.1, a.relaxation));
  return std::min(opts.cfl_max, a.size * growth);
}

/// The loop's options: a trial is rejected if its residual grew 1000-fold, the CFL is cut by 10,
/// stalls count from stall_cfl (default 1e4 cfl_start) on.
stability::PseudoTransientOptions loop_options(const SteadyOptions& opts, const Stopwatch& clock) {
  stability::PseudoTransientOptions o;
  o.size_start = opts.cfl_start;
  o.max_steps = opts.max_steps;
  o.drop_orders = opts.drop_orders;
  o.target_residual = opts.target_residual;
  o.max_residual_growth = 1e3;
  o.max_retries = opts.max_retries;
  o.cut = 0.1;
  o.stall_steps = opts.stall_steps;
  o.stall_size = opts.stall_cfl > 0.0 ? opts.stall_cfl : 1e4 * opts.cfl_start;
  o.stall_linear_drop = 0.9;
  o.size_name = "CFL";
  o.linear_name = "GMRES";
  o.clock = &clock;
  return o;
}

/// A step of the loop as the flow reports it: before the order switch (stage 0) at the start-up
/// order.
SteadyStep steady_step(const stability::PtcStep& s, int startup_order, int final_order) {
  SteadyStep st;
  st.step = s.step;
  st.order = s.stage == 0 ? startup_order : final_order;
  st.residual = s.residual;
  st.cfl = s.size;
  st.linear_iterations = s.linear_iterations;
  st.linear_drop = s.linear_drop;
  st.relaxation = s.relaxation;
  st.wall_s = s.wall_s;
  return st;
}

/// The flow's hooks of the PTC loop except the step-size law: its residual and rms norm, the
/// shifted solve, the relaxation, the physical-state check, the switch from the start-up order
/// to the full one (with small steps again: the second-order transient, shocks sharpening and
/// moving, needs them).
template <class T>
stability::PseudoTransientProblem flow_problem(EulerSystem& sys, const SteadyOptions& opts,
                                               detail::SteadyLinearSolver<T>& linear, int& order, int final_order) {
  using stability::PtcStage;
  stability::PseudoTransientProblem pb;
  pb.residual = [&sys](const std::vector<double>& x, std::vector<double>& r) { sys.residual(x.data(), r.data()); };
  pb.norm = [&sys](const std::vector<double>& r) {
    const ResidualNorm n = residual_norm(sys, r);
    return stability::PtcNorm{n.l2, kNumVars * n.worst_cell + static_cast<std::size_t>(n.worst_var)};
  };
  pb.describe = [&sys](const std::vector<double>&, const stability::PtcNorm& n) { return where(sys, n.worst); };
  pb.solve = [&linear](const std::vector<double>& x, const std::vector<double>& r, const stability::PtcStepInfo& info,
                       std::vector<double>& dw) { return linear.solve(x.data(), r.data(), info, dw.data()); };
  pb.relaxation = [&opts](const std::vector<double>& x, const std::vector<double>& dw) {
    return relaxation(x, dw, opts.max_change);
  };
  pb.admissible = physical_state;
  pb.next_size = [&opts](const stability::PtcAccepted& a) { return next_cfl(opts, a); };
  pb.stage = [&sys, &opts, &linear, &order, final_order](double drop_orders, double& cfl) {
    if (order == final_order) return PtcStage::Final;
    if (drop_orders < opts.startup_drop) return PtcStage::Startup;
    order = final_order;
    FlowOptions fo = sys.options();
    fo.order = order;
    sys.set_options(fo);
    cfl = std::max(opts.cfl_start, 1e-2 * cfl);
    linear.refresh();
    return PtcStage::Switched;
  };
  return pb;
}

/// The PTC Newton-Krylov solve with the block ILU preconditioner stored as T: first order during
/// the start-up, then the system's order.
template <class T>
SteadyResult solve_steady_in(EulerSystem& sys, std::vector<double>& w, const SteadyOptions& opts,
                             const std::function<void(const SteadyStep&)>& progress) {
  const Stopwatch clock;
  const int final_order = sys.options().order;
  const int startup_order = std::min(opts.startup_order, final_order);
  int order = startup_order;
  FlowOptions fo = sys.options();
  fo.order = order;
  sys.set_options(fo);
  detail::SteadyLinearSolver<T> linear(sys, opts);
  const stability::PseudoTransientProblem pb = flow_problem(sys, opts, linear, order, final_order);
  const auto report = [&](const stability::PtcStep& s) {
    if (progress) progress(steady_step(s, startup_order, final_order));
  };
  const stability::PseudoTransientResult r = stability::pseudo_transient(pb, w, loop_options(opts, clock), report);
  SteadyResult res;
  res.converged = r.converged;
  res.residual0 = r.residual0;
  res.residual = r.residual;
  res.drop_orders = r.drop_orders;
  res.steps = r.steps;
  res.linear_iterations = r.linear_iterations;
  for (const stability::PtcStep& s : r.history) res.history.push_back(steady_step(s, startup_order, final_order));
  res.message = r.message;
  res.jacobian_s = linear.jacobian_s;
  res.ilu_s = linear.ilu_s;
  res.krylov_s = linear.krylov_s;
  res.jacobian_updates = linear.jacobian_updates;
  return res;
}

}  // namespace

SteadyResult solve_steady(EulerSystem& sys, std::vector<double>& w, const SteadyOptions& opts,
                          const std::function<void(const SteadyStep&)>& progress) {
  // Multigrid's levels are float.
  return opts.single_precision_preconditioner ||
                 (opts.multigrid.used_for(sys.n_cells()) && opts.op != NewtonOperator::FirstOrder)
             ? solve_steady_in<float>(sys, w, opts, progress)
             : solve_steady_in<double>(sys, w, opts, progress);
}

}  // namespace aerohopf::flow
