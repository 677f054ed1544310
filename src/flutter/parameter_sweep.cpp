// The eigen start's parameter sweep: the structure-reduced p-k start on the aerodynamic transfer
// matrix, or shift-invert Arnoldi on the whole coupled Jacobian at every sweep value.
#include "aerohopf/flutter/parameter_sweep.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <sstream>

#include "aerohopf/core/progress.hpp"
#include "aerohopf/core/resources.hpp"

namespace aerohopf::flutter {

namespace {

/// Shift-invert Arnoldi on the whole coupled Jacobian at every sweep value, shifted at the
/// structural natural frequencies.
SweepStart arnoldi_sweep(const HopfCase& hc, const coupling::AeroelasticDynamics& dyn, const std::vector<double>& w0,
                         const std::vector<double>& p, std::size_t k, const std::vector<double>& values,
                         const Eigen::VectorXd& wn) {
  const char* name = hc.sweep_speed ? "U/U_ref" : "mu";
  std::ostringstream sweep;
  sweep << (hc.sweep_speed ? "speed_ratio" : "mu") << ",re_lambda,im_lambda\n";
  const std::vector<double> shifts(wn.data(), wn.data() + wn.size());
  const stability::HopfBracket br =
      stability::bracket_hopf(dyn, w0, p, k, values, shifts, hc.eig, [&](const stability::SweepPoint& s) {
        spdlog::info("sweep {} = {:.6g}: critical eigenvalue {:.5e} {:+.5e}i", name, s.mu, s.critical.real(),
                     s.critical.imag());
        for (const std::complex<double>& z : s.spectrum)
          spdlog::debug("  eigenvalue found {:.6e} {:+.6e}i", z.real(), z.imag());
        sweep << fmt::format("{:.10g},{:.10e},{:.10e}\n", s.mu, s.critical.real(), s.critical.imag());
      });
  SweepStart out;
  out.csv = sweep.str();
  out.found = br.found;
  out.message = br.message;
  out.guess = br.guess;
  out.info = {{"method", "arnoldi"}, {"value", br.guess.mu}, {"omega", br.guess.omega}};
  return out;
}

/// The transfer options of the case with the per-column progress: a frequency's flow solves (one
/// per structural mode) are reported one by one when they are long (fine grid: tens of minutes
/// each); within a minute, at debug level.
coupling::TransferOptions transfer_with_progress(const HopfCase& hc, Stopwatch& solve_clock) {
  coupling::TransferOptions transfer = hc.transfer;
  transfer.column_done = [&solve_clock](double omega, int done, int columns, int its) {
    const double t = solve_clock.seconds();
    spdlog::log(t >= 60.0 ? spdlog::level::info : spdlog::level::debug,
                "  flow solve {}/{} of H(i omega) at omega = {:.8g}: {} GMRES iterations ({:.1f} s; {})", done, columns,
                omega, its, t, time_left(t, done, columns));
    if (done == columns) solve_clock.reset();
  };
  return transfer;
}

/// The p-k options of the case with the refinement's progress: its direct evaluations (n flow
/// solves each) are the start's longest stretch.
coupling::PkOptions pk_with_progress(const HopfCase& hc, Stopwatch& refine_clock) {
  coupling::PkOptions pk = hc.pk;
  pk.refine_progress = [&refine_clock, evaluations = pk.refine_evaluations, tol = pk.refine_tol](int e, double omega,
                                                                                                 double mismatch) {
    const double t = refine_clock.seconds();
    spdlog::info(
        "p-k crossing refinement: direct evaluation {} (at most {}) of H(i omega) at omega = {:.8g}, frequency "
        "mismatch {:.2e} (tolerance {:.0e}); {:.1f} s, {} at most",
        e, evaluations, omega, mismatch, tol, t, time_left(t, e, evaluations));
  };
  return pk;
}

/// One row of sweep.csv and its progress line: the critical p-k eigenvalue and every branch's.
void pk_sweep_row(const char* name, const coupling::PkSweepPoint& pt, std::ostringstream& sweep) {
  if (pt.critical < 0) {
    spdlog::warn("sweep {} = {:.6g}: no branch converged ({})", name, pt.value,
                 pt.branches.empty() ? "" : pt.branches[0].message);
    return;
  }
  const auto l = pt.branches[static_cast<std::size_t>(pt.critical)].lambda;
  spdlog::info("sweep {} = {:.6g}: critical p-k eigenvalue {:.5e} {:+.5e}i (branch {})", name, pt.value, l.real(),
               l.imag(), pt.critical + 1);
  sweep << fmt::format("{:.10g},{:.10e},{:.10e}", pt.value, l.real(), l.imag());
  for (const auto& e : pt.branches)
    sweep << (e.converged ? fmt::format(",{:.10e},{:.10e}", e.lambda.real(), e.lambda.imag()) : ",,");
  sweep << "\n";
}

}  // namespace

SweepStart sweep_for_hopf(const HopfCase& hc, const coupling::AeroelasticDynamics& dyn, const std::vector<double>& w0,
                          const std::vector<double>& p, std::size_t k, const std::vector<double>& values,
                          coupling::TransferStore store) {
  const Eigen::VectorXd wn = dyn.system().model().natural_frequencies();
  if (!hc.pk_start) return arnoldi_sweep(hc, dyn, w0, p, k, values, wn);
  const char* name = hc.sweep_speed ? "U/U_ref" : "mu";
  SweepStart out;
  std::ostringstream sweep;
  sweep << (hc.sweep_speed ? "speed_ratio" : "mu") << ",re_lambda,im_lambda";
  out.branches = static_cast<int>(wn.size());
  for (Eigen::Index b = 0; b < wn.size(); ++b) sweep << fmt::format(",re_branch{0},im_branch{0}", b + 1);
  sweep << "\n";
  // The table spans the natural frequencies at every sweep value (they scale as 1 / r; a trace
  // point below the reference speed has r < 1).
  const double r_min = hc.sweep_speed ? std::min(hc.start, hc.end) : coupling::AeroelasticDynamics::speed_ratio(p);
  const double omega_max = hc.omega_max > 0.0 ? hc.omega_max : 1.5 * wn.maxCoeff() / r_min;
  Stopwatch table_clock, solve_clock, refine_clock;
  const coupling::AeroTransfer H(
      dyn.system(), w0.data(), 0.0, omega_max, transfer_with_progress(hc, solve_clock),
      [&](int j, double omega, int its) {
        const double t = table_clock.seconds();
        spdlog::info("aerodynamic transfer H(i omega) {}/{} at omega = {:.5g}: {} ({:.1f} s; {})", j + 1,
                     hc.transfer.points, omega,
                     its >= 0 ? fmt::format("{} GMRES iterations", its) : "from the checkpoint", t,
                     time_left(t, j + 1, hc.transfer.points));
      },
      std::move(store));
  const coupling::PkStart st = coupling::pk_hopf_start(
      dyn, H, w0, p, k, values, pk_with_progress(hc, refine_clock), [&](const coupling::PkSweepPoint& pt) {
        refine_clock.reset();  // the sweep is cheap (H interpolated): the refinement follows its last point
        solve_clock.reset();
        pk_sweep_row(name, pt, sweep);
      });
  out.csv = sweep.str();
  out.found = st.found;
  out.message = st.message;
  if (!st.found) return out;
  spdlog::info(
      "p-k crossing: branch {}, {} = {:.8g}, omega = {:.8g} (interpolated H: {:.8g}, {:.8g}; {} direct "
      "evaluations; {} flow solves, {} GMRES iterations, {:.1f} s)",
      st.branch + 1, name, st.guess.mu, st.guess.omega, st.interpolated_value, st.interpolated_omega,
      st.refine_evaluations, H.flow_solves(), H.gmres_iterations(), table_clock.seconds());
  out.info = {{"method", "pk"},
              {"branch", st.branch + 1},
              {"value", st.guess.mu},
              {"omega", st.guess.omega},
              {"interpolated_value", st.interpolated_value},
              {"interpolated_omega", st.interpolated_omega},
              {"direct_evaluations", st.refine_evaluations},
              {"transfer_points", hc.transfer.points},
              {"transfer_order", hc.transfer.order},
              {"transfer_omega_max", omega_max},
              {"flow_solves", H.flow_solves()},
              {"gmres_iterations", H.gmres_iterations()}};
  out.guess = st.guess;
  return out;
}

}  // namespace aerohopf::flutter
