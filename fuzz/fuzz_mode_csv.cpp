// CSV mode files (docs/mode_file.md): read_csv_modes on arbitrary text.
#include <cstddef>
#include <cstdint>

#include "aerohopf/structure/mode_files.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = aerohopf::fuzz::write_input("modes.csv", data, size);
  try {
    aerohopf::structure::read_csv_modes(path);
  } catch (const aerohopf::Error& e) {
    aerohopf::fuzz::expected_error(e);
  }
  return 0;
}
