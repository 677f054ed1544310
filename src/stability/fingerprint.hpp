#pragma once
// Internal: a 64-bit fingerprint of a double array (FNV-1a over its words), to tell whether a
// vector was seen before without keeping a copy of it (one vector of n less per use).
#include <cstdint>
#include <cstring>

namespace aerohopf::stability::detail {

inline std::uint64_t fingerprint(const double* v, std::size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t b;
    std::memcpy(&b, v + i, sizeof b);
    h = (h ^ b) * 1099511628211ULL;
  }
  return h;
}

}  // namespace aerohopf::stability::detail
