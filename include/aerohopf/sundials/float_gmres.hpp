#pragma once
// Restarted GMRES as a SUNDIALS linear solver (matrix-free, SUNLINEARSOLVER_ITERATIVE) whose
// Krylov basis is stored in single precision: (maxl + 1) n floats instead of SPGMR's doubles,
// half the largest array of a Newton-Krylov solve. The Arnoldi coefficients, the Givens rotations,
// the solution update and each restart's residual b - A x are double: the basis precision limits
// only how far one cycle can reduce the residual (to about 1e-6 of its start), and a restart goes
// on from the true residual. Same conventions as SUNLinSol_SPGMR: right preconditioning (or none),
// scaling vectors s1 (residual) and s2 (solution), stop when ||s1 (b - A x)||_2 <= tol; returns
// SUNLS_SUCCESS, SUNLS_RES_REDUCED (restarts used up, residual reduced) or SUNLS_CONV_FAIL.
// Unlike SPGMR's estimate, a success claimed for more than 1e5 of reduction in one cycle, and the
// last cycle's residual, are checked with the true residual (one more product).
// Serial N_Vectors only (the data pointer is read directly).
#include <sundials/sundials_linearsolver.h>

namespace aerohopf::sundials {

/// A new solver for vectors shaped like tmpl (serial), pretype SUN_PREC_NONE or SUN_PREC_RIGHT,
/// Krylov dimension maxl > 0. Throws aerohopf::Error for bad input; free with SUNLinSolFree.
SUNLinearSolver make_float_gmres(N_Vector tmpl, int pretype, int maxl, SUNContext ctx);
/// Restarts after the first cycle (default 0, as SPGMR's); negative is taken as 0.
int float_gmres_set_max_restarts(SUNLinearSolver s, int max_restarts);
/// SUN_PREC_NONE or SUN_PREC_RIGHT; SUNLS_ILL_INPUT for left or both.
int float_gmres_set_prec_type(SUNLinearSolver s, int pretype);
/// True if s was made by make_float_gmres.
bool is_float_gmres(SUNLinearSolver s);

}  // namespace aerohopf::sundials
