// Plot3D grids: read_plot3d on arbitrary bytes (ASCII, Fortran records and C stream are told
// apart by the reader itself, so one target covers all three).
#include <cstddef>
#include <cstdint>

#include "aerohopf/grid/plot3d.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = aerohopf::fuzz::write_input("grid.xyz", data, size);
  try {
    aerohopf::grid::read_plot3d(path);
  } catch (const aerohopf::Error& e) {
    aerohopf::fuzz::expected_error(e);
  }
  return 0;
}
