#include "aerohopf/core/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "aerohopf/core/error.hpp"

namespace aerohopf {

std::uintmax_t check_input_file(const std::string& path, const char* what, std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) fail("{}: cannot open {}: no such file", path, what);
  if (fs::is_directory(st)) fail("{}: cannot read {}: it is a directory, not a file", path, what);
  if (!fs::is_regular_file(st)) fail("{}: cannot read {}: not a regular file (a device, pipe or socket)", path, what);
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail("{}: cannot read {}: {}", path, what, ec.message());
  if (size > max_bytes)
    fail("{}: {} of {} bytes is larger than the {} bytes this reader accepts", path, what, size, max_bytes);
  return size;
}

std::string read_input_file(const std::string& path, const char* what, std::uintmax_t max_bytes) {
  check_input_file(path, what, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("{}: cannot open {}: {}", path, what, std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail("{}: read error in {}", path, what);
  return ss.str();
}

}  // namespace aerohopf
