// `aerohopf hopf CASE --out DIR`: the flutter point of a case as a Hopf bifurcation, solved
// directly. The rigid steady flow is solved first; the parameter (the free-stream speed ratio at
// fixed density, or the density ratio at fixed speed) is swept to bracket the first crossing of
// the critical eigenvalue started from the structural frequencies; then KINSOL converges the
// reduced Hopf system. Writes hopf.json, sweep.csv, history.csv, mode.csv and the flutter mode
// for ParaView (mode.vtm, and one period of the motion in mode_anim.pvd).
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "aerohopf/core/progress.hpp"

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
#include "aerohopf/flutter/point_checkpoint.hpp"
#include "aerohopf/flutter/trace_checkpoint.hpp"
#include "aerohopf/grid/grid_options.hpp"
#include "aerohopf/grid/vtk.hpp"
#include "aerohopf/stability/hopf_bracket.hpp"
#include "aerohopf/structure/structure_options.hpp"
#include "commands.hpp"
#include "hopf_case.hpp"
#include "plot.hpp"

namespace aerohopf::app {

/// The flutter mode for ParaView: Re and Im of the flow part of P as cell fields (conserved
/// variables, per unit structural amplitude), and one period of the motion as a time series
/// (mode_anim.pvd) of the grid deformed by Re(P_s e^{i phase}), scaled so that the largest surface
/// displacement is 5 % of the reference length, with the flow perturbation in phase.
void write_flutter_mode(const std::string& out, const coupling::AeroelasticSystem& sys,
                        const stability::HopfResult& h) {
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

stability::HopfGuess bracket(const HopfCase& hc, const coupling::AeroelasticDynamics& dyn,
                             const std::vector<double>& w0, const std::vector<double>& p, std::size_t k,
                             const std::vector<double>& values, const std::string& out, nlohmann::json& info,
                             coupling::TransferStore store) {
  const SweepStart s = sweep_for_hopf(hc, dyn, w0, p, k, values, std::move(store));
  write_text_atomically(out + "/sweep.csv", s.csv);
  if (hc.pk_start) plot_sweep(out, hc.sweep_speed ? "U / U_ref" : "mu", !hc.sweep_speed, s.branches);
  if (!s.found) fail("no Hopf point bracketed: {}", s.message);
  info = s.info;
  return s.guess;
}

const std::vector<std::string>& hopf_results() {
  static const std::vector<std::string> files{"hopf.json", "sweep.csv", "sweep.gp", "sweep.png",     "history.csv",
                                              "mode.csv",  "mode.vtm",  "mode",     "mode_anim.pvd", "mode_anim_*"};
  return files;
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
    spdlog::warn("hopf: {} holds the checkpoint of an earlier run; it is removed (use --resume to continue from it)",
                 out);
  PointCheckpoint ck(out, identity, resume, n_flow);  // read (and checked) before anything is removed
  // A start taken from the checkpoint keeps the sweep files its run wrote.
  std::vector<std::string> earlier;
  for (const std::string& f : hopf_results())
    if (!ck.has_start() || f.rfind("sweep", 0) != 0) earlier.push_back(f);
  // Its own files only: a trace's checkpoint in the same folder (checkpoint/trace.json) stays.
  if (!resume)
    for (const char* f : {"checkpoint/point.json", "checkpoint/steady.bin", "checkpoint/start.bin"})
      earlier.emplace_back(f);
  start_results(out, earlier);
  return ck;
}

void run_hopf(const HopfArgs& args) {
  const CaseArgs& a = args.c;
  Stopwatch clock;
  const CaseFile cf = load_case(a);
  const grid::GridOptions gopts = grid::read_grid_options(cf.section(grid::grid_schema()));
  const flow::FlowOptions fopts = flow::read_flow_options(cf.section(flow::flow_schema()));
  const flow::SteadyOptions sopts = flow::read_steady_options(cf.section(flow::steady_schema()));
  const HopfCase hc = read_hopf_case(cf);
  const std::string out = output_dir(a);
  check_grid_memory(gopts, "aerohopf hopf", kHopfBytesPerPoint);
  const HopfModel model = load_hopf_model(cf, gopts, fopts, hc);
  const std::unique_ptr<coupling::AeroelasticSystem> sys = model.system(fopts.mach);
  const structure::StructureOptions so = structure::read_structure_options(cf.section(structure::structure_schema()));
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
  if (!h.earlier_attempts.empty())
    spdlog::warn("Hopf solve converged on attempt {}; before: {}", h.attempts, h.earlier_attempts);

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
  spdlog::info(
      "Hopf point: {} = {:.8g}, omega = {:.8g}; FSI {:.5f}, frequency ratio {:.5f} ({} Newton steps, {:.1f} s)",
      hc.sweep_speed ? "U/U_ref" : "mu", h.mu, h.omega, j["fsi"].get<double>(), j["freq_ratio"].get<double>(),
      h.newton_steps, clock.seconds());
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
