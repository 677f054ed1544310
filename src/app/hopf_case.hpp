#pragma once
// Internal to the app: the flutter module's workflow (aerohopf/flutter) as the hopf, trace,
// transient and verify commands use it, and what only the commands do with it: the eigen start's
// sweep.csv and sweep.png, the list of hopf's result files and the flutter mode for ParaView.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aerohopf/flutter/boundary_trace.hpp"
#include "aerohopf/flutter/flutter_case.hpp"
#include "aerohopf/flutter/flutter_point.hpp"
#include "aerohopf/flutter/parameter_sweep.hpp"
#include "aerohopf/flutter/transient_run.hpp"

namespace aerohopf::app {

using namespace aerohopf::flutter;  // NOLINT(google-build-using-namespace): the app is the module's client

/// The files `aerohopf hopf` writes (start_results removes them before a new run).
const std::vector<std::string>& hopf_results();

/// The eigen start (flutter::sweep_for_hopf) over `values` of p[k]; writes sweep.csv and
/// sweep.png, and fails if it brackets no crossing; fills `info` with the start's crossing.
stability::HopfGuess bracket(const HopfCase& hc, const coupling::AeroelasticDynamics& dyn,
                             const std::vector<double>& w0, const std::vector<double>& p, std::size_t k,
                             const std::vector<double>& values, const std::string& out, nlohmann::json& info,
                             coupling::TransferStore store = {});
/// The flutter mode for ParaView (mode.vtm, mode_anim.pvd).
void write_flutter_mode(const std::string& out, const coupling::AeroelasticSystem& sys, const stability::HopfResult& h);

}  // namespace aerohopf::app
