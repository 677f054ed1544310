// The flutter point of a case: the model, its steady and static aeroelastic equilibria, the Hopf
// options and the Hopf solve from the eigen start, and the reported flutter quantities.
#include "aerohopf/flutter/flutter_point.hpp"

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "aerohopf/core/constants.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/core/progress.hpp"
#include "aerohopf/core/resources.hpp"
#include "aerohopf/structure/structure_options.hpp"

namespace aerohopf::flutter {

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
    const structure::StructureOptions so = structure::read_structure_options(cf.section(structure::structure_schema()));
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
    return std::make_unique<coupling::AeroelasticSystem>(
        coupling::make_pitch_plunge_system(grid, fo, hc.pp, span_width));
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
                steady_progress(s.residual, residual0, s.wall_s, sopts.drop_orders));
  });
  if (!st.converged) fail("the steady flow at M = {:.6g} did not converge: {}", flow.options().mach, st.message);
  spdlog::info("steady flow at M = {:.6g}: {:.1f} orders in {} steps ({:.1f} s)", flow.options().mach, st.drop_orders,
               st.steps, clock.seconds());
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
    spdlog::info(
        "Hopf Newton step {}: residual {:.3e} (tolerance {:.1e}), {} GMRES iterations in the last step, {:.1f} s{}",
        step, residual, tol, gmres, clock->seconds(), left);
    *previous = residual;
  };
  // auto: the exact (sparse LU) preconditioner on small systems only; its fill grows fast in 3D.
  const bool exact = hc.preconditioner == "exact" || (hc.preconditioner == "auto" && dyn.size() <= 5000);
  // The exact level of the Hopf preconditioner needs the sparse LU (stability::HopfOptions::retry_level).
  const bool direct = dyn.size() <= hc.dynamics.direct_limit;
  if (exact && !direct)
    fail(
        "hopf.preconditioner = \"exact\" needs the sparse LU of A - i omega I, but the system has {} unknowns, more "
        "than hopf.direct_limit = {}: raise the limit (memory!) or use \"approximate\"",
        dyn.size(), hc.dynamics.direct_limit);
  ho.preconditioner_level = exact ? stability::JacobianLevel::Exact : stability::JacobianLevel::Approximate;
  ho.retry_level = direct ? stability::JacobianLevel::Exact : stability::JacobianLevel::Approximate;
  if (hc.full_form) ho.form = stability::HopfForm::Full;
  return ho;
}

nlohmann::json flutter_quantities(const HopfModel& m, double mach, double mu, double r, double omega) {
  nlohmann::json j;
  j["mach"] = mach;
  j["mu"] = mu;
  j["speed_ratio"] = r;
  j["omega"] = omega;
  const HopfCase& hc = m.hc;
  if (hc.pitch_plunge) {
    const double u_star = hc.pp.u_star * r, mass_ratio = 1.0 / (kPi * mu);
    j["u_star"] = u_star;
    j["mass_ratio"] = mass_ratio;
    j["fsi"] = u_star / std::sqrt(mass_ratio);  // the speed index V* = U / (b omega_alpha sqrt(mass ratio))
    j["freq_ratio"] = omega * u_star / 2.0;     // omega / omega_alpha (omega in c / U)
    j["k"] = omega / 2.0;                       // reduced frequency on the semichord
    return j;
  }
  const double U = hc.speed_m_s * r, rho = structure::density_from_ratio(mu, m.modal.length_m, m.modal.m_ref);
  const double omega_rad_s = omega * U / m.modal.length_m;
  const double mass_ratio = hc.wing_mass / (rho * hc.frustum_volume);
  j["U_inf"] = U;
  j["rho_inf"] = rho;
  j["omega_rad_s"] = omega_rad_s;
  j["freq_hz"] = omega_rad_s / (2.0 * kPi);
  j["mass_ratio"] = mass_ratio;
  j["fsi"] = U / (hc.fsi_b * hc.fsi_omega_alpha * std::sqrt(mass_ratio));
  j["freq_ratio"] = omega_rad_s / hc.fsi_omega_alpha;
  j["k"] = omega_rad_s * hc.fsi_b / U;  // reduced frequency on the root semichord
  return j;
}

