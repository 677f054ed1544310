#pragma once
// The trace's checkpoint files read back with every check a resume needs.
// checkpoint/trace.json holds the rows, the name of the state file and the identity of the problem
// (the case's keys, a digest of the grid and of the mode file); checkpoint/state_N.bin the state.
// A resume refuses a checkpoint of another problem, and a corrupt, truncated or non-finite one,
// with one line naming the file.
#include <cstddef>
#include <istream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aerohopf/core/case_file.hpp"
#include "aerohopf/flutter/trace_rules.hpp"
#include "aerohopf/grid/multiblock.hpp"
#include "aerohopf/stability/hopf_continuation.hpp"

namespace aerohopf::flutter {

/// What defines the problem a trace solves: every case key but those that only say where the
/// trace stops or how many threads it uses, the grid's digest and the mode file's digest.
nlohmann::json problem_identity(const CaseFile& cf, const grid::MultiBlockGrid& g, const std::string& mode_file);

/// Why `identity` differs from the checkpoint's `stored` ("" if it does not), naming the first key.
std::string identity_difference(const nlohmann::json& stored, const nlohmann::json& identity);

/// checkpoint/trace.json, checked: a JSON object whose `rows` is an array of objects of finite
/// numbers, whose `state` names a state_N.bin file, whose `numbers` are finite numbers, whose
/// `counts` are whole numbers from 0 to 10^6, and whose problem is `identity`. Throws
/// aerohopf::Error naming `path`.
nlohmann::json read_checkpoint_head(const std::string& path, const nlohmann::json& identity,
                                    const std::vector<std::string>& numbers, const std::vector<std::string>& counts);

/// Reads `n` doubles from a state file, each finite; throws naming `path` and `what`.
void read_finite(std::istream& in, double* v, std::size_t n, const std::string& path, const char* what);

/// What a point hands to the next: its flow, mode and parameters, and the step to try next.
struct TraceState {
  double mach = 0.0, value = 0.0, omega = 0.0, step = 0.0;
  double steady_target = 0.0;    ///< the first point's final steady residual: the warm solves' target
  detail::FlowStart flow_start;  ///< where the next steady flow starts (trace_rules.hpp)
  std::vector<double> wf, P1, P2, q;
  // The point before (for the secant predictor; prev_mach = 0 before the second point).
  double prev_mach = 0.0, prev_value = 0.0, prev_omega = 0.0;
  std::vector<double> prev_P1, prev_P2;
  std::vector<double> prev_wf;  ///< the point before's flow (empty before the third point, or from an older checkpoint)
};

/// The natural trace's state file (state_N.bin) and the check of every value read back.
void write_state(std::ostream& o, const TraceState& s);
TraceState read_state(const std::string& path, std::size_t n_flow, std::size_t n);

/// A branch point of the arclength trace to and from its state file.
void write_branch_point(std::ostream& o, const stability::HopfBranchPoint& pt);
stability::HopfBranchPoint read_branch_point(std::istream& in, std::size_t n, const std::string& path);

}  // namespace aerohopf::flutter
