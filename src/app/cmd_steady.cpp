// `aerohopf steady CASE --out DIR`: the steady Euler solution of a case, with summary.json,
// surface.csv (x, y, z, Cp per wall face), history.csv and VTK flow fields.
#include <spdlog/spdlog.h>

#include "aerohopf/core/progress.hpp"

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "aerohopf/core/atomic_file.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/core/resources.hpp"
#include "aerohopf/flow/forces.hpp"
#include "aerohopf/flow/steady_solver.hpp"
#include "aerohopf/grid/grid_options.hpp"
#include "aerohopf/grid/vtk.hpp"
#include "commands.hpp"

namespace aerohopf::app {

namespace {

std::vector<grid::VtkArray> flow_arrays(const flow::EulerSystem& sys, const std::vector<double>& w) {
  std::vector<grid::VtkArray> a{
      {"density", 1, {}}, {"velocity", 3, {}}, {"pressure", 1, {}}, {"mach", 1, {}}, {"cp", 1, {}}};
  const double pinf = flow::pressure(sys.free_stream());
  for (std::size_t b = 0; b < sys.grid().blocks.size(); ++b) {
    for (auto& arr : a) arr.values.emplace_back();
    const std::size_t n = sys.grid().blocks[b].cell_count(), off = sys.numbering().offset[b];
    for (std::size_t c = 0; c < n; ++c) {
      const double* u = w.data() + flow::kNumVars * (off + c);
      const auto P = flow::to_primitive(flow::Cons<double>{u[0], u[1], u[2], u[3], u[4]});
      a[0].values[b].push_back(P[0]);
      for (int k = 1; k <= 3; ++k) a[1].values[b].push_back(P[k]);
      a[2].values[b].push_back(P[4]);
      a[3].values[b].push_back(std::sqrt((P[1] * P[1] + P[2] * P[2] + P[3] * P[3]) * P[0] / (flow::kGamma * P[4])));
      a[4].values[b].push_back(2.0 * (P[4] - pinf));
    }
  }
  return a;
}

/// history.csv (one row per steady step) and surface.csv (the wall faces' pressure and force).
void write_steady_tables(const std::string& out, const flow::SteadyResult& res,
                         const std::vector<flow::WallFace>& faces) {
  std::ostringstream hist;
  hist << "step,order,residual,cfl,linear_iterations,linear_drop,relaxation,wall_s\n";
  for (const auto& s : res.history)
    hist << fmt::format("{},{},{:.6e},{:.6e},{},{:.3e},{:.4f},{:.3f}\n", s.step, s.order, s.residual, s.cfl,
                        s.linear_iterations, s.linear_drop, s.relaxation, s.wall_s);
  write_text_atomically(out + "/history.csv", hist.str());
  std::ostringstream surf;
  surf << "x,y,z,cp,fx,fy,fz,block\n";  // f: (p - p_inf) A on the body, units rho_inf U_inf^2 L^2
  for (const auto& f : faces)
    surf << fmt::format("{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{:.8e},{}\n", f.centre.x(), f.centre.y(),
                        f.centre.z(), f.cp, f.force.x(), f.force.y(), f.force.z(), f.block + 1);
  write_text_atomically(out + "/surface.csv", surf.str());
}

/// summary.json but for the costs of the whole run: the solve's outcome and counts, the force
/// coefficients and the flow's settings.
nlohmann::json steady_summary(const flow::SteadyResult& res, const flow::ForceCoefficients& coef,
                              const flow::FlowOptions& fopts, std::size_t n_cells) {
  nlohmann::json j;
  j["converged"] = res.converged;
  j["message"] = res.message;
  j["residual_drop_orders"] = res.drop_orders;
  j["residual_initial"] = res.residual0;
  j["residual_final"] = res.residual;
  j["newton_steps"] = res.steps;
  j["linear_iterations"] = res.linear_iterations;
  std::vector<int> per_step;
  for (const auto& s : res.history) per_step.push_back(s.linear_iterations);
  j["linear_iterations_per_step"] = per_step;
  j["CL"] = coef.cl;
  j["CD"] = coef.cd;
  j["CM"] = coef.cm;
  j["reference_area"] = coef.reference_area;
  j["mach"] = fopts.mach;
  j["alpha_deg"] = fopts.alpha_deg;
  j["flux"] = flow::flux_name(fopts.flux);
  j["order"] = fopts.order;
  j["n_cells"] = n_cells;
  j["jacobian_s"] = res.jacobian_s;
  j["ilu_s"] = res.ilu_s;
  j["krylov_s"] = res.krylov_s;
  return j;
}

void run_steady(const CaseArgs& a) {
  Stopwatch clock;
  const CaseFile cf = load_case(a);
  const grid::GridOptions gopts = grid::read_grid_options(cf.section(grid::grid_schema()));
  const flow::FlowOptions fopts = flow::read_flow_options(cf.section(flow::flow_schema()));
  const flow::SteadyOptions sopts = flow::read_steady_options(cf.section(flow::steady_schema()));
  const std::string out = output_dir(a);
  check_grid_memory(gopts, "aerohopf steady", kSteadyBytesPerPoint);
  flow::EulerSystem sys(grid::build_grid(gopts), fopts);
  start_results(out, {"summary.json", "surface.csv", "history.csv", "flow.vtm", "flow"});
  spdlog::info("steady Euler: M = {}, alpha = {} deg, {} flux, order {}, {} cells", fopts.mach, fopts.alpha_deg,
               flow::flux_name(fopts.flux), fopts.order, sys.n_cells());
  std::vector<double> w(sys.size());
  sys.set_free_stream(w.data());
  double residual0 = 0.0;
  const flow::SteadyResult res = flow::solve_steady(sys, w, sopts, [&](const flow::SteadyStep& s) {
    residual0 = std::max(residual0, s.residual);
    spdlog::info(
        "step {:3d}  order {}  residual {:.3e}  CFL {:9.3g}  GMRES {:3d} (x{:.1e})  relax {:.2f}  {:.1f} s  ({})",
        s.step, s.order, s.residual, s.cfl, s.linear_iterations, s.linear_drop, s.relaxation, s.wall_s,
        steady_progress(s.residual, residual0, s.wall_s, sopts.drop_orders));
  });
  const auto faces = flow::wall_faces(sys, w.data());
  const auto coef = flow::force_coefficients(sys, faces);

  write_steady_tables(out, res, faces);
  const std::string vtm = grid::write_vtk(out, "flow", sys.grid(), flow_arrays(sys, w));

  nlohmann::json j = steady_summary(res, coef, fopts, sys.n_cells());
  j["wall_s"] = clock.seconds();
  j["peak_rss_mb"] = peak_rss_mb();
  write_text_atomically(out + "/summary.json", j.dump(2) + "\n");
  spdlog::info("CL = {:.6f}  CD = {:.6f}  CM = {:.6f}  ({} steps, {} GMRES iterations, {:.1f} s)", coef.cl, coef.cd,
               coef.cm, res.steps, res.linear_iterations, clock.seconds());
  spdlog::info("wrote {}/summary.json, surface.csv, history.csv, {} (ParaView)", out, vtm);
  if (!res.converged) fail("steady solve did not converge: {}", res.message);
}

}  // namespace

Command register_steady_command(CLI::App& app) {
  auto args = std::make_shared<CaseArgs>();
  CLI::App* cmd = app.add_subcommand("steady", "Steady Euler solution: summary.json, surface.csv, VTK fields");
  add_case_args(*cmd, *args);
  return {cmd, [args] { run_steady(*args); }};
}

}  // namespace aerohopf::app
