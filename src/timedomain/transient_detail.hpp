#pragma once
// Private pieces shared by the CVODE and IDA transient drivers: option checks, the stepping loop
// (observer calls, dense output, finiteness checks, the step cap) behind a small Stepper of hooks,
// and the failure message that names the integrator flag and the callback's error. Not installed.
#include <sundials/sundials_linearsolver.h>

#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "aerohopf/sundials/trampoline.hpp"
#include "aerohopf/timedomain/transient.hpp"

namespace aerohopf::timedomain::detail {

/// What the stepping loop needs from an integrator. `w` is the integrator's state (its N_Vector
/// is a view over it); step() takes one step towards t_end and returns the SUNDIALS flag;
/// interpolate() writes the dense-output state at t (within the last step) and returns the flag;
/// failure() explains a negative flag.
struct Stepper {
  std::vector<double>* w = nullptr;
  std::function<int(double& t)> step;
  std::function<int(double t, std::vector<double>& out)> interpolate;
  std::function<void(TransientStats& stats)> stats;
  std::function<std::string(int flag)> failure;
};

/// Throws aerohopf::Error naming `who` for inconsistent options or an n = 0 / w0 size mismatch.
void check_options(const TransientOptions& o, std::size_t n, std::size_t w0_size, const char* who);

/// Runs the stepper from (o.t0, *s.w) to o.t_end, calling the observer as documented for
/// integrate_cvode; never leaves a non-finite state in the result.
TransientResult march(const TransientOptions& o, const Stepper& s, const TransientObserver& observer, const char* who);

/// True if v[0, n) holds only finite numbers (no floating-point exception is raised).
bool all_finite(const double* v, std::size_t n);
/// Throws sundials::RecoverableError when f[0, n) has a non-finite entry (`what` names f).
void require_finite(const double* f, std::size_t n, const char* what, double t);

/// After a failed SUNDIALS call: the stored callback error's message ("" if none) and clears it.
/// An aerohopf::Error is a failed evaluation and becomes text; any other exception is rethrown.
std::string take_callback_error(sundials::CallbackGuard& guard);

/// "NAME" for a string SUNDIALS malloc'd (CVodeGetReturnFlagName, IDAGetReturnFlagName); frees it.
std::string take_c_string(char* s);

/// The failure text: "{flag_name} ({flag}) at t = .., step .., h = ..: {solver}; {callback}".
std::string failure_text(const std::string& flag_name, int flag, double t, long step, double h,
                         const std::string& solver_text, const std::string& callback_text);

/// SUNDIALS error handler (CVODE and IDA share the signature): keeps the latest message in the
/// std::string at user instead of printing it.
void record_error(int code, const char* module, const char* function, char* msg, void* user);

struct LinSolDeleter {
  void operator()(SUNLinearSolver s) const noexcept { SUNLinSolFree(s); }
};
using LinSolPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinSolDeleter>;

/// SUNLinSol_SPGMR with the given preconditioning type (SUN_PREC_*) and Krylov dimension.
LinSolPtr make_spgmr(N_Vector tmpl, int pretype, int krylov_dim, SUNContext ctx, const char* who);

}  // namespace aerohopf::timedomain::detail
