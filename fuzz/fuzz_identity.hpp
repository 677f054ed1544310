#pragma once
// The checkpoint fuzz targets' fixed problem: the identity of the seed aerofoil slab's case,
// against which a checkpoint of another problem is refused.
#include <nlohmann/json.hpp>

#include "aerohopf/core/case_file.hpp"
#include "aerohopf/flutter/trace_checkpoint.hpp"
#include "aerohopf/grid/generators.hpp"
#include "fuzz_common.hpp"

namespace aerohopf::fuzz {

inline const nlohmann::json& fixed_identity() {
  static const nlohmann::json id = [] {
    const CaseFile cf = CaseFile::parse("[grid]\ntype = \"aerofoil\"\n", "fuzz.toml");
    return flutter::problem_identity(cf, grid::make_aerofoil_slab(seed_slab()), "");
  }();
  return id;
}

}  // namespace aerohopf::fuzz
