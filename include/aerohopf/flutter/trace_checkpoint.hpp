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

/// A branch point of the trace to and from its state file.
void write_branch_point(std::ostream& o, const stability::HopfBranchPoint& pt);
stability::HopfBranchPoint read_branch_point(std::istream& in, std::size_t n, const std::string& path);

}  // namespace aerohopf::flutter
