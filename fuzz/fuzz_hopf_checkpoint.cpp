// The flutter point's checkpoint (checkpoint/point.json with steady.bin and start.bin, read by
// flutter::PointCheckpoint): the first byte picks the input. 0: point.json against a fixed problem
// identity (the refusals of another problem); 1: point.json against the identity it holds itself
// (so that the checks past the identity are reached; the state files are absent); 2: steady.bin
// behind a fixed head that names a converged 10-value flow.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "aerohopf/flutter/point_checkpoint.hpp"
#include "aerohopf/flutter/trace_checkpoint.hpp"
#include "fuzz_common.hpp"
#include "fuzz_identity.hpp"

namespace {

using aerohopf::fuzz::fixed_identity;

constexpr std::size_t kFlow = 10;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int mode = data[0] % 3;
  ++data;
  --size;
  const std::string dir = aerohopf::fuzz::scratch_dir();
  std::filesystem::create_directories(dir + "/checkpoint");
  std::filesystem::remove(dir + "/checkpoint/steady.bin");
  std::filesystem::remove(dir + "/checkpoint/start.bin");
  try {
    nlohmann::json id = fixed_identity();
    if (mode <= 1) {
      aerohopf::fuzz::write_input("checkpoint/point.json", data, size);
      if (mode == 1) {
        const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
        if (j.is_object() && j.contains("problem") && j["problem"].is_object() && j["problem"].contains("case") &&
            j["problem"]["case"].is_object() && j["problem"].value("grid", nlohmann::json()).is_string() &&
            j["problem"].value("modes", nlohmann::json()).is_string())
          id = j["problem"];
      }
    } else {
      const nlohmann::json head{
          {"problem", id},
          {"steady", {{"converged", true}, {"order", 2}, {"cfl", 1e3}, {"residual0", 1.0}, {"elapsed_s", 1.0}}}};
      const std::string text = head.dump();
      aerohopf::fuzz::write_input("checkpoint/point.json", reinterpret_cast<const std::uint8_t*>(text.data()),
                                  text.size());
      aerohopf::fuzz::write_input("checkpoint/steady.bin", data, size);
    }
    aerohopf::flutter::PointCheckpoint ck(dir, id, true, kFlow);
    (void)ck.take_steady_flow();
    if (ck.has_start()) {
      nlohmann::json info;
      (void)ck.take_start(std::vector<double>(kFlow, 0.0), info);
    }
  } catch (const aerohopf::Error& e) {
    aerohopf::fuzz::expected_error(e);
  }
  return 0;
}
