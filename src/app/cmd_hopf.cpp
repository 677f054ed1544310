// `aerohopf hopf CASE --out DIR`: the flutter point of a case as a Hopf bifurcation, solved
// directly. The rigid steady flow is solved first; the parameter (the free-stream speed ratio at
// fixed density, or the density ratio at fixed speed) is swept to bracket the first crossing of
// the critical eigenvalue started from the structural frequencies; then KINSOL converges the
// reduced Hopf system. Writes hopf.json, sweep.csv, history.csv, mode.csv and the flutter mode
// for ParaView (mode.vtm, and one period of the motion in mode_anim.pvd).
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "progress.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "aerohopf/core/atomic_file.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/core/resources.hpp"
#include "aerohopf/coupling/aeroelastic_builders.hpp"
#include "aerohopf/coupling/aeroelastic_dynamics.hpp"
#include "aerohopf/coupling/flutter_start.hpp"
#include "aerohopf/flow/steady_solver.hpp"
#include "aerohopf/grid/grid_options.hpp"
#include "aerohopf/grid/vtk.hpp"
#include "aerohopf/stability/hopf_bracket.hpp"
#include "aerohopf/structure/structure_options.hpp"
#include "commands.hpp"
#include "hopf_case.hpp"
#include "plot.hpp"
#include "point_checkpoint.hpp"
#include "trace_checkpoint.hpp"

