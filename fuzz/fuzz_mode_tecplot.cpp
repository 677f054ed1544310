// Tecplot-zone mode files (docs/mode_file.md): read_tecplot_modes on arbitrary text, with the
// defaults (inches, no frequencies) and, for a file that reads, again in metres with two
// frequencies, which drops the zones beyond the second.
#include <cstddef>
#include <cstdint>

#include "aerohopf/structure/mode_files.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aerohopf::structure;
  const std::string path = aerohopf::fuzz::write_input("modes.dat", data, size);
  try {
    read_tecplot_modes(path);
    read_tecplot_modes(path, ModeFileUnits::metres(), {9.5, 38.2}, 0.5);
  } catch (const aerohopf::Error& e) {
    aerohopf::fuzz::expected_error(e);
  }
  return 0;
}
