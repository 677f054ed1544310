#pragma once
// Internal: what the Plot3D writer and format detection (plot3d.cpp) share with the readers of
// each layout (plot3d_read.cpp).
#include <cstdint>
#include <cstring>
#include <string>

#include "aerohopf/grid/multiblock.hpp"

namespace aerohopf::grid::detail {

// Binary data is written and read in host order, which must therefore be little endian.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "Plot3D binary I/O assumes a little-endian host");

inline constexpr std::int64_t kMaxBlocks = 1000000;  // a sanity bound to tell garbage from a block count

template <class T>
T get(const std::string& bytes, std::size_t pos) {
  T v;
  std::memcpy(&v, bytes.data() + pos, sizeof(T));
  return v;
}

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

/// The grid of an ASCII file (whole, 3D), every value checked.
MultiBlockGrid read_ascii(const std::string& path, const std::string& text);
/// The grid of a Fortran unformatted file, double or single precision.
MultiBlockGrid read_fortran(const std::string& path, const std::string& bytes);
/// The grid of a C-stream binary file (double precision), its block count checked by the caller.
MultiBlockGrid read_cstream(const std::string& path, const std::string& bytes);

}  // namespace aerohopf::grid::detail
