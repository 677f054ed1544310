// The trace checkpoint (checkpoint/trace.json and state_N.bin): the first byte picks the reader,
// the rest is the file. 0: trace.json against a fixed problem identity (the refusals of another
// problem); 1: trace.json against the identity it holds itself (so that the checks past the
// identity are reached); 2: a state file of one branch point (after the first point); 3: of two.
// The state readers take their sizes from the file's own header when they are small, so that a
// seed passes the size check and the fuzzer reaches the values behind it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "aerohopf/flutter/trace_checkpoint.hpp"
#include "fuzz_common.hpp"
#include "fuzz_identity.hpp"

namespace {

std::size_t header_size(const std::uint8_t* data, std::size_t size, std::size_t at, std::size_t fallback) {
  if (size < 8 * (at + 1)) return fallback;
  double v = 0.0;
  std::memcpy(&v, data + 8 * at, sizeof v);
  return std::isfinite(v) && v >= 0.0 && v <= 4096.0 ? static_cast<std::size_t>(v) : fallback;
}

using aerohopf::fuzz::fixed_identity;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int mode = data[0] % 4;
  ++data;
  --size;
  try {
    if (mode <= 1) {
      const std::string path = aerohopf::fuzz::write_input("trace.json", data, size);
      nlohmann::json id = fixed_identity();
      if (mode == 1) {
        const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
        if (j.is_object() && j.contains("problem") && j["problem"].is_object() && j["problem"].contains("case") &&
            j["problem"]["case"].is_object() && j["problem"].value("grid", nlohmann::json()).is_string() &&
            j["problem"].value("modes", nlohmann::json()).is_string())
          id = j["problem"];
      }
      aerohopf::flutter::read_checkpoint_head(path, id, {"steady_target"}, {"points", "flow_start", "warm_stalls"});
    } else if (mode == 2) {  // one point, as after the first
      const std::string path = aerohopf::fuzz::write_input("state_1.bin", data, size);
      std::ifstream in(path, std::ios::binary);
      aerohopf::flutter::read_branch_point(in, header_size(data, size, 11, 14), path);
    } else {
      const std::string path = aerohopf::fuzz::write_input("state_2.bin", data, size);
      std::ifstream in(path, std::ios::binary);
      const std::size_t n = header_size(data, size, 11, 14);
      for (int i = 0; i < 2 && in.peek() != std::char_traits<char>::eof(); ++i)
        aerohopf::flutter::read_branch_point(in, n, path);
    }
  } catch (const aerohopf::Error& e) {
    aerohopf::fuzz::expected_error(e);
  }
  return 0;
}
