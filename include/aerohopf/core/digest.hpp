#pragma once
// A 64-bit digest (FNV-1a) of what defines a problem: a checkpoint stores it, and a resume
// refuses a case, grid or mode file whose digest differs. It detects accidental changes, not
// tampering.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace aerohopf {

class Digest {
 public:
  Digest& add(const void* data, std::size_t bytes);
  Digest& add(std::string_view s);
  Digest& add(const std::vector<double>& v);
  Digest& add(double x);
  Digest& add(long long x);
  std::uint64_t value() const { return h_; }
  /// 16 lower-case hex digits.
  std::string hex() const;

 private:
  std::uint64_t h_ = 1469598103934665603ULL;
};

}  // namespace aerohopf