namespace {

/// The structural rows' Jacobian in q at the fixed flow of w, by central differences.
Eigen::MatrixXd structural_jacobian(const coupling::AeroelasticDynamics& dyn, const std::vector<double>& w,
                                    const std::vector<double>& p) {
  const std::size_t nf = dyn.system().n_flow();
  const int n = dyn.system().n_modes();
  std::vector<double> fp(w.size()), fm(w.size());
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
  return Jq;
}

/// The structure's static balance at the flow of w: chord-Newton steps on its rows with J.
void balance_structure(const coupling::AeroelasticDynamics& dyn, const Eigen::PartialPivLU<Eigen::MatrixXd>& J,
                       const std::vector<double>& p, std::vector<double>& w) {
  const std::size_t nf = dyn.system().n_flow();
  const int n = dyn.system().n_modes();
  std::vector<double> f(w.size());
  for (int it = 0; it < 5; ++it) {
    dyn.rhs(w.data(), p, f.data());
    const Eigen::VectorXd dq = J.solve(-Eigen::Map<const Eigen::VectorXd>(f.data() + nf + n, n));
    for (int c = 0; c < n; ++c) w[nf + c] += dq[c];
    if (dq.lpNorm<Eigen::Infinity>() <=
        1e-12 * (1.0 + Eigen::Map<const Eigen::VectorXd>(w.data() + nf, n).lpNorm<Eigen::Infinity>()))
      break;
  }
}

}  // namespace

std::vector<double> static_equilibrium(const coupling::AeroelasticDynamics& dyn, std::vector<double> w,
                                       const std::vector<double>& p, std::size_t k, const flow::SteadyOptions& sopts) {
  const char* name = k == 1 ? "U/U_ref" : "mu";
  // Block Gauss-Seidel: q from the structural rows at the current flow (chord Newton), then the
  // flow's own steady solver on the grid at q, until q settles.
  const coupling::AeroelasticSystem& sys = dyn.system();
  const std::size_t nf = sys.n_flow();
  const int n = sys.n_modes();
  Stopwatch clock;
  flow::SteadyOptions warm = sopts;
  warm.cfl_start = std::max(sopts.cfl_start, 1000.0);
  warm.drop_orders = std::min(sopts.drop_orders, 6.0);
  double change = 0.0;
  // The structural rows' Jacobian once (the chord method: the rows are nearly linear in q), and
  // Aitken's relaxation of the sweeps (Irons-Tuck, as in partitioned FSI): plain sweeps contract
  // by only ~0.5 each on AGARD at flutter density.
  const Eigen::PartialPivLU<Eigen::MatrixXd> J(structural_jacobian(dyn, w, p));
  Eigen::VectorXd r_prev;
  double omega_relax = 1.0;
  for (int sweep = 1; sweep <= 30; ++sweep) {
    const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(w.data() + nf, n);
    balance_structure(dyn, J, p, w);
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
      fail(
          "the static aeroelastic equilibrium at {} = {:.8g}: the flow on the deflected wing (sweep {}) did not "
          "converge: {}",
          name, p[k], sweep, st.message);
    std::copy(wf.begin(), wf.end(), w.begin());
    spdlog::debug("static equilibrium sweep {}: max |dq| {:.2e} of max |q| {:.2e}, relaxation {:.3f}", sweep, change,
                  size, omega_relax);
    if (change <= 1e-6 * size + 1e-12) {  // the full Hopf Newton refines it
      spdlog::info(
          "static aeroelastic equilibrium at {} = {:.8g}: q = ({:.6g}) in {} sweeps ({:.1f} s)", name, p[k],
          fmt::join(w.begin() + static_cast<std::ptrdiff_t>(nf), w.begin() + static_cast<std::ptrdiff_t>(nf) + n, ", "),
          sweep, clock.seconds());
      return w;
    }
  }
  fail(
      "the static aeroelastic equilibrium at {} = {:.8g} did not settle in 30 sweeps (last change of q {:.2e}): the "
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
  spdlog::info("first-order Hopf point: {} = {:.8g}, omega = {:.8g} ({} Newton steps); switching to second order", name,
               h1.mu, h1.omega, h1.newton_steps);
  first_order = {{"value", h1.mu},
                 {"omega", h1.omega},
                 {"newton_steps", h1.newton_steps},
                 {"linear_iterations", h1.linear_iterations}};
  stability::HopfGuess start = guess;
  start.P1 = h1.P1;
  start.P2 = h1.P2;
  start.mu = h1.mu;
  start.omega = h1.omega;
  return stability::solve_hopf(dyn, p, start, ho);
}

double largest_displacement(const coupling::AeroelasticSystem& sys, const std::vector<double>& q) {
  double largest = 0.0;
  const auto& mo = sys.motion();
  for (std::size_t b = 0; b < mo.reference().blocks.size(); ++b)
    for (std::size_t pt = 0; pt < mo.mode_field(0)[b].size(); ++pt) {
      coupling::Vec3 d = coupling::Vec3::Zero();
      for (int m = 0; m < sys.n_modes(); ++m) d += q[static_cast<std::size_t>(m)] * mo.mode_field(m)[b][pt];
      largest = std::max(largest, d.norm());
    }
  return largest;
}

}  // namespace aerohopf::flutter
