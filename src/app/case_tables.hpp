#pragma once
// Internal to the app: the case tables of the flutter workflow that the app reads itself:
// [case], [aeroelastic] and [hopf] (hopf_case.hpp), [trace], [transient] and [verify]. Each
// table's keys are described once in its schema (core/option_schema.hpp), next to its reader.
#include <string>
#include <vector>

#include "aerohopf/core/case_file.hpp"
#include "aerohopf/core/option_schema.hpp"

namespace aerohopf::app {

/// [transient]: integrator, run length, tolerances, the perturbation, divergence and output.
/// Times are in the system's unit (flow time L / U, as hopf.json's omega).
struct TransientCase {
  bool ida = false;
  double periods = 5.0;  ///< run length in reference periods, unless t_end > 0
  double t_end = 0.0;
  double omega = 0.0;         ///< reference frequency; 0: the Hopf omega (verify) or the kicked mode's
  int steps_per_period = 40;  ///< step cap period / this; 0: none
  double rtol = 1e-5, atol = 1e-10;
  int max_steps = 500000;
  bool exact_preconditioner = false;
  int krylov_dim = 20;
  int perturb_mode = 1;  ///< 1-based structural mode
  double perturb_velocity = 1e-4, perturb_displacement = 0.0;
  int response_mode = 0;      ///< the analysed coordinate q_m (1-based); 0: perturb_mode
  double skip_periods = 1.0;  ///< start-up of the flow modes left out of the analysis
  double max_growth = 1e3;
  int snapshot_every = 0;  ///< a VTK snapshot every this many steps; 0: none
  std::string where_mode, where_response;
};

/// The schemas of the app's tables ([aeroelastic] and [hopf] are the flutter module's).
const TableSchema& case_schema();
const TableSchema& transient_schema();
const TableSchema& verify_schema();
/// Every table a case file may hold, in the order of docs/case_file.md.
const std::vector<const TableSchema*>& case_schemas();

TransientCase read_transient_case(const CaseFile& cf);
/// [verify]: the factors of the critical parameter the transients run at, increasing.
std::vector<double> read_verify_factors(const CaseFile& cf);

}  // namespace aerohopf::app
