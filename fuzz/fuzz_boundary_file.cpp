// Boundary files: read_boundary_file on arbitrary text, into a copy of a small valid grid: the
// slab of the seed corpus (seed_slab(), written by fuzz_make_seeds), so the seeds' block counts
// and dimensions match and the fuzzer starts from files that get as far as the topology check.
#include <cstddef>
#include <cstdint>

#include "aerohopf/grid/boundary_file.hpp"
#include "aerohopf/grid/generators.hpp"
#include "fuzz_common.hpp"

namespace {

const aerohopf::grid::MultiBlockGrid& seed_grid() {
  static const aerohopf::grid::MultiBlockGrid g = [] {
    aerohopf::grid::MultiBlockGrid m = aerohopf::grid::make_aerofoil_slab(aerohopf::fuzz::seed_slab());
    for (auto& b : m.blocks) b.patches().clear();  // the file must supply them
    return m;
  }();
  return g;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  aerohopf::grid::MultiBlockGrid g = seed_grid();
  const std::string path = aerohopf::fuzz::write_input("grid.bc.toml", data, size);
  try {
    aerohopf::grid::read_boundary_file(path, g);
  } catch (const aerohopf::Error& e) {
    aerohopf::fuzz::expected_error(e);
  }
  return 0;
}
