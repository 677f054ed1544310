#pragma once
// The flutter point of a case: the aeroelastic model at any Mach number, its rigid steady flow and
// static aeroelastic equilibrium, the Hopf solver's options, the Hopf solve from an eigen start
// (with the first-order switch), and the flutter quantities a point is reported in.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aerohopf/coupling/aeroelastic_builders.hpp"
#include "aerohopf/coupling/aeroelastic_dynamics.hpp"
#include "aerohopf/flow/steady_solver.hpp"
#include "aerohopf/flutter/flutter_case.hpp"
#include "aerohopf/grid/grid_options.hpp"
#include "aerohopf/stability/hopf_bracket.hpp"
#include "aerohopf/structure/modal_model.hpp"

namespace aerohopf::flutter {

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
                                       const std::vector<double>& p, std::size_t k, const flow::SteadyOptions& sopts);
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
/// The largest displacement, in root chords, of the grid deflected by the modal coordinates q
/// (the static aeroelastic equilibrium of a wing at incidence).
double largest_displacement(const coupling::AeroelasticSystem& sys, const std::vector<double>& q);
}  // namespace aerohopf::flutter
