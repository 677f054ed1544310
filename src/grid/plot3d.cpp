// Plot3D multiblock grid files (whole, 3D): writing in ASCII, Fortran unformatted and C-stream
// binary, and reading with format detection (the readers of each layout: plot3d_read.cpp). The
// reader works on the whole file in memory so every error can say exactly how far the data went
// ("block 2 needs 3*1200 values, file ends after 1811"), which is what a user needs to tell a
// truncated copy from a wrong format.
#include "aerohopf/grid/plot3d.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>

#include "aerohopf/core/atomic_file.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/core/input_file.hpp"
#include "plot3d_detail.hpp"

namespace aerohopf::grid {

namespace {

using namespace detail;

template <class T>
void put(std::string& buf, T v) {
  char c[sizeof(T)];
  std::memcpy(c, &v, sizeof(T));
  buf.append(c, sizeof(T));
}

std::uint32_t byte_swap(std::uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

// ---- writing -------------------------------------------------------------------------------

void write_ascii(std::ostream& os, const MultiBlockGrid& g) {
  fmt::memory_buffer buf;
  fmt::format_to(std::back_inserter(buf), "{}\n", g.blocks.size());
  for (const auto& b : g.blocks)
    fmt::format_to(std::back_inserter(buf), "{} {} {}\n", b.n_points()[0], b.n_points()[1], b.n_points()[2]);
  for (const auto& b : g.blocks) {
    for (Eigen::Index c = 0; c < 3; ++c) {
      std::size_t on_line = 0;
      for (const Vec3& p : b.points()) {
        // "{}" is the shortest text that reads back to the same double: exact round trip.
        fmt::format_to(std::back_inserter(buf), "{}{}", on_line == 0 ? "" : " ", p[c]);
        if (++on_line == 4) {
          buf.push_back('\n');
          on_line = 0;
        }
      }
      if (on_line != 0) buf.push_back('\n');
    }
    os.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    buf.clear();
  }
  os.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

void write_binary(std::ostream& os, const std::string& path, const MultiBlockGrid& g, bool markers) {
  std::string buf;
  auto emit = [&](std::string& data, const std::string& what) {
    if (markers) {
      if (data.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        fail("{}: {} needs {} bytes, too many for one Fortran record; write it as cbinary", path, what, data.size());
      std::string marker;
      put(marker, static_cast<std::int32_t>(data.size()));
      os.write(marker.data(), 4);
      os.write(data.data(), static_cast<std::streamsize>(data.size()));
      os.write(marker.data(), 4);
    } else {
      os.write(data.data(), static_cast<std::streamsize>(data.size()));
    }
    data.clear();
  };
  put(buf, static_cast<std::int32_t>(g.blocks.size()));
  emit(buf, "the block count");
  for (const auto& b : g.blocks)
    for (int d = 0; d < 3; ++d) put(buf, static_cast<std::int32_t>(b.n_points()[d]));
  emit(buf, "the dimensions");
  for (std::size_t b = 0; b < g.blocks.size(); ++b) {
    for (Eigen::Index c = 0; c < 3; ++c)
      for (const Vec3& p : g.blocks[b].points()) put(buf, p[c]);
    emit(buf, fmt::format("block {}", b + 1));
  }
}
// ---- format detection ------------------------------------------------------------------------

bool looks_like_text(const std::string& bytes) {
  const std::size_t n = std::min<std::size_t>(bytes.size(), 65536);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if ((c < 0x20 && !is_space(static_cast<char>(c))) || c >= 0x7f) return false;
  }
  return true;
}

enum class Layout { Ascii, Fortran, CStream };

Layout detect_layout(const std::string& path, const std::string& bytes) {
  if (bytes.empty()) fail("{}: empty file, expected a Plot3D grid", path);
  if (looks_like_text(bytes)) return Layout::Ascii;
  if (bytes.size() < 16) fail("{}: only {} bytes: too short for a binary Plot3D grid", path, bytes.size());
  const auto m0 = get<std::uint32_t>(bytes, 0);
  const auto m8 = get<std::uint32_t>(bytes, 8);
  // Fortran: [4][nblocks][4][12*nblocks]...; the third marker rules out a C stream that happens
  // to start with nblocks = 4 and nj = 4.
  if (m0 == 4 && m8 == 4 && get<std::uint32_t>(bytes, 12) == 12 * get<std::uint32_t>(bytes, 4)) return Layout::Fortran;
  if (byte_swap(m0) == 4 && byte_swap(m8) == 4)
    fail(
        "{}: big-endian (byte-swapped) Fortran records: only little-endian Plot3D files are supported; "
        "convert the file (e.g. write it with gfortran -fconvert=little-endian)",
        path);
  if (m0 == 12 && bytes.size() >= 20 && get<std::uint32_t>(bytes, 16) == 12)
    fail("{}: single-block Fortran Plot3D file (no block-count record): only multiblock files are supported", path);
  const auto nblocks = static_cast<std::int32_t>(m0);
  if (nblocks < 1 || nblocks > kMaxBlocks) {
    const auto swapped = static_cast<std::int32_t>(byte_swap(m0));
    if (swapped >= 1 && swapped <= kMaxBlocks)
      fail("{}: big-endian (byte-swapped) C-stream file: only little-endian Plot3D files are supported", path);
    fail(
        "{}: not a Plot3D grid: binary file, but its first integer {} is neither a Fortran record marker "
        "nor a plausible block count",
        path, nblocks);
  }
  return Layout::CStream;
}

std::string read_whole_file(const std::string& path) {
  const std::uintmax_t size = check_input_file(path, "Plot3D grid", kMaxGridInputBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("{}: cannot open Plot3D grid: {}", path, std::strerror(errno));
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (!in) fail("{}: read error: {}", path, std::strerror(errno));
  return bytes;
}

}  // namespace

Plot3dFormat parse_plot3d_format(const std::string& s) {
  if (s == "ascii") return Plot3dFormat::Ascii;
  if (s == "binary") return Plot3dFormat::FortranBinary;
  if (s == "cbinary") return Plot3dFormat::CBinary;
  fail("unknown Plot3D format '{}' (accepted: ascii, binary, cbinary)", s);
}

void write_plot3d(const std::string& path, const MultiBlockGrid& g, Plot3dFormat fmt) {
  if (g.blocks.empty()) fail("{}: cannot write a Plot3D grid with no blocks", path);
  if (fmt == Plot3dFormat::Ascii) {
    write_file_atomically(path, [&](std::ostream& os) { write_ascii(os, g); });
    return;
  }
  write_file_atomically(
      path, [&](std::ostream& os) { write_binary(os, path, g, fmt == Plot3dFormat::FortranBinary); }, true);
}

MultiBlockGrid read_plot3d(const std::string& path) {
  const std::string bytes = read_whole_file(path);
  switch (detect_layout(path, bytes)) {
    case Layout::Ascii:
      return read_ascii(path, bytes);
    case Layout::Fortran:
      return read_fortran(path, bytes);
    case Layout::CStream:
      return read_cstream(path, bytes);
  }
  fail("{}: unrecognised Plot3D layout", path);
}

}  // namespace aerohopf::grid
