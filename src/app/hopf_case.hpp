#pragma once
// Internal to the app: the [aeroelastic] / [hopf] case tables and the pieces `hopf` and `trace`
// share (the model at a Mach number, the steady equilibrium, the eigen start, the Hopf options
// and the reported flutter quantities).
#include <algorithm>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "aerohopf/core/case_file.hpp"
#include "aerohopf/coupling/aeroelastic_builders.hpp"
#include "aerohopf/coupling/aeroelastic_dynamics.hpp"
#include "aerohopf/coupling/flutter_start.hpp"
#include "aerohopf/flow/steady_solver.hpp"
#include "aerohopf/grid/grid_options.hpp"
#include "aerohopf/stability/hopf_bracket.hpp"
#include "aerohopf/structure/structure_options.hpp"

namespace aerohopf::app {

/// The threads the commands use by default: the machine's cores, at least 1 and at most 2. The
/// trace's flow ahead uses two; the p-k table could use one a mode (hopf.transfer_threads), but
/// more than two was not measured.
inline int default_threads() {
  return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1U, 2U));
}

/// [aeroelastic] and [hopf]: the structural model and the Hopf parameter and its sweep.
struct HopfCase {
  bool pitch_plunge = true;
  structure::PitchPlungeParams pp;
  double speed_m_s = 0.0, m_ref = 0.0, rho_kg_m3 = 0.0;     // wing
  double fsi_b = 0.27935, fsi_omega_alpha = 239.3, wing_mass = 1.866, frustum_volume = 0.13035;
  bool sweep_speed = true;
  bool sweep_density = false;  // parameter "density": the sweep bounds in kg/m^3 (wing), mapped to mu
  double mu = 0.0;  // the fixed density ratio when sweeping the speed
  double start = 1.0, end = 2.0;
  int points = 9;
  bool pk_start = true;  // the structure-reduced (p-k) start; else shift-invert Arnoldi
  coupling::TransferOptions transfer;
  coupling::PkOptions pk;
  double omega_max = 0.0;  // of the transfer table; 0: 1.5 x the highest natural frequency
  double checkpoint_interval_s = 300.0;  // `hopf --resume`: the steady iterate saved this often (0: every step)
  stability::EigenOptions eig;
  std::string preconditioner = "auto";
  /// How the Newton matrix's products are formed (hopf.newton_products) and its flow block
  /// preconditioned (hopf.flow_preconditioner: the multigrid cycle by default).
  coupling::ShiftedSolveOptions dynamics;
  int krylov_dim = 30, max_restarts = 4;  // the Newton steps' GMRES
  bool float_basis = true;                // its Krylov basis in single precision (hopf.krylov_basis)
  bool first_order_start = false;  // also implied by transfer.order = 1 (hopf.transfer_order)
  double tol = 1e-10;
  /// The linear tolerance ||F + J du|| <= eta ||F|| of the Newton steps from the eigen start
  /// (hopf.newton_forcing, point_options); 0: the Eisenstat-Walker forcing term.
  double newton_forcing = 1e-4;
  /// The full Hopf form [w, P1, P2, mu, omega] (hopf.form = "full", or "auto" at non-zero
  /// incidence, where the static aeroelastic equilibrium depends on mu) instead of the reduced
  /// form on the rigid steady flow.
  bool full_form = false;
};

HopfCase read_hopf_case(const CaseFile& cf);
/// The sweep values: linear in the speed ratio, geometric in mu or density.
std::vector<double> sweep_values(const HopfCase& h);

/// The aeroelastic model of a case, buildable at any Mach number.
struct HopfModel {
  HopfCase hc;
  flow::FlowOptions fopts;
  structure::ModalStructure modal;  ///< wing
  grid::MultiBlockGrid grid;
  double span_width = 0.0, y_tip = 0.0;
  double mu_fixed = 0.0;  ///< the density ratio held when the speed is the Hopf parameter
  std::unique_ptr<coupling::AeroelasticSystem> system(double mach) const;
};
/// The files `aerohopf hopf` writes (start_results removes them before a new run).
const std::vector<std::string>& hopf_results();

