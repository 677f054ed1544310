#pragma once
// Steady states of the Euler equations by Newton-Krylov with pseudo-transient continuation:
// (V/dt - A) dw = R(w) with local time steps whose CFL grows as the residual falls (bounded
// switched evolution relaxation), GMRES preconditioned by the first-order Jacobian (the
// multigrid cycle with D-ILU smoothing by default, flow/multigrid_levels.hpp; or block ILU), and
// the exact second-order operator applied matrix-free (or assembled), so the final steps are
// Newton steps on the second-order residual. The loop is the stability layer's pseudo_transient
// (stability/pseudo_transient.hpp) with the flow's hooks: residual, rms norm, shifted solve, CFL
// law, relaxation, physical-state check and the switch from the start-up order.
#include <functional>
#include <string>
#include <vector>

#include "aerohopf/core/case_file.hpp"
#include "aerohopf/flow/euler_system.hpp"
#include "aerohopf/flow/multigrid_levels.hpp"

namespace aerohopf::flow {

enum class NewtonOperator { FirstOrder, MatrixFree, Exact };

struct SteadyOptions {
  double cfl_start = 5.0;
  double cfl_max = 1e10;
  double cfl_exponent = 1.0;  ///< CFL *= clamp(1.5 (r_old / r_new)^exponent, 0.5, 10)
  int max_steps = 200;
  double drop_orders = 10.0;  ///< converged when rms(R) falls by this many orders
  /// ... or to this absolute level (0: off). A warm start from a nearby solution begins orders
  /// below a cold one; given the cold solve's final residual, it stops at the same accuracy.
  double target_residual = 0.0;
  int startup_order = 1;      ///< order of the residual during start-up (1 or 2)
  double startup_drop = 1.0;  ///< orders of drop before switching to the full order
  NewtonOperator op = NewtonOperator::MatrixFree;
  /// Level of fill of the block ILU preconditioner of the first-order Jacobian: 0, ILU(0) on its
  /// pattern; k, ILU(k). AGARD coarse, M 0.96 from the free stream: 229 GMRES iterations and
  /// 13.8 s with ILU(1), 396 and 17.4 s with ILU(0), 15 MB more (81 -> 96 MB); ILU(2) 17.0 s.
  /// The default stays 0: a solve ends anywhere in the last step's two orders, and with ILU(1)
  /// the Isogai slab's equilibrium ended above the reduced Hopf form's 1e-8 (inf-norm 6.4e-7).
  int preconditioner_fill = 0;
  /// The preconditioner: aggregation multigrid (a V-cycle over agglomerated grids, pairwise by default,
  /// block ILU smoothing, flow/multigrid_levels.hpp) or block ILU alone (multigrid.on false).
  MultigridSettings multigrid;
  int krylov_restart = 30;  ///< GMRES(m), steady.krylov_dim: m + 1 Krylov vectors dominate the memory
  /// The Krylov basis in single precision (sundials/float_gmres.hpp), half the memory of those
  /// m + 1 vectors, on grids of at least this many cells ("auto": kFloatBasisCells; "float": 0;
  /// "double": never). The Newton step's linear tolerance (steady.krylov_rtol, 1e-2) is far above float's
  /// rounding, and the residual that decides convergence is evaluated in double: the Newton path
  /// is the same, the iterate it stops at moves within the last step's reduction. Small grids,
  /// where memory is no concern, keep the double basis and its reproducible last digits.
  std::size_t float_basis_cells = kFloatBasisCells;
  static constexpr std::size_t kFloatBasisCells = 10000;
  static constexpr std::size_t kNever = static_cast<std::size_t>(-1);
  bool single_precision_preconditioner = true;  ///< float block ILU: half the memory of double
  int krylov_max_iters = 120;
  double krylov_tol = 1e-2;   ///< relative GMRES tolerance per step (steady.krylov_rtol)
  double max_change = 0.5;    ///< largest relative density/pressure change per step (steady.max_update)
  int max_retries = 6;        ///< CFL cuts (x 0.1) after a failed step before giving up
  int jacobian_interval = 3;  ///< operator first_order only: steps between Jacobian updates
  /// Operators matrix_free and exact: steps between updates of the first-order Jacobian that the
  /// block ILU is built from (1: every step, factorised in the Jacobian's own storage; more keeps
  /// the Jacobian, one more block matrix in memory, and refactorises it with each step's pseudo-time
  /// shift). Reassembled also after an order switch, a CFL cut or a linear solve that missed its
  /// tolerance.
  int preconditioner_interval = 1;
  int stall_steps = 15;    ///< at CFL >= stall_cfl: stop after this many steps without a new minimum
  double stall_cfl = 0.0;  ///< stalls count from this CFL on (0: 1e4 cfl_start)
};

/// The [steady] table's keys.
const TableSchema& steady_schema();
/// Reads [steady] (a section of steady_schema()); unknown keys and bad values throw aerohopf::Error naming file:line.
SteadyOptions read_steady_options(const Section& s);

struct SteadyStep {
  int step = 0;
  int order = 2;
  double residual = 0.0;  ///< rms(R) before the step
  double cfl = 0.0;
  int linear_iterations = 0;
  double linear_drop = 0.0;  ///< achieved GMRES residual reduction
  double relaxation = 1.0;   ///< update scaling applied for robustness
  double wall_s = 0.0;
};

struct SteadyResult {
  bool converged = false;
  double residual0 = 0.0;
  double residual = 0.0;
  double drop_orders = 0.0;
  int steps = 0;
  int linear_iterations = 0;
  std::vector<SteadyStep> history;
  std::string message;
  double jacobian_s = 0.0, ilu_s = 0.0, krylov_s = 0.0;  ///< time spent, summed over steps
  int jacobian_updates = 0;                              ///< first-order Jacobian assemblies (the block ILU's matrix)
};

/// True if every cell of the flow state w has positive density and pressure (and no NaN).
bool physical_state(const std::vector<double>& w);

/// Adds `delta` (a change of free stream, U_new - U_old) to the state of every cell of w.
/// A flow solved at one Mach number and restarted at another carries the old free stream
/// everywhere, and that error is a uniform offset: it makes no flux in the interior, so the
/// residual it leaves sits in the far-field cells, and the second-order operator is nearly
/// singular on it (a uniform change of state is all but in its null space). From such a start
/// GMRES with the block ILU makes no progress at all (AGARD coarse, the flow at M 0.50 restarted
/// at M 0.53: a drop of 0.99 in 120 iterations at every step). Shifted by the change of free
/// stream, the same start converges in 5 Newton steps from CFL 1e3.
void shift_state(std::vector<double>& w, const Cons<double>& delta);

/// Solves R(w) = 0 from the state in w (e.g. the free stream), overwriting w. `progress` is
/// called after every step. A stalled or diverging solve returns converged = false with a
/// message naming the cell with the largest residual; it never leaves NaN in w.
SteadyResult solve_steady(EulerSystem& sys, std::vector<double>& w, const SteadyOptions& opts,
                          const std::function<void(const SteadyStep&)>& progress = {});

/// rms(R) over all cells and equations (R = dw/dt, not volume-weighted: its round-off floor,
/// set by the smallest cells, lies ~16 orders below an impulsive start's residual, whereas a
/// volume-weighted norm's floor, set by the large far-field cells, was only ~10 orders down),
/// and the cell and equation of the largest |R|.
struct ResidualNorm {
  double l2 = 0.0;
  std::size_t worst_cell = 0;
  int worst_var = 0;
};
ResidualNorm residual_norm(const EulerSystem& sys, const std::vector<double>& r);

/// Sum over each cell's faces of (|u.n - v_face| + c) |S| / 2: the local time step is
/// CFL V / lambda.
std::vector<double> spectral_radius(const EulerSystem& sys, const double* w);

}  // namespace aerohopf::flow