namespace aerohopf::app {


HopfCase read_hopf_case(const CaseFile& cf) {
  HopfCase h;
  const Section ae = cf.section("aeroelastic");
  h.pitch_plunge = ae.get_choice("model", "pitch_plunge", {"pitch_plunge", "wing"}) == "pitch_plunge";
  h.speed_m_s = ae.get_double("speed_m_s", 0.0, 0.0, 1e4);
  h.m_ref = ae.get_double("m_ref_kg_m2", 0.0, 0.0, 1e12);
  h.rho_kg_m3 = ae.get_double("rho_kg_m3", 0.0, 0.0, 1e3);
  h.fsi_b = ae.get_double("fsi_semichord_m", h.fsi_b, 1e-6, 1e3);
  h.fsi_omega_alpha = ae.get_double("fsi_omega_alpha_rad_s", h.fsi_omega_alpha, 1e-6, 1e6);
  h.wing_mass = ae.get_double("wing_mass_kg", h.wing_mass, 1e-9, 1e9);
  h.frustum_volume = ae.get_double("frustum_volume_m3", h.frustum_volume, 1e-12, 1e9);
  ae.finish();
  if (h.pitch_plunge) h.pp = structure::read_pitch_plunge(cf.section("pitch_plunge"));
  if (!h.pitch_plunge && !(h.speed_m_s > 0.0)) fail("{}: the wing model needs aeroelastic.speed_m_s", ae.where("model"));
  const Section hs = cf.section("hopf");
  const std::string par = hs.get_choice("parameter", h.pitch_plunge ? "speed" : "density", {"speed", "mu", "density"});
  h.sweep_speed = par == "speed";
  h.sweep_density = par == "density";
  if (h.sweep_density && h.pitch_plunge)
    fail("{}: hopf.parameter = \"density\" needs the wing model (the pitch-plunge case sweeps speed or mu)",
         hs.where("parameter"));
  h.mu = hs.get_double("mu", 0.0, 0.0, 1e6);
  h.start = hs.get_double("sweep_start", h.sweep_speed ? 1.0 : h.sweep_density ? 0.01 : 1e-3, 1e-12, 1e12);
  h.end = hs.get_double("sweep_end", h.sweep_speed ? 2.0 : h.sweep_density ? 0.2 : 1e-2, 1e-12, 1e12);
  h.points = hs.get_int("sweep_points", 9, 2, 100000);
  h.pk_start = hs.get_choice("start", "pk", {"pk", "arnoldi"}) == "pk";
  h.transfer.points = hs.get_int("transfer_points", h.transfer.points, 3, 200);
  h.omega_max = hs.get_double("transfer_omega_max", 0.0, 0.0, 1e6);
  h.preconditioner = hs.get_choice("preconditioner", "auto", {"auto", "exact", "approximate"});
  h.pk.refine_evaluations = hs.get_int("refine_evaluations", h.pk.refine_evaluations, 0, 20);
  h.transfer.order = hs.get_int("transfer_order", h.transfer.order, 1, 2);
  h.transfer.restart = hs.get_int("transfer_restart", h.transfer.restart, 5, 1000);
  h.transfer.rel_tol = hs.get_double("transfer_tolerance", h.transfer.rel_tol, 1e-13, 1e-3);
  h.transfer.table_rel_tol = hs.get_double("transfer_table_tolerance", h.transfer.table_rel_tol, 1e-13, 1e-2);
  h.transfer.threads = hs.get_int("transfer_threads", default_threads(), 1, 64);
  h.checkpoint_interval_s = hs.get_double("checkpoint_interval_s", h.checkpoint_interval_s, 0.0, 1e6);
  h.first_order_start = hs.get_bool("first_order_start", h.transfer.order == 1);
  if (h.transfer.order == 1 && !h.first_order_start)
    fail("{}: hopf.transfer_order = 1 finds the first-order system's Hopf point, so it needs first_order_start",
         hs.where("first_order_start"));
  h.dynamics.direct_limit = static_cast<std::size_t>(
      hs.get_int("direct_limit", static_cast<int>(h.dynamics.direct_limit), 0, 100000000));
  h.dynamics.float_newton_matrix =
      hs.get_choice("newton_products", "float_jacobian", {"float_jacobian", "dual"}) == "float_jacobian";
  h.krylov_dim = hs.get_int("krylov_dim", h.krylov_dim, 5, 1000);
  h.max_restarts = hs.get_int("krylov_restarts", h.max_restarts, 0, 100);
  h.float_basis = hs.get_choice("krylov_basis", "float", {"float", "double"}) == "float";
  h.transfer.float_basis = h.float_basis;
  h.transfer.stored_operator = h.dynamics.float_newton_matrix;  // "dual": the p-k table without it too
  h.dynamics.preconditioner_fill = hs.get_int("preconditioner_fill", h.dynamics.preconditioner_fill, 0, 3);
  h.transfer.preconditioner_fill = h.dynamics.preconditioner_fill;
  // The Hopf Newton steps' (and the transients') flow block, and the p-k table's: the multigrid
  // cycle by default for the table, and for the Newton steps from kAutoMinCells cells on
  // (docs/performance.md). preconditioner_fill > 0 asks for block ILU(k) instead.
  flow::MultigridSettings automatic = flow::MultigridSettings::shifted();
  automatic.min_cells = flow::MultigridSettings::kAutoMinCells;
  h.dynamics.multigrid = flow::read_multigrid_settings(hs, "flow_preconditioner", automatic);
  h.transfer.multigrid = flow::read_multigrid_settings(hs, "transfer_preconditioner", h.transfer.multigrid);
  if (const int fill = h.dynamics.preconditioner_fill; fill > 0) {  // the multigrid smooths without fill
    if (h.dynamics.multigrid.on && h.dynamics.multigrid.min_cells == 0)
      fail("{}: preconditioner_fill = {} needs flow_preconditioner = \"ilu\" or \"auto\"", hs.where("preconditioner_fill"),
           fill);
    if (h.transfer.multigrid.on)
      fail("{}: preconditioner_fill = {} needs transfer_preconditioner = \"ilu\"", hs.where("preconditioner_fill"), fill);
    h.dynamics.multigrid.on = false;
  }
  h.eig.krylov_dim = hs.get_int("eigen_krylov_dim", 30, 4, 500);
  h.eig.n_wanted = hs.get_int("eigen_wanted", 4, 1, 50);
  h.tol = hs.get_double("tolerance", 1e-10, 1e-14, 1e-2);
  h.newton_forcing = hs.get_double("newton_forcing", h.newton_forcing, 0.0, 0.5);
  const std::string form = hs.get_choice("form", "auto", {"auto", "reduced", "full"});
  // At incidence the wing carries lift, so the rigid steady flow is no equilibrium of the coupled
  // system: the structure deflects by an amount that grows with mu.
  h.full_form = form == "full" || (form == "auto" && cf.section("flow").get_double("alpha_deg", 0.0) != 0.0);
  hs.finish();
  return h;
}

/// The sweep values: linear in the speed ratio, geometric in mu.
std::vector<double> sweep_values(const HopfCase& h) {
  std::vector<double> v;
  for (int i = 0; i < h.points; ++i) {
    const double t = static_cast<double>(i) / (h.points - 1);
    v.push_back(h.sweep_speed ? h.start + t * (h.end - h.start) : h.start * std::pow(h.end / h.start, t));
  }
  return v;
}

/// The flutter mode for ParaView: Re and Im of the flow part of P as cell fields (conserved
/// variables, per unit structural amplitude), and one period of the motion as a time series
/// (mode_anim.pvd) of the grid deformed by Re(P_s e^{i phase}), scaled so that the largest surface
/// displacement is 5 % of the reference length, with the flow perturbation in phase.
void write_flutter_mode(const std::string& out, const coupling::AeroelasticSystem& sys, const stability::HopfResult& h) {
  const auto& g = sys.flow().grid();
  const auto& num = sys.flow().numbering();
  const int n = sys.n_modes();
  const std::size_t nf = sys.n_flow();
  const auto field = [&](const std::vector<double>& P, const char* name) {
    grid::VtkArray a{name, flow::kNumVars, {}};
    for (std::size_t b = 0; b < g.blocks.size(); ++b) {
      const std::size_t off = flow::kNumVars * num.offset[b];
      a.values.emplace_back(P.begin() + static_cast<std::ptrdiff_t>(off),
                            P.begin() + static_cast<std::ptrdiff_t>(off + flow::kNumVars * g.blocks[b].cell_count()));
    }
    return a;
  };
  grid::write_vtk(out, "mode", g, {field(h.P1, "P_re"), field(h.P2, "P_im")});
  // Scale: the largest surface displacement of Re/Im combinations about 5 % of L.
  double surf = 0.0;
  for (int m = 0; m < n; ++m)
    surf += std::abs(std::complex<double>(h.P1[nf + m], h.P2[nf + m])) * sys.motion().max_surface_displacement(m);
  const double scale = surf > 0.0 ? 0.05 / surf : 0.0;
  constexpr int kFrames = 12;
  std::ostringstream pvd;
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (int f = 0; f < kFrames; ++f) {
    const double phase = 2.0 * 3.14159265358979323846 * f / kFrames;
    const double c = std::cos(phase), s_ = std::sin(phase);
    std::vector<double> q(static_cast<std::size_t>(n));
    for (int m = 0; m < n; ++m) q[m] = scale * (c * h.P1[nf + m] - s_ * h.P2[nf + m]);
    coupling::BlockPoints x;
    sys.motion().positions(q.data(), x);
    grid::MultiBlockGrid moved = g;
    for (std::size_t b = 0; b < moved.blocks.size(); ++b) moved.blocks[b].points() = x[b];
    std::vector<double> dw(nf);
    for (std::size_t i = 0; i < nf; ++i) dw[i] = scale * (c * h.P1[i] - s_ * h.P2[i]);
    const std::string base = fmt::format("mode_anim_{:02d}", f);
    grid::write_vtk(out, base, moved, {field(dw, "dw")});
    pvd << fmt::format("<DataSet timestep=\"{}\" file=\"{}.vtm\"/>\n", f, base);
  }
  pvd << "</Collection>\n</VTKFile>\n";
  write_text_atomically(out + "/mode_anim.pvd", pvd.str());
}

namespace {

/// sweep.png: Re lambda and Im lambda of every p-k branch against the swept parameter.
void plot_sweep(const std::string& out, const std::string& xlabel, bool log_x, int branches) {
  std::string re, im;
  for (int b = 0; b < branches; ++b) {
    re += fmt::format("{}'sweep.csv' using 1:{} with linespoints title 'branch {}'", b ? ", " : "", 4 + 2 * b, b + 1);
    im += fmt::format("{}'sweep.csv' using 1:{} with linespoints title 'branch {}'", b ? ", " : "", 5 + 2 * b, b + 1);
  }
  run_gnuplot(out, "sweep",
              fmt::format("set datafile separator ','\nset key autotitle columnhead\n{3}set multiplot layout 2,1\n"
                          "set grid\nset xlabel '{0}'\nset ylabel 'Re lambda (damping)'\nplot {1}, 0 with lines lt -1 "
                          "notitle\nset ylabel 'Im lambda (frequency, U/L)'\nplot {2}\nunset multiplot\n",
                          xlabel, re, im, log_x ? "set logscale x\n" : ""));
}

}  // namespace

/// The Hopf guess from the parameter sweep, by the structure-reduced p-k start (default) or by
/// shift-invert Arnoldi on the whole system at every sweep value; writes sweep.csv.
stability::HopfGuess bracket(const HopfCase& hc, const coupling::AeroelasticDynamics& dyn,
                             const std::vector<double>& w0, const std::vector<double>& p, std::size_t k,
                             const std::vector<double>& values, const std::string& out, nlohmann::json& info,
                             coupling::TransferStore store) {
  const char* name = hc.sweep_speed ? "U/U_ref" : "mu";
  const Eigen::VectorXd wn = dyn.system().model().natural_frequencies();
  std::ostringstream sweep;
  sweep << (hc.sweep_speed ? "speed_ratio" : "mu") << ",re_lambda,im_lambda";
  if (!hc.pk_start) {
    sweep << "\n";
    std::vector<double> shifts(wn.data(), wn.data() + wn.size());
    const stability::HopfBracket br =
        stability::bracket_hopf(dyn, w0, p, k, values, shifts, hc.eig, [&](const stability::SweepPoint& s) {
          spdlog::info("sweep {} = {:.6g}: critical eigenvalue {:.5e} {:+.5e}i", name, s.mu, s.critical.real(),
                       s.critical.imag());
          for (const std::complex<double>& z : s.spectrum)
            spdlog::debug("  eigenvalue found {:.6e} {:+.6e}i", z.real(), z.imag());
          sweep << fmt::format("{:.10g},{:.10e},{:.10e}\n", s.mu, s.critical.real(), s.critical.imag());
        });
    write_text_atomically(out + "/sweep.csv", sweep.str());
    if (!br.found) fail("no Hopf point bracketed: {}", br.message);
    info = {{"method", "arnoldi"}, {"value", br.guess.mu}, {"omega", br.guess.omega}};
    return br.guess;
  }
  for (Eigen::Index b = 0; b < wn.size(); ++b) sweep << fmt::format(",re_branch{0},im_branch{0}", b + 1);
  sweep << "\n";
  // The table spans the natural frequencies at every sweep value (they scale as 1 / r; a trace
  // point below the reference speed has r < 1).
  const double r_min = hc.sweep_speed ? std::min(hc.start, hc.end) : coupling::AeroelasticDynamics::speed_ratio(p);
  const double omega_max = hc.omega_max > 0.0 ? hc.omega_max : 1.5 * wn.maxCoeff() / r_min;
  Stopwatch table_clock, solve_clock;
  coupling::TransferOptions transfer = hc.transfer;
  // A frequency's flow solves (one per structural mode) are reported one by one when they are
  // long (fine grid: tens of minutes each); within a minute, at debug level.
  transfer.column_done = [&](double omega, int done, int columns, int its) {
    const double t = solve_clock.seconds();
    spdlog::log(t >= 60.0 ? spdlog::level::info : spdlog::level::debug,
                "  flow solve {}/{} of H(i omega) at omega = {:.8g}: {} GMRES iterations ({:.1f} s; {})", done, columns,
                omega, its, t, time_left(t, done, columns));
    if (done == columns) solve_clock.reset();
  };
  const coupling::AeroTransfer H(dyn.system(), w0.data(), 0.0, omega_max, transfer,
                                 [&](int j, double omega, int its) {
                                   const double t = table_clock.seconds();
                                   spdlog::info("aerodynamic transfer H(i omega) {}/{} at omega = {:.5g}: {} ({:.1f} s; {})",
                                                j + 1, hc.transfer.points, omega,
                                                its >= 0 ? fmt::format("{} GMRES iterations", its) : "from the checkpoint",
                                                t, time_left(t, j + 1, hc.transfer.points));
                                 },
                                 std::move(store));
  // The refinement's direct evaluations (n flow solves each) are the start's longest stretch.
  coupling::PkOptions pk = hc.pk;
  Stopwatch refine_clock;
  pk.refine_progress = [&](int e, double omega, double mismatch) {
    const double t = refine_clock.seconds();
    spdlog::info("p-k crossing refinement: direct evaluation {} (at most {}) of H(i omega) at omega = {:.8g}, frequency "
                 "mismatch {:.2e} (tolerance {:.0e}); {:.1f} s, {} at most",
                 e, pk.refine_evaluations, omega, mismatch, pk.refine_tol, t, time_left(t, e, pk.refine_evaluations));
  };
  const coupling::PkStart st =
      coupling::pk_hopf_start(dyn, H, w0, p, k, values, pk, [&](const coupling::PkSweepPoint& pt) {
        refine_clock.reset();  // the sweep is cheap (H interpolated): the refinement follows its last point
        solve_clock.reset();
        if (pt.critical < 0) {
          spdlog::warn("sweep {} = {:.6g}: no branch converged ({})", name, pt.value,
                       pt.branches.empty() ? "" : pt.branches[0].message);
          return;
        }
        const auto l = pt.branches[static_cast<std::size_t>(pt.critical)].lambda;
        spdlog::info("sweep {} = {:.6g}: critical p-k eigenvalue {:.5e} {:+.5e}i (branch {})", name, pt.value,
                     l.real(), l.imag(), pt.critical + 1);
        sweep << fmt::format("{:.10g},{:.10e},{:.10e}", pt.value, l.real(), l.imag());
        for (const auto& e : pt.branches)
          sweep << (e.converged ? fmt::format(",{:.10e},{:.10e}", e.lambda.real(), e.lambda.imag()) : ",,");
        sweep << "\n";
      });
  write_text_atomically(out + "/sweep.csv", sweep.str());
  plot_sweep(out, hc.sweep_speed ? "U / U_ref" : "mu", !hc.sweep_speed, static_cast<int>(wn.size()));
  if (!st.found) fail("no Hopf point bracketed: {}", st.message);
  spdlog::info("p-k crossing: branch {}, {} = {:.8g}, omega = {:.8g} (interpolated H: {:.8g}, {:.8g}; {} direct "
               "evaluations; {} flow solves, {} GMRES iterations, {:.1f} s)",
               st.branch + 1, name, st.guess.mu, st.guess.omega, st.interpolated_value, st.interpolated_omega,
               st.refine_evaluations, H.flow_solves(), H.gmres_iterations(), table_clock.seconds());
  info = {{"method", "pk"},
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
  return st.guess;
}

const std::vector<std::string>& hopf_results() {
  static const std::vector<std::string> files{"hopf.json", "sweep.csv", "sweep.gp", "sweep.png",     "history.csv",
                                              "mode.csv",  "mode.vtm",  "mode",     "mode_anim.pvd", "mode_anim_*"};
  return files;
}

HopfModel load_hopf_model(const CaseFile& cf, const grid::GridOptions& gopts, const flow::FlowOptions& fopts,
                          const HopfCase& hc) {
  HopfModel m;
  m.hc = hc;
  m.fopts = fopts;
  if (hc.pitch_plunge) {
    AEROHOPF_CHECK(gopts.source == grid::GridSource::Aerofoil, "the pitch-plunge model needs grid.type = \"aerofoil\"");
    m.span_width = gopts.aerofoil.span_width;
  } else {
    AEROHOPF_CHECK(gopts.source == grid::GridSource::Agard445, "the wing model needs grid.type = \"agard445\"");
    const structure::StructureOptions so = structure::read_structure_options(cf.section("structure"));
    const structure::ModeSet modes = structure::make_mode_set(so);
    std::vector<double> zeta = so.damping_ratios;
    zeta.resize(static_cast<std::size_t>(modes.num_modes()), 0.0);
    const double L = gopts.agard.root_chord_m;
    m.modal = structure::modal_structure(modes, zeta, hc.m_ref > 0.0 ? hc.m_ref : modes.generalized_masses[0], L,
                                         hc.speed_m_s);
    m.y_tip = gopts.agard.semispan_m / L;
  }
  m.grid = grid::build_grid(gopts);
  m.mu_fixed = hc.mu;
  if (m.mu_fixed <= 0.0)
    m.mu_fixed = hc.pitch_plunge ? structure::pitch_plunge_mu(hc.pp)
                                 : structure::density_ratio(hc.rho_kg_m3, m.modal.length_m, m.modal.m_ref);
  if (hc.sweep_speed && !(m.mu_fixed > 0.0)) fail("sweeping the speed needs hopf.mu or aeroelastic.rho_kg_m3");
  return m;
}

std::vector<double> sweep_parameter_values(const HopfModel& m) {
  std::vector<double> values = sweep_values(m.hc);
  if (m.hc.sweep_density)
    for (double& v : values) v = structure::density_ratio(v, m.modal.length_m, m.modal.m_ref);
  return values;
}

std::unique_ptr<coupling::AeroelasticSystem> HopfModel::system(double mach) const {
  flow::FlowOptions fo = fopts;
  fo.mach = mach;
  if (hc.pitch_plunge)
    return std::make_unique<coupling::AeroelasticSystem>(coupling::make_pitch_plunge_system(grid, fo, hc.pp, span_width));
  return std::make_unique<coupling::AeroelasticSystem>(coupling::make_wing_system(grid, fo, modal, y_tip));
}

std::vector<double> steady_equilibrium(const coupling::AeroelasticSystem& sys, std::vector<double>& wf,
                                       const flow::SteadyOptions& sopts, flow::SteadyResult* result,
                                       const SteadyHooks& hooks) {
  flow::EulerSystem flow = sys.flow();
  if (wf.size() != flow.size()) {
    wf.assign(flow.size(), 0.0);
    flow.set_free_stream(wf.data());
  }
  Stopwatch clock;
  // Every step at debug level; at info level at most one line every 10 s, so that long solves
  // (a fine grid, a cold start) show their progress and a trace's short warm solves stay quiet.
  double residual0 = hooks.residual0, last_info = 0.0;
  const flow::SteadyResult st = flow::solve_steady(flow, wf, sopts, [&](const flow::SteadyStep& s) {
    residual0 = std::max(residual0, s.residual);
    if (hooks.on_step) hooks.on_step(s, wf);
    const auto level = s.wall_s - last_info >= 10.0 ? spdlog::level::info : spdlog::level::debug;
    if (level == spdlog::level::info) last_info = s.wall_s;
    spdlog::log(level, "steady flow at M = {:.6g}, step {}: order {}, residual {:.3e}, CFL {:.3g}, {} GMRES; {}",
                flow.options().mach, s.step, s.order, s.residual, s.cfl, s.linear_iterations,
                steady_progress(s, residual0, sopts.drop_orders));
  });
  if (!st.converged) fail("the steady flow at M = {:.6g} did not converge: {}", flow.options().mach, st.message);
  spdlog::info("steady flow at M = {:.6g}: {:.1f} orders in {} steps ({:.1f} s)", flow.options().mach, st.drop_orders, st.steps,
               clock.seconds());
  if (result) *result = st;
  return sys.rest_state(&wf);
}

stability::HopfOptions point_options(const HopfCase& hc, stability::HopfOptions ho) {
  // From the p-k start the Newton iteration is in its quadratic regime from the first step: a
  // constant 1e-4 reaches the tolerance in one or two steps, where the Eisenstat-Walker term's
  // loose first step (eta near 1/2) only halves the residual, and on AGARD medium stalls below
  // step_tol and costs a second preconditioner setup. (Not for the continuation's correctors,
  // whose predicted points are farther off: the Isogai fold trace then fails.)
  if (hc.newton_forcing > 0.0) {
    ho.newton.forcing = stability::NewtonOptions::Forcing::Constant;
    ho.newton.eta = hc.newton_forcing;
  }
  return ho;
}

stability::HopfOptions hopf_options(const HopfCase& hc, const coupling::AeroelasticDynamics& dyn,
                                    const std::vector<double>& w0, const std::vector<double>& p, std::size_t k) {
  stability::HopfOptions ho;
  ho.k_mu = k;
  ho.newton.ftol = ho.newton.step_tol = hc.tol;
  ho.newton.krylov_dim = hc.krylov_dim;
  ho.newton.max_restarts = hc.max_restarts;
  if (hc.float_basis) ho.newton.krylov = stability::NewtonOptions::Krylov::FloatGmres;
  // The reduced form holds w0 fixed; allow the residual the steady solve actually reached.
  std::vector<double> r0(dyn.size());
  dyn.rhs(w0.data(), p, r0.data());
  double worst = 0.0;
  for (double v : r0) worst = std::max(worst, std::abs(v));
  ho.equilibrium_tol = std::max(ho.equilibrium_tol, 2.0 * worst);
  // One line per Newton step: the residual against the tolerance, and the steps still needed
  // estimated from the last contraction (linear; Newton's quadratic convergence needs fewer),
  // and no estimate at all while the residual falls by less than half a step.
  auto clock = std::make_shared<Stopwatch>();
  auto previous = std::make_shared<double>(0.0);
  ho.progress = [clock, previous, tol = hc.tol](long step, double residual, long gmres) {
    if (step == 0) clock->reset();
    std::string left;
    if (step > 0 && residual < 0.5 * *previous && residual > tol) {
      const double steps = std::ceil(std::log(tol / residual) / std::log(residual / *previous));
      left = fmt::format("; about {:.0f} more step{}, {}", steps, steps == 1.0 ? "" : "s",
                         time_left(clock->seconds(), static_cast<double>(step), static_cast<double>(step) + steps));
    }
    spdlog::info("Hopf Newton step {}: residual {:.3e} (tolerance {:.1e}), {} GMRES iterations in the last step, {:.1f} s{}",
                 step, residual, tol, gmres, clock->seconds(), left);
    *previous = residual;
  };
  // auto: the exact (sparse LU) preconditioner on small systems only; its fill grows fast in 3D.
  const bool exact = hc.preconditioner == "exact" || (hc.preconditioner == "auto" && dyn.size() <= 5000);
  // The exact level of the Hopf preconditioner needs the sparse LU (stability::HopfOptions::retry_level).
  const bool direct = dyn.size() <= hc.dynamics.direct_limit;
  if (exact && !direct)
    fail("hopf.preconditioner = \"exact\" needs the sparse LU of A - i omega I, but the system has {} unknowns, more "
         "than hopf.direct_limit = {}: raise the limit (memory!) or use \"approximate\"",
         dyn.size(), hc.dynamics.direct_limit);
  ho.preconditioner_level = exact ? stability::JacobianLevel::Exact : stability::JacobianLevel::Approximate;
  ho.retry_level = direct ? stability::JacobianLevel::Exact : stability::JacobianLevel::Approximate;
  if (hc.full_form) ho.form = stability::HopfForm::Full;
  return ho;
}

nlohmann::json flutter_quantities(const HopfModel& m, double mach, double mu, double r, double omega) {
  constexpr double pi = 3.14159265358979323846;
  nlohmann::json j;
  j["mach"] = mach;
  j["mu"] = mu;
  j["speed_ratio"] = r;
  j["omega"] = omega;
  const HopfCase& hc = m.hc;
  if (hc.pitch_plunge) {
    const double u_star = hc.pp.u_star * r, mass_ratio = 1.0 / (pi * mu);
    j["u_star"] = u_star;
    j["mass_ratio"] = mass_ratio;
    j["fsi"] = u_star / std::sqrt(mass_ratio);  // the speed index V* = U / (b omega_alpha sqrt(mass ratio))
    j["freq_ratio"] = omega * u_star / 2.0;    // omega / omega_alpha (omega in c / U)
    j["k"] = omega / 2.0;                      // reduced frequency on the semichord
    return j;
  }
  const double U = hc.speed_m_s * r, rho = structure::density_from_ratio(mu, m.modal.length_m, m.modal.m_ref);
  const double omega_rad_s = omega * U / m.modal.length_m;
  const double mass_ratio = hc.wing_mass / (rho * hc.frustum_volume);
  j["U_inf"] = U;
  j["rho_inf"] = rho;
  j["omega_rad_s"] = omega_rad_s;
  j["freq_hz"] = omega_rad_s / (2.0 * pi);
  j["mass_ratio"] = mass_ratio;
  j["fsi"] = U / (hc.fsi_b * hc.fsi_omega_alpha * std::sqrt(mass_ratio));
  j["freq_ratio"] = omega_rad_s / hc.fsi_omega_alpha;
  j["k"] = omega_rad_s * hc.fsi_b / U;  // reduced frequency on the root semichord
  return j;
}

std::vector<double> static_equilibrium(const coupling::AeroelasticDynamics& dyn, std::vector<double> w,
                                       const std::vector<double>& p, std::size_t k,
                                       const flow::SteadyOptions& sopts) {
  const char* name = k == 1 ? "U/U_ref" : "mu";
  // Block Gauss-Seidel: q from the structural rows at the current flow (chord Newton, below),
  // then the flow's own steady solver on the grid at q, until q settles.
  const coupling::AeroelasticSystem& sys = dyn.system();
  const std::size_t nf = sys.n_flow();
  const int n = sys.n_modes();
  Stopwatch clock;
  std::vector<double> f(w.size()), fp(w.size()), fm(w.size());
  flow::SteadyOptions warm = sopts;
  warm.cfl_start = std::max(sopts.cfl_start, 1000.0);
  warm.drop_orders = std::min(sopts.drop_orders, 6.0);
  double change = 0.0;
  // The structural rows' Jacobian in q at fixed flow, by central differences once (the chord
  // method: the rows are nearly linear in q), and Aitken's relaxation of the sweeps (Irons-Tuck,
  // as in partitioned FSI): plain sweeps contract by only ~0.5 each on AGARD at flutter density.
  Eigen::PartialPivLU<Eigen::MatrixXd> J;
  Eigen::VectorXd r_prev;
  double omega_relax = 1.0;
  for (int sweep = 1; sweep <= 30; ++sweep) {
    const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(w.data() + nf, n);
    if (sweep == 1) {
      Eigen::MatrixXd Jq(n, n);
      for (int c = 0; c < n; ++c) {
        const double h = 1e-6 * std::max(1.0, std::abs(w[nf + c]));
        std::vector<double> wp = w, wm = w;
        wp[nf + c] += h;
        wm[nf + c] -= h;
        dyn.rhs(wp.data(), p, fp.data());
        dyn.rhs(wm.data(), p, fm.data());
        for (int r = 0; r < n; ++r) Jq(r, c) = (fp[nf + n + r] - fm[nf + n + r]) / (2.0 * h);
      }
      J.compute(Jq);
    }
    for (int it = 0; it < 5; ++it) {  // the structure's static balance at this flow
      dyn.rhs(w.data(), p, f.data());
      const Eigen::VectorXd dq = J.solve(-Eigen::Map<const Eigen::VectorXd>(f.data() + nf + n, n));
      for (int c = 0; c < n; ++c) w[nf + c] += dq[c];
      if (dq.lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + Eigen::Map<const Eigen::VectorXd>(w.data() + nf, n).lpNorm<Eigen::Infinity>()))
        break;
    }
    const Eigen::VectorXd r = Eigen::Map<const Eigen::VectorXd>(w.data() + nf, n) - q0;
    if (sweep > 1) {
      const Eigen::VectorXd dr = r - r_prev;
      if (dr.squaredNorm() > 0.0) omega_relax = std::clamp(-omega_relax * r_prev.dot(dr) / dr.squaredNorm(), 0.05, 2.0);
    }
    r_prev = r;
    const Eigen::VectorXd q = q0 + omega_relax * r;
    for (int c = 0; c < n; ++c) w[nf + c] = q[c];
    change = r.lpNorm<Eigen::Infinity>();
    const double size = q.lpNorm<Eigen::Infinity>();
    sys.set_structure_state(w.data() + nf);
    flow::EulerSystem flow = sys.flow();  // the grid at q
    std::vector<double> wf(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(nf));
    const flow::SteadyResult st = flow::solve_steady(flow, wf, warm, {});
    if (!st.converged)
      fail("the static aeroelastic equilibrium at {} = {:.8g}: the flow on the deflected wing (sweep {}) did not converge: {}",
           name, p[k], sweep, st.message);
    std::copy(wf.begin(), wf.end(), w.begin());
    spdlog::debug("static equilibrium sweep {}: max |dq| {:.2e} of max |q| {:.2e}, relaxation {:.3f}", sweep, change,
                  size, omega_relax);
    if (change <= 1e-6 * size + 1e-12) {  // the full Hopf Newton refines it
      spdlog::info("static aeroelastic equilibrium at {} = {:.8g}: q = ({:.6g}) in {} sweeps ({:.1f} s)", name, p[k],
                   fmt::join(w.begin() + static_cast<std::ptrdiff_t>(nf), w.begin() + static_cast<std::ptrdiff_t>(nf) + n, ", "),
                   sweep, clock.seconds());
      return w;
    }
  }
  fail("the static aeroelastic equilibrium at {} = {:.8g} did not settle in 30 sweeps (last change of q {:.2e}): the "
       "coupling may be near static divergence",
       name, p[k], change);
}

stability::HopfResult solve_flutter_point(const HopfCase& hc, const coupling::AeroelasticDynamics& dyn,
                                          const std::vector<double>& p, const stability::HopfGuess& guess,
                                          const stability::HopfOptions& ho, const flow::SteadyOptions& sopts,
                                          nlohmann::json& first_order) {
  if (ho.form == stability::HopfForm::Full) {
    // The eigen start is linearised about the rigid flow; the full solve starts from the static
    // aeroelastic equilibrium at the start's parameter, so that its first residual is the
    // eigenvector's mismatch only. (AGARD tiny at 1 deg from the rigid flow: 14 Newton steps, the
    // first Krylov solve failing, through residuals up to 3.)
    std::vector<double> ps = p;
    ps[ho.k_mu] = guess.mu;
    stability::HopfGuess g = guess;
    g.w = static_equilibrium(dyn, guess.w, ps, ho.k_mu, sopts);
    return stability::solve_hopf(dyn, p, g, ho);
  }
  if (!hc.first_order_start) return stability::solve_hopf(dyn, p, guess, ho);
  coupling::ShiftedSolveOptions fo = hc.dynamics;
  fo.product = coupling::CoupledProduct::FirstOrder;
  const coupling::AeroelasticDynamics dyn1(dyn.system(), fo);
  const stability::HopfResult h1 = stability::solve_hopf(dyn1, p, guess, ho);
  if (!h1.converged) fail("the first-order Hopf solve (hopf.first_order_start) did not converge: {}", h1.message);
  const char* name = hc.sweep_speed ? "U/U_ref" : "mu";
  spdlog::info("first-order Hopf point: {} = {:.8g}, omega = {:.8g} ({} Newton steps); switching to second order",
               name, h1.mu, h1.omega, h1.newton_steps);
  first_order = {{"value", h1.mu}, {"omega", h1.omega}, {"newton_steps", h1.newton_steps},
                 {"linear_iterations", h1.linear_iterations}};
  stability::HopfGuess start = guess;
  start.P1 = h1.P1;
  start.P2 = h1.P2;
  start.mu = h1.mu;
  start.omega = h1.omega;
  return stability::solve_hopf(dyn, p, start, ho);
}

namespace {

struct HopfArgs {
  CaseArgs c;
  bool resume = false;
};

/// Prepares `out` for a flutter point and returns its checkpoint: with --resume, what
/// DIR/checkpoint holds (nothing, with a warning, if there is none); without, a new one (an
/// earlier run's is removed, with a warning).
PointCheckpoint start_point(const std::string& out, bool resume, const nlohmann::json& identity, std::size_t n_flow) {
  const bool have = std::filesystem::exists(out + "/checkpoint/point.json");
  if (resume && !have)
    spdlog::warn("hopf --resume: {} holds no checkpoint (checkpoint/point.json); starting from the beginning", out);
  else if (!resume && have)
    spdlog::warn("hopf: {} holds the checkpoint of an earlier run; it is removed (use --resume to continue from it)", out);
  PointCheckpoint ck(out, identity, resume, n_flow);  // read (and checked) before anything is removed
  // A start taken from the checkpoint keeps the sweep files its run wrote.
  std::vector<std::string> earlier;
  for (const std::string& f : hopf_results())
    if (!ck.has_start() || f.rfind("sweep", 0) != 0) earlier.push_back(f);
  // Its own files only: a trace's checkpoint in the same folder (checkpoint/trace.json) stays.
  if (!resume)
    for (const char* f : {"checkpoint/point.json", "checkpoint/steady.bin", "checkpoint/start.bin"}) earlier.emplace_back(f);
  start_results(out, earlier);
  return ck;
}

void run_hopf(const HopfArgs& args) {
  const CaseArgs& a = args.c;
  Stopwatch clock;
  const CaseFile cf = load_case(a);
  const grid::GridOptions gopts = grid::read_grid_options(cf.section("grid"));
  const flow::FlowOptions fopts = flow::read_flow_options(cf.section("flow"));
  const flow::SteadyOptions sopts = flow::read_steady_options(cf.section("steady"));
  const HopfCase hc = read_hopf_case(cf);
  const std::string out = output_dir(a);
  check_grid_memory(gopts, "aerohopf hopf", kHopfBytesPerPoint);
  const HopfModel model = load_hopf_model(cf, gopts, fopts, hc);
  const std::unique_ptr<coupling::AeroelasticSystem> sys = model.system(fopts.mach);
  const structure::StructureOptions so = structure::read_structure_options(cf.section("structure"));
  PointCheckpoint ck = start_point(
      out, args.resume,
      problem_identity(cf, model.grid,
                       !hc.pitch_plunge && so.model == structure::StructureModel::mode_file ? so.mode_file : ""),
      sys->n_flow());
  spdlog::info("hopf: {} model, M = {}, {} flow cells, {} structural dofs; sweeping {} from {} to {}",
               hc.pitch_plunge ? "pitch-plunge" : "wing", fopts.mach, sys->flow().n_cells(), sys->n_modes(),
               hc.sweep_speed ? "the speed ratio" : "mu", hc.start, hc.end);

  memory_probe("model built");
  // The rigid steady flow (symmetric case: it is the equilibrium for every mu and speed).
  double resumed_s = 0.0;  // the earlier runs' share of the steady solve (0: none)
  std::vector<double> w0 = checkpointed_steady(*sys, sopts, ck, hc.checkpoint_interval_s, resumed_s);
  const double steady_s = clock.seconds() + resumed_s;

  const coupling::AeroelasticDynamics dyn(*sys, hc.dynamics);
  const double mu_fixed = model.mu_fixed;
  const std::size_t k = hc.sweep_speed ? 1 : 0;
  std::vector<double> p{mu_fixed, 1.0};
  const std::vector<double> values = sweep_parameter_values(model);
  nlohmann::json start_info;
  memory_probe("steady state done");
  const double steady_peak = phase_peak_rss_mb();
  const bool phases = reset_phase_peak();
  stability::HopfGuess guess;
  const bool start_resumed = ck.has_start();
  if (start_resumed) {
    guess = ck.take_start(std::move(w0), start_info);
    spdlog::info("eigen start: from the checkpoint ({} = {:.8g}, omega = {:.8g})", hc.sweep_speed ? "U/U_ref" : "mu",
                 guess.mu, guess.omega);
  } else {
    guess = bracket(hc, dyn, w0, p, k, values, out, start_info, ck.transfer_store());
    std::vector<double>().swap(w0);  // guess.w holds a copy (1 MB on AGARD coarse)
    ck.save_start(guess, start_info);
  }
  const double sweep_s = clock.seconds() + resumed_s - steady_s;
  memory_probe("eigen start done");
  const double start_peak = phase_peak_rss_mb();
  reset_phase_peak();
  memory_probe("Hopf stage start");

  const stability::HopfOptions ho = point_options(hc, hopf_options(hc, dyn, guess.w, p, k));
  Stopwatch hopf_clock;
  nlohmann::json first_order;
  const stability::HopfResult h = solve_flutter_point(hc, dyn, p, guess, ho, sopts, first_order);
  const double hopf_s = hopf_clock.seconds();
  const double hopf_peak = phase_peak_rss_mb();
  std::ostringstream hist;
  hist << "newton_step,residual,linear_iterations\n";
  for (std::size_t i = 0; i < h.residual_history.size(); ++i)
    hist << fmt::format("{},{:.6e},{}\n", i, h.residual_history[i],
                        i > 0 && i - 1 < h.linear_iterations.size() ? h.linear_iterations[i - 1] : 0);
  write_text_atomically(out + "/history.csv", hist.str());
  if (!h.converged) fail("the Hopf solve did not converge: {}", h.message);
  if (!h.earlier_attempts.empty()) spdlog::warn("Hopf solve converged on attempt {}; before: {}", h.attempts, h.earlier_attempts);

  // The flutter mode's structural part: amplitude and phase of each coordinate.
  std::ostringstream mode;
  mode << "dof,re,im,amplitude,phase_deg\n";
  for (int i = 0; i < sys->n_modes(); ++i) {
    const std::size_t at = sys->n_flow() + static_cast<std::size_t>(i);
    const std::complex<double> z(h.P1[at], h.P2[at]);
    mode << fmt::format("{},{:.8e},{:.8e},{:.8e},{:.4f}\n", i + 1, z.real(), z.imag(), std::abs(z),
                        std::arg(z) * 180.0 / 3.14159265358979323846);
  }
  write_text_atomically(out + "/mode.csv", mode.str());
  write_flutter_mode(out, *sys, h);

  const double mu = hc.sweep_speed ? mu_fixed : h.mu, r = hc.sweep_speed ? h.mu : 1.0;
  nlohmann::json j = flutter_quantities(model, fopts.mach, mu, r, h.omega);
  j["form"] = hc.full_form ? "full" : "reduced";
  if (hc.full_form) {  // the static aeroelastic equilibrium the flutter mode oscillates about
    std::vector<double> q(h.w.begin() + static_cast<std::ptrdiff_t>(sys->n_flow()),
                          h.w.begin() + static_cast<std::ptrdiff_t>(sys->n_flow() + sys->n_modes()));
    j["static_q"] = q;
    double largest = 0.0;  // the largest displacement of the deflected grid, root chords
    const auto& mo = sys->motion();
    for (std::size_t b = 0; b < mo.reference().blocks.size(); ++b)
      for (std::size_t pt = 0; pt < mo.mode_field(0)[b].size(); ++pt) {
        coupling::Vec3 d = coupling::Vec3::Zero();
        for (int m = 0; m < sys->n_modes(); ++m) d += q[static_cast<std::size_t>(m)] * mo.mode_field(m)[b][pt];
        largest = std::max(largest, d.norm());
      }
    j["static_max_displacement"] = largest;
    spdlog::info("static deflection at the Hopf point: largest displacement {:.4g} root chords", largest);
  }
  j["converged"] = h.converged;
  j["newton_steps"] = h.newton_steps;
  j["linear_iterations"] = h.linear_iterations;
  j["residual_norm"] = h.residual_history.empty() ? 0.0 : h.residual_history.back();
  j["start"] = start_info;  // the eigen start's crossing (value: the swept parameter, mu or U/U_ref)
  if (hc.first_order_start) j["first_order"] = first_order;
  j["steady_s"] = steady_s;
  j["sweep_s"] = sweep_s;
  j["hopf_s"] = hopf_s;
  j["hopf_over_steady"] = hopf_s / std::max(steady_s, 1e-300);
  j["wall_s"] = clock.seconds() + resumed_s;
  if (resumed_s > 0.0 || start_resumed || ck.transfers_reused() > 0)  // what a resumed run took from the checkpoint
    j["resumed"] = {{"steady_s_before", resumed_s},
                    {"start_from_checkpoint", start_resumed},
                    {"transfer_from_checkpoint", ck.transfers_reused()}};
  // Resetting the phase peak resets the process's own (getrusage) peak too: then the run's peak is
  // the largest phase peak, the output stage's included.
  j["peak_rss_mb"] = phases ? std::max({steady_peak, start_peak, hopf_peak, phase_peak_rss_mb()}) : peak_rss_mb();
  std::size_t points = 0;
  for (const auto& b : sys->flow().grid().blocks) points += b.point_count();
  j["grid_points"] = points;
  j["flow_cells"] = sys->flow().n_cells();
  j["peak_bytes_per_point"] = j["peak_rss_mb"].get<double>() * 1048576.0 / static_cast<double>(points);
  if (phases && hopf_peak > 0.0) {  // each stage's own peak resident size (Linux VmHWM, reset between stages)
    const auto per_point = [&](double mb) { return mb * 1048576.0 / static_cast<double>(points); };
    j["phase_peak_rss_mb"] = {{"steady", steady_peak}, {"start", start_peak}, {"hopf", hopf_peak}};
    j["phase_peak_bytes_per_point"] = {
        {"steady", per_point(steady_peak)}, {"start", per_point(start_peak)}, {"hopf", per_point(hopf_peak)}};
  }
  long gmres = 0;
  for (long it : h.linear_iterations) gmres += it;
  j["gmres_per_newton_step"] = static_cast<double>(gmres) / static_cast<double>(std::max(1L, h.newton_steps));
  write_text_atomically(out + "/hopf.json", j.dump(2) + "\n");
  spdlog::info("Hopf point: {} = {:.8g}, omega = {:.8g}; FSI {:.5f}, frequency ratio {:.5f} ({} Newton steps, {:.1f} s)",
               hc.sweep_speed ? "U/U_ref" : "mu", h.mu, h.omega, j["fsi"].get<double>(),
               j["freq_ratio"].get<double>(), h.newton_steps, clock.seconds());
  spdlog::info("wrote {}/hopf.json, sweep.csv, history.csv, mode.csv, mode.vtm and mode_anim.pvd (ParaView)", out);
}

}  // namespace

Command register_hopf_command(CLI::App& app) {
  auto args = std::make_shared<HopfArgs>();
  CLI::App* cmd = app.add_subcommand("hopf", "Flutter point as a Hopf bifurcation: hopf.json, sweep.csv, history.csv");
  add_case_args(*cmd, args->c);
  cmd->add_flag("--resume", args->resume,
                "continue a killed run from DIR/checkpoint (its steady flow and p-k flow solves) without redoing them");
  return {cmd, [args] { run_hopf(*args); }};
}

}  // namespace aerohopf::app
