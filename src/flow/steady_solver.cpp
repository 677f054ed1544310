#include "aerohopf/flow/steady_solver.hpp"

#include <algorithm>
#include <cmath>

#include "aerohopf/core/error.hpp"
#include "aerohopf/core/resources.hpp"
#include "aerohopf/flow/jacobian.hpp"
#include "aerohopf/flow/multigrid_levels.hpp"
#include "aerohopf/linalg/block_ilu.hpp"
#include "aerohopf/linalg/multigrid.hpp"
#include "aerohopf/sundials/krylov.hpp"

namespace aerohopf::flow {

// Kept whole: the [steady] keys as one list, in the order docs/case_file.md shows them.
const TableSchema& steady_schema() {
  static const TableSchema t = [] {
    const SteadyOptions d;
    TableSchema s;
    s.name = "steady";
    s.doc =
        "The steady solver (see [solvers.md](solvers.md#steady-flow)). Its multigrid keys are described in\n"
        "[performance.md](performance.md).";
    s.keys = {
        number("drop_orders", d.drop_orders, "converged when the rms residual has fallen by this many orders")
            .range(0.1, 16.0),
        integer("max_steps", d.max_steps, "pseudo-time steps at most").range(1, 100000),
        number("cfl_start", d.cfl_start, "first CFL number").range(1e-3, 1e6),
        number("cfl_max", d.cfl_max, "largest CFL number").range(1.0, 1e20),
        number("cfl_exponent", d.cfl_exponent, "CFL *= clamp(1.5 (r_old / r_new)^exponent, 0.5, 10) after each step")
            .range(0.0, 3.0),
        integer("startup_order", d.startup_order, "order of the residual during the start-up").range(1, 2),
        number("startup_drop", d.startup_drop, "orders of drop before switching to the full scheme").range(0.0, 16.0),
        choice("operator", "matrix_free", {"matrix_free", "exact", "first_order"},
               "the Newton operator: exact central-difference products of the second-order residual; the "
               "assembled exact second-order Jacobian; or the first-order Jacobian"),
        preconditioner_key("preconditioner", d.multigrid,
                           "the aggregation multigrid cycle around block D-ILU of the first-order Jacobian, whose "
                           "GMRES counts hardly grow with the grid; or block ILU alone; `auto`: the cycle on grids "
                           "of 10,000 cells or more. With `operator = \"first_order\"` the steady solver uses block "
                           "ILU"),
    };
    for (KeySpec& k : multigrid_keys(d.multigrid)) s.keys.push_back(std::move(k));
    const std::vector<KeySpec> more = {
        integer("preconditioner_fill", d.preconditioner_fill,
                "with `ilu`: 0, block ILU(0) of the first-order Jacobian; k, ILU(k)")
            .range(0, 3),
        choice("preconditioner_precision", "single", {"single", "double"},
               "the first-order Jacobian and its factors stored in float (half the memory, the same GMRES "
               "iterations on AGARD coarse) or double; the multigrid cycle is always in float"),
        integer("preconditioner_interval", d.preconditioner_interval,
                "with `matrix_free` or `exact`: steps between assemblies of the first-order Jacobian. 1 assembles "
                "it every step and factors it in its own storage; more keeps it (one more block matrix in memory) "
                "for that many steps, refactored with each step's pseudo-time shift, and reassembled early after "
                "an order switch, a CFL cut or a missed linear tolerance")
            .range(1, 1000),
        integer("jacobian_interval", d.jacobian_interval, "with `first_order` only: steps between Jacobian updates")
            .range(1, 1000),
        integer("krylov_dim", d.krylov_restart, "GMRES(m); its m + 1 Krylov vectors are the largest item in memory")
            .range(2, 1000)
            .was("krylov_restart"),
        choice("krylov_basis", "auto", {"auto", "float", "double"},
               "the Krylov basis in single precision (half its memory) on grids of 10,000 cells or more and in "
               "double below; always float; always double"),
        integer("krylov_max_iters", d.krylov_max_iters, "GMRES iterations per Newton step at most").range(1, 100000),
        number("krylov_rtol", d.krylov_tol, "relative GMRES tolerance per step").range(1e-14, 0.99).was("krylov_tol"),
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
    };
    for (const KeySpec& k : more) s.keys.push_back(k);
    return s;
  }();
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

std::string where(const EulerSystem& sys, const ResidualNorm& n) {
  static const char* names[] = {"mass", "x-momentum", "y-momentum", "z-momentum", "energy"};
  const auto [b, ijk] = sys.locate(n.worst_cell);
  const auto& m = sys.geometry()[b].metrics;
  const Vec3 x = m.centroid[m.cell_index(ijk[0], ijk[1], ijk[2])];
  return fmt::format(
      "largest residual in the {} equation, block {} '{}' cell (i, j, k) = {} at x = ({:.4g}, {:.4g}, {:.4g})",
      names[n.worst_var], b + 1, sys.grid().blocks[b].name(), grid::to_string(ijk), x[0], x[1], x[2]);
}

/// The PTC Newton-Krylov loop with the block ILU preconditioner stored as T.
template <class T>
SteadyResult solve_steady_in(EulerSystem& sys, std::vector<double>& w, const SteadyOptions& opts,
                             const std::function<void(const SteadyStep&)>& progress) {
  Stopwatch clock;
  const std::size_t n = sys.size();
  const int final_order = sys.options().order;
  FlowOptions fo = sys.options();
  int order = std::min(opts.startup_order, final_order);
  fo.order = order;
  sys.set_options(fo);

  std::vector<double> r(n), dw(n), rhs(n), wt(n), scratch;
  const bool keep_a1 = opts.op == NewtonOperator::FirstOrder;  // A1 is then also the operator
  const bool multigrid = opts.multigrid.used_for(sys.n_cells());
  // A1 in double when it is the operator; otherwise only the preconditioner's matrix in T.
  BlockMatrix A1;
  linalg::BlockSparseMatrix<kNumVars, T> P;
  if (keep_a1)
    A1 = BlockMatrix(jacobian_pattern(sys, 1));
  else
    // (The multigrid's D-ILU smoothers work on the Jacobian's own pattern: no fill.)
    P = linalg::BlockSparseMatrix<kNumVars, T>(
        linalg::ilu_fill_pattern(jacobian_pattern(sys, 1), multigrid ? 0 : opts.preconditioner_fill));
  std::unique_ptr<BlockMatrix> J2;
  if (opts.op == NewtonOperator::Exact) J2 = std::make_unique<BlockMatrix>(jacobian_pattern(sys, 2));
  linalg::BlockIlu0<kNumVars, T> ilu;
  // Multigrid (float only): its V-cycle multiplies by the Newton matrix, so that matrix is kept
  // (in P itself, or in M when P is kept between assemblies) beside the smoothers' factors.
  std::unique_ptr<linalg::AggregationMultigrid<kNumVars>> mg;
  linalg::BlockSparseMatrix<kNumVars, T> M;
  if constexpr (std::is_same_v<T, float>) {
    if (multigrid && !keep_a1)
      mg = std::make_unique<linalg::AggregationMultigrid<kNumVars>>(multigrid_levels(sys, opts.multigrid),
                                                                    opts.multigrid.cycle);
  }
  sundials::Context ctx;
  sundials::KrylovOptions ko;
  ko.restart = opts.krylov_restart;
  ko.max_iters = opts.krylov_max_iters;
  ko.rel_tol = opts.krylov_tol;
  if (sys.n_cells() >= opts.float_basis_cells) ko.method = sundials::KrylovOptions::Method::FloatGmres;
  sundials::KrylovSolver gmres(ctx, static_cast<sundials::index>(n), ko);

  SteadyResult res;
  sys.residual(w.data(), r.data());
  ResidualNorm rn = residual_norm(sys, r);
  res.residual0 = rn.l2;
  if (!std::isfinite(rn.l2)) {
    res.message = "the initial residual is not finite: " + where(sys, rn);
    return res;
  }
  double cfl = opts.cfl_start;
  int cuts = 0;  // consecutive CFL cuts after failed steps
  int since_jacobian = 0;
  double best = 1e300;
  int since_best = 0;
  const double stall_cfl = opts.stall_cfl > 0.0 ? opts.stall_cfl : 1e4 * opts.cfl_start;
  bool refresh_jacobian = true;
  for (int step = 1; step <= opts.max_steps; ++step) {
    res.residual = rn.l2;
    res.drop_orders = std::log10(res.residual0 / std::max(rn.l2, 1e-300));
    if (order == final_order &&
        (res.drop_orders >= opts.drop_orders || (opts.target_residual > 0.0 && rn.l2 <= opts.target_residual))) {
      res.converged = true;
      break;
    }
    if (order < final_order && res.drop_orders >= opts.startup_drop) {
      order = final_order;  // switch to the full scheme; its residual is larger again
      fo.order = order;
      sys.set_options(fo);
      sys.residual(w.data(), r.data());
      rn = residual_norm(sys, r);
      res.residual0 = std::max(res.residual0, rn.l2);
      // The second-order transient (shocks sharpening and moving) needs small steps again.
      cfl = std::max(opts.cfl_start, 1e-2 * cfl);
      refresh_jacobian = true;
      continue;
    }
    SteadyStep st;
    st.step = step;
    st.order = order;
    st.residual = rn.l2;
    st.cfl = cfl;
    const std::vector<double> lam = spectral_radius(sys, w.data());
    std::vector<double> shift(sys.n_cells());
    for (std::size_t c = 0; c < sys.n_cells(); ++c) shift[c] = lam[c] / (cfl * sys.volume(c));  // 1/dt

    Stopwatch t;
    // M = diag(1/dt) - A1 (A = dR/dw has negative eigenvalues for a stable state).
    const auto shift_in_place = [&](auto& J) {
      for (int idx = 0; idx < J.nnz_blocks(); ++idx) J.block_at(idx) *= -1;
      J.add_to_diagonal(shift);
    };
    // A kept Jacobian is reassembled every `interval` steps, and after an order switch, a CFL
    // cut or a failed linear solve.
    const auto update = [&](auto& J, int interval) {
      if (++since_jacobian >= interval || refresh_jacobian) {
        assemble_jacobian(sys, w.data(), 1, J);
        ++res.jacobian_updates;
        since_jacobian = 0;
        refresh_jacobian = false;
      }
      res.jacobian_s += t.seconds();
      t.reset();
    };
    try {
      if (keep_a1) {
        // A1 is also the operator; M is formed in place for the factorisation and undone afterwards.
        update(A1, opts.jacobian_interval);
        shift_in_place(A1);
        ilu.factor(A1);
        shift_in_place(A1);  // -(S - A1) + S = A1 again
      } else if (mg) {
        if constexpr (std::is_same_v<T, float>) {
          update(P, opts.preconditioner_interval);
          if (opts.preconditioner_interval > 1) {
            M = P;
            shift_in_place(M);
            mg->factor(M);
          } else {
            shift_in_place(P);  // reassembled at the next step
            mg->factor(P);
          }
        }
      } else if (opts.preconditioner_interval > 1) {
        // Near convergence the Jacobian hardly moves (a trace's warm start, AGARD coarse: 0.5 s an
        // assembly, a third of a step).
        update(P, opts.preconditioner_interval);
        ilu.factor_diagonal_minus(P, shift);
      } else {
        // The preconditioner is factorised in the Jacobian's own storage: one block matrix in
        // memory, not two (the Jacobian is assembled afresh every step).
        ilu.release();
        update(P, 1);
        shift_in_place(P);
        ilu.factor(std::move(P));
      }
    } catch (const linalg::SingularPivot& e) {
      if (mg && mg->failed_level() > 0)
        fail("steady step {} (CFL {:.3g}): {} of the multigrid preconditioner's coarse level {} ({} aggregated cells)",
             step, cfl, e.what(), mg->failed_level(), mg->level_rows(mg->failed_level()));
      fail("steady step {} (CFL {:.3g}): {}, at {}", step, cfl, e.what(),
           sys.cell_name(static_cast<std::size_t>(e.row())));
    }
    res.ilu_s += t.seconds();
    const bool exact_assembled = J2 && order == 2;
    if (exact_assembled) {
      t.reset();
      assemble_jacobian(sys, w.data(), 2, *J2);
      res.jacobian_s += t.seconds();
    }

    const auto apply = [&](const double* x, double* y) {
      if (opts.op == NewtonOperator::FirstOrder) {
        A1.multiply(x, y);
      } else if (exact_assembled) {
        J2->multiply(x, y);
      } else {
        matrix_free_product(sys, w.data(), x, y, scratch);
      }
      for (std::size_t c = 0; c < sys.n_cells(); ++c)
        for (int v = 0; v < kNumVars; ++v) y[kNumVars * c + v] = shift[c] * x[kNumVars * c + v] - y[kNumVars * c + v];
    };
    const auto precond = [&](const double* x, double* y) {
      if (mg)
        mg->solve(x, y);
      else
        ilu.solve(x, y);
    };
    std::fill(dw.begin(), dw.end(), 0.0);
    t.reset();
    const sundials::KrylovResult kr = gmres.solve(apply, precond, r.data(), dw.data());
    res.krylov_s += t.seconds();
    st.linear_iterations = kr.iterations;
    st.linear_drop = kr.initial_residual > 0 ? kr.final_residual / kr.initial_residual : 0.0;
    res.linear_iterations += kr.iterations;

    st.relaxation = relaxation(w, dw, opts.max_change);
    for (std::size_t i = 0; i < n; ++i) wt[i] = w[i] + st.relaxation * dw[i];
    bool ok = physical_state(wt);
    ResidualNorm rt;
    if (ok) {
      sys.residual(wt.data(), rhs.data());
      rt = residual_norm(sys, rhs);
      ok = std::isfinite(rt.l2) && rt.l2 < 1e3 * rn.l2;
    }
    if (!ok) {
      if (++cuts > opts.max_retries) {
        res.message = fmt::format("step {} failed at CFL {:.3g} after {} CFL cuts (GMRES: {}): {}", step, cfl,
                                  opts.max_retries, kr.message.empty() ? "ok" : kr.message, where(sys, rn));
        break;
      }
      cfl *= 0.1;
      refresh_jacobian = true;
      continue;
    }
    cuts = 0;
    // Switched evolution relaxation, bounded: the CFL follows the residual's fall, keeps growing
    // through a mild transient rise, and shrinks only when the residual jumps.
    // A linear solve that missed its tolerance means the CFL outran the preconditioner: hold it.
    const double ratio = rn.l2 / std::max(rt.l2, 1e-300);
    double growth = std::clamp(1.5 * std::pow(ratio, opts.cfl_exponent), 0.5, 10.0);
    if (!kr.converged) {
      growth = std::min(growth, 1.0);
      refresh_jacobian = true;
    }
    // A relaxed update means the linearisation was trusted too far: shrink the pseudo-time step.
    if (st.relaxation < 1.0) growth = std::min(growth, std::max(0.1, st.relaxation));
    cfl = std::min(opts.cfl_max, cfl * growth);
    w.swap(wt);
    r.swap(rhs);
    rn = rt;
    res.steps = step;
    st.wall_s = clock.seconds();
    res.history.push_back(st);
    if (progress) progress(st);
    // At the largest CFL the residual can only fall to the round-off floor; stop when it has not
    // set a new minimum for a while, and say so.
    if (rn.l2 < best) {
      best = rn.l2;
      since_best = 0;
    } else if ((cfl >= stall_cfl || st.linear_drop > 0.9) && ++since_best >= opts.stall_steps) {
      // Counted in the Newton regime, and at any CFL for steps whose GMRES made next to no
      // progress: such a step leaves w as it was and holds the CFL, so the solve would repeat it
      // until max_steps (a start with the wrong free stream, see shift_state).
      const double target = std::max(res.residual0 * std::pow(10.0, -opts.drop_orders), opts.target_residual);
      res.message = fmt::format(
          "stalled at CFL {:.3g}: no new residual minimum in {} steps (residual {:.3e}, best {:.3e}, "
          "target {:.3e}); {}",
          cfl, opts.stall_steps, rn.l2, best, target, where(sys, rn));
      break;
    }
  }
  res.residual = rn.l2;
  res.drop_orders = std::log10(res.residual0 / std::max(rn.l2, 1e-300));
  if (!res.converged && res.message.empty())
    res.message = fmt::format("not converged in {} steps: residual dropped {:.2f} of {:.1f} orders; {}", opts.max_steps,
                              res.drop_orders, opts.drop_orders, where(sys, rn));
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