HopfModel load_hopf_model(const CaseFile& cf, const grid::GridOptions& gopts, const flow::FlowOptions& fopts,
                          const HopfCase& hc);
/// The values of the Hopf parameter p[k] to sweep: sweep_values, with densities mapped to mu.
std::vector<double> sweep_parameter_values(const HopfModel& m);

/// What a checkpointed steady solve adds: `on_step` sees each step with the flow after it, and
/// `residual0` (> 0: a resumed solve's) is where the progress lines count the orders from.
struct SteadyHooks {
  std::function<void(const flow::SteadyStep&, const std::vector<double>& wf)> on_step;
  double residual0 = 0.0;
};

/// The rigid steady flow of `sys`, from wf (the free stream if wf is empty; solved in place); the
/// coupled rest state on it.
std::vector<double> steady_equilibrium(const coupling::AeroelasticSystem& sys, std::vector<double>& wf,
                                       const flow::SteadyOptions& sopts, flow::SteadyResult* result = nullptr,
                                       const SteadyHooks& hooks = {});
/// The eigen start (p-k or Arnoldi) over `values` of p[k]; writes sweep.csv and sweep.png; fills
/// `info` with the start's crossing.
stability::HopfGuess bracket(const HopfCase& hc, const coupling::AeroelasticDynamics& dyn,
                             const std::vector<double>& w0, const std::vector<double>& p, std::size_t k,
                             const std::vector<double>& values, const std::string& out, nlohmann::json& info,
                             coupling::TransferStore store = {});
/// Newton options of the case, the equilibrium tolerance from the residual w0 reached, and the
/// preconditioner level.
stability::HopfOptions hopf_options(const HopfCase& hc, const coupling::AeroelasticDynamics& dyn,
                                    const std::vector<double>& w0, const std::vector<double>& p, std::size_t k);
/// `ho` for a flutter point solved from the eigen start: the linear tolerance of
/// hopf.newton_forcing (the continuation's correctors keep the Eisenstat-Walker term).
stability::HopfOptions point_options(const HopfCase& hc, stability::HopfOptions ho);
/// The static aeroelastic equilibrium R(w, p) = 0 from w (the rigid flow): block Gauss-Seidel
/// between the flow's steady solver on the deflected grid and the structure's rows; fails if it
/// does not settle. k: the Hopf parameter's index in p (for the messages).
std::vector<double> static_equilibrium(const coupling::AeroelasticDynamics& dyn, std::vector<double> w,
                                       const std::vector<double>& p, std::size_t k,
                                       const flow::SteadyOptions& sopts);
/// The Hopf solve from the eigen start's guess: when hc.first_order_start, the first-order
/// system's Hopf point first (the paper's switching), then the second-order one from it; with
/// the full form, from the static aeroelastic equilibrium at the guess's parameter. Fails with
/// the reason if a solve does not converge; `first_order` gets that stage's numbers.
stability::HopfResult solve_flutter_point(const HopfCase& hc, const coupling::AeroelasticDynamics& dyn,
                                          const std::vector<double>& p, const stability::HopfGuess& guess,
                                          const stability::HopfOptions& ho, const flow::SteadyOptions& sopts,
                                          nlohmann::json& first_order);
/// mach, mu, speed_ratio, omega, fsi, freq_ratio, k, mass_ratio and (wings) U_inf, rho_inf,
/// omega_rad_s, freq_hz (pitch-plunge: u_star).
nlohmann::json flutter_quantities(const HopfModel& m, double mach, double mu, double r, double omega);
/// The flutter mode for ParaView (mode.vtm, mode_anim.pvd).
void write_flutter_mode(const std::string& out, const coupling::AeroelasticSystem& sys, const stability::HopfResult& h);

}  // namespace aerohopf::app
