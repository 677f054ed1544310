// KINSOL's return flags in words: their names (kinsol_flag_name) and, for the failures a user
// meets, what they mean (detail::kinsol_flag_meaning, in newton_krylov's messages).
#include <kinsol/kinsol.h>

#include "aerohopf/stability/newton_krylov.hpp"
#include "kinsol_flags.hpp"

namespace aerohopf::stability {

const char* kinsol_flag_name(int flag) {
  switch (flag) {
    case KIN_SUCCESS:
      return "KIN_SUCCESS";
    case KIN_INITIAL_GUESS_OK:
      return "KIN_INITIAL_GUESS_OK";
    case KIN_STEP_LT_STPTOL:
      return "KIN_STEP_LT_STPTOL";
    case KIN_WARNING:
      return "KIN_WARNING";
    case KIN_MEM_NULL:
      return "KIN_MEM_NULL";
    case KIN_ILL_INPUT:
      return "KIN_ILL_INPUT";
    case KIN_NO_MALLOC:
      return "KIN_NO_MALLOC";
    case KIN_MEM_FAIL:
      return "KIN_MEM_FAIL";
    case KIN_LINESEARCH_NONCONV:
      return "KIN_LINESEARCH_NONCONV";
    case KIN_MAXITER_REACHED:
      return "KIN_MAXITER_REACHED";
    case KIN_MXNEWT_5X_EXCEEDED:
      return "KIN_MXNEWT_5X_EXCEEDED";
    case KIN_LINESEARCH_BCFAIL:
      return "KIN_LINESEARCH_BCFAIL";
    case KIN_LINSOLV_NO_RECOVERY:
      return "KIN_LINSOLV_NO_RECOVERY";
    case KIN_LINIT_FAIL:
      return "KIN_LINIT_FAIL";
    case KIN_LSETUP_FAIL:
      return "KIN_LSETUP_FAIL";
    case KIN_LSOLVE_FAIL:
      return "KIN_LSOLVE_FAIL";
    case KIN_SYSFUNC_FAIL:
      return "KIN_SYSFUNC_FAIL";
    case KIN_FIRST_SYSFUNC_ERR:
      return "KIN_FIRST_SYSFUNC_ERR";
    case KIN_REPTD_SYSFUNC_ERR:
      return "KIN_REPTD_SYSFUNC_ERR";
    case KIN_VECTOROP_ERR:
      return "KIN_VECTOROP_ERR";
    case KIN_CONTEXT_ERR:
      return "KIN_CONTEXT_ERR";
    default:
      return "unknown KINSOL flag";
  }
}

namespace detail {

const char* kinsol_flag_meaning(int flag) {
  switch (flag) {
    case KIN_STEP_LT_STPTOL:
      return "the step fell below step_tol while the residual is still above ftol (stalled)";
    case KIN_LINESEARCH_NONCONV:
      return "the line search found no acceptable step";
    case KIN_MAXITER_REACHED:
      return "the Newton iteration limit was reached";
    case KIN_MXNEWT_5X_EXCEEDED:
      return "five consecutive steps exceeded the maximum Newton step (diverging)";
    case KIN_LINESEARCH_BCFAIL:
      return "the line search could not satisfy the beta condition";
    case KIN_LINSOLV_NO_RECOVERY:
      return "the Krylov solve failed even with a fresh preconditioner";
    case KIN_LSETUP_FAIL:
      return "the preconditioner setup failed";
    case KIN_LSOLVE_FAIL:
      return "the linear solve failed unrecoverably";
    case KIN_SYSFUNC_FAIL:
      return "the residual evaluation failed unrecoverably";
    case KIN_FIRST_SYSFUNC_ERR:
      return "the residual failed at the initial guess";
    case KIN_REPTD_SYSFUNC_ERR:
      return "the residual failed repeatedly";
    default:
      return "";
  }
}

}  // namespace detail

}  // namespace aerohopf::stability
