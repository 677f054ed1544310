#include "aerohopf/core/digest.hpp"

#include <fmt/format.h>

namespace aerohopf {

Digest& Digest::add(const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) h_ = (h_ ^ p[i]) * 1099511628211ULL;
  return *this;
}

Digest& Digest::add(std::string_view s) {
  add(static_cast<long long>(s.size()));
  return add(s.data(), s.size());
}

Digest& Digest::add(const std::vector<double>& v) {
  add(static_cast<long long>(v.size()));
  return add(v.data(), v.size() * sizeof(double));
}

Digest& Digest::add(double x) { return add(&x, sizeof x); }
Digest& Digest::add(long long x) { return add(&x, sizeof x); }

std::string Digest::hex() const { return fmt::format("{:016x}", h_); }

}  // namespace aerohopf
