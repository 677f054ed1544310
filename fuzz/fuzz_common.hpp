#pragma once
// Shared helpers of the libFuzzer targets (fuzz/README.md): a per-process scratch directory
// for the readers that take a path, and the rule for what counts as a finding.
//
// An aerohopf::Error is the expected outcome of bad input and is swallowed. Anything else is a
// finding: another exception type escapes to libFuzzer (which reports it as a crash), and a
// failed internal assertion aborts (fuzz_common.cpp).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "aerohopf/core/error.hpp"
#include "aerohopf/grid/generators.hpp"

namespace aerohopf::fuzz {

/// The grid of the Plot3D and boundary-file seeds (fuzz_make_seeds) and of fuzz_boundary_file: a
/// NACA 0012 slab, 17 points around, 5 normal, one cell across, split into two 9 x 5 x 2 blocks.
inline grid::AerofoilSlabParams seed_slab() {
  grid::AerofoilSlabParams p;
  p.section = "naca0012";
  p.o = grid::OGridParams{17, 5, 20.0, 0.002};
  p.n_span = 1;
  p.span_width = 0.1;
  p.split_blocks = true;
  return p;
}

/// Directory private to this process: $TMPDIR if set, else /dev/shm (RAM), else /tmp, with
/// "aerohopf-fuzz-<pid>" below it; removed at exit.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    std::string base;
    if (const char* t = std::getenv("TMPDIR"); t != nullptr && *t != '\0')
      base = t;
    else if (std::filesystem::is_directory("/dev/shm") && access("/dev/shm", W_OK) == 0)
      base = "/dev/shm";
    else
      base = "/tmp";
    std::string d = base + "/aerohopf-fuzz-" + std::to_string(getpid());
    std::filesystem::create_directories(d);
    static const std::string removed_at_exit = d;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(removed_at_exit, ec);
    });
    return d;
  }();
  return dir;
}

/// Writes the fuzzer's bytes to `name` in the scratch directory and returns its path.
inline std::string write_input(const char* name, const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    std::perror(path.c_str());
    std::abort();
  }
  if (size > 0 && std::fwrite(data, 1, size, f) != size) {
    std::perror(path.c_str());
    std::abort();
  }
  std::fclose(f);
  return path;
}

/// Called with every aerohopf::Error caught. With AEROHOPF_FUZZ_VERBOSE=1 in the environment
/// the message is printed (to check a seed or a reproducer by hand:
/// `AEROHOPF_FUZZ_VERBOSE=1 build/fuzz/fuzz/fuzz_plot3d FILE`).
inline void expected_error(const Error& e) {
  static const bool verbose = std::getenv("AEROHOPF_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "aerohopf::Error: %s\n", e.what());
}

}  // namespace aerohopf::fuzz
