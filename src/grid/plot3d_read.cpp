// The Plot3D readers of each layout (ASCII, Fortran unformatted, C stream) on the whole file in
// memory, so that every error can say how far the data went.
#include <algorithm>
#include <charconv>
#include <string_view>

#include "aerohopf/core/error.hpp"
#include "plot3d_detail.hpp"

namespace aerohopf::grid::detail {

namespace {

/// Throws unless every dimension is at least 2; blocks are numbered from 1 in messages.
void check_dims(const std::string& path, int b, const Ijk& n) {
  for (int d = 0; d < 3; ++d)
    if (n[d] < 2)
      fail("{}: block {}: dimensions {} x {} x {}: each must be at least 2 (only 3D grids are supported)", path, b + 1,
           n[0], n[1], n[2]);
  // Guards the allocation against garbage dimensions that happen to be positive.
  if (static_cast<double>(n[0]) * n[1] * n[2] > 1e11)
    fail("{}: block {}: dimensions {} x {} x {} are implausibly large", path, b + 1, n[0], n[1], n[2]);
}

std::size_t point_count(const Ijk& n) { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }

/// Fills a block from 3n values in Plot3D whole order: all x, then all y, then all z.
template <class Get>
void fill_block(Block& blk, Get value) {
  const std::size_t n = blk.point_count();
  auto& pts = blk.points();
  for (std::size_t c = 0; c < 3; ++c)
    for (std::size_t p = 0; p < n; ++p) pts[p][static_cast<Eigen::Index>(c)] = value(c * n + p);
}

// ---- reading: ASCII --------------------------------------------------------------------------

/// Whitespace-separated tokens with the line each came from.
class TextTokens {
 public:
  explicit TextTokens(std::string_view text) : text_(text) {}
  /// The next token, empty at the end of the text.
  std::string_view next() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    if (pos_ > start) token_line_ = line_;
    return text_.substr(start, pos_ - start);
  }
  /// Line of the last token read (at the end of the text: of the last token in it).
  int line() const { return token_line_; }
  std::size_t remaining() const { return text_.size() - pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

bool parse_int(std::string_view t, int& v) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool parse_double(std::string_view t, double& v) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  std::string fortran;  // Fortran writes exponents as 1.0D+00, which from_chars does not read
  if (t.find_first_of("dD") != std::string_view::npos) {
    fortran.assign(t);
    for (char& c : fortran)
      if (c == 'd' || c == 'D') c = 'e';
    t = fortran;
  }
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size();
}

std::vector<double> read_ascii_values(const std::string& path, TextTokens& in, int b, std::size_t n) {
  std::vector<double> v;
  v.reserve(std::min(3 * n, in.remaining() / 2 + 1));  // garbage dimensions must not allocate
  for (std::size_t i = 0; i < 3 * n; ++i) {
    const std::string_view t = in.next();
    if (t.empty()) fail("{}: truncated: block {} needs 3*{} values, file ends after {}", path, b + 1, n, i);
    double x = 0;
    if (!parse_double(t, x))
      fail("{}: line {}: expected a number (value {} of block {}), got '{}'", path, in.line(), i + 1, b + 1, t);
    v.push_back(x);
  }
  return v;
}

}  // namespace

MultiBlockGrid read_ascii(const std::string& path, const std::string& text) {
  TextTokens in(text);
  int nblocks = 0;
  std::string_view t = in.next();
  if (!parse_int(t, nblocks) || nblocks < 1)
    fail("{}: line {}: expected the number of blocks (a positive integer), got '{}'", path, in.line(), t);
  if (nblocks > kMaxBlocks) fail("{}: line {}: {} is not a plausible block count", path, in.line(), nblocks);
  std::vector<Ijk> dims(static_cast<std::size_t>(nblocks));
  for (int b = 0; b < nblocks; ++b) {
    for (int d = 0; d < 3; ++d) {
      t = in.next();
      if (!parse_int(t, dims[b][d]))
        fail("{}: line {}: expected 3 integers (ni nj nk) for block {}, got '{}'", path, in.line(), b + 1,
             t.empty() ? "end of file" : t);
    }
    check_dims(path, b, dims[b]);
  }
  MultiBlockGrid g;
  for (int b = 0; b < nblocks; ++b) {
    // Values first: the block is allocated only once the file has shown it holds the data.
    const std::vector<double> v = read_ascii_values(path, in, b, point_count(dims[b]));
    Block blk(fmt::format("block{}", b + 1), dims[b]);
    fill_block(blk, [&](std::size_t i) { return v[i]; });
    g.blocks.push_back(std::move(blk));
  }
  t = in.next();
  if (!t.empty())
    fail("{}: line {}: unexpected data '{}' after the last block (do the dimensions match the data?)", path, in.line(),
         t);
  return g;
}

namespace {

// ---- reading: binary -------------------------------------------------------------------------

/// A Fortran record: payload offset, length from its marker, and the bytes actually present.
struct Record {
  std::size_t begin = 0;
  std::size_t length = 0;
  std::size_t available = 0;
};

/// Reads the record at pos and advances pos past it. A record cut short by the end of the file
/// is returned with available < length so the caller can say what was missing.
Record read_record(const std::string& bytes, std::size_t& pos, const std::string& path, const std::string& what) {
  if (pos + 4 > bytes.size()) fail("{}: truncated: file ends before the record of {}", path, what);
  const auto len = get<std::int32_t>(bytes, pos);
  if (len < 0)
    fail(
        "{}: record of {} has the negative length marker {} (corrupt, or a >2 GiB record split into "
        "subrecords, which is not supported)",
        path, what, len);
  Record r{pos + 4, static_cast<std::size_t>(len), 0};
  r.available = std::min(r.length, bytes.size() - r.begin);
  if (r.available == r.length) {
    const std::size_t tail = r.begin + r.length;
    if (tail + 4 > bytes.size()) fail("{}: truncated: file ends in the end marker of the record of {}", path, what);
    if (get<std::int32_t>(bytes, tail) != len)
      fail("{}: record of {}: end marker {} does not match the start marker {} (corrupt file?)", path, what,
           get<std::int32_t>(bytes, tail), len);
  }
  pos = r.begin + r.length + 4;
  return r;
}

/// Reads the dimensions of nblocks blocks stored as 3*nblocks int32 from offset pos.
std::vector<Ijk> read_binary_dims(const std::string& path, const std::string& bytes, std::size_t pos, int nblocks) {
  std::vector<Ijk> dims(static_cast<std::size_t>(nblocks));
  for (int b = 0; b < nblocks; ++b) {
    for (int d = 0; d < 3; ++d) dims[b][d] = get<std::int32_t>(bytes, pos + 4 * (3 * static_cast<std::size_t>(b) + d));
    check_dims(path, b, dims[b]);
  }
  return dims;
}

/// Checks a block record's length: 3n float64, or 3n float32. Returns the value size.
std::size_t block_value_size(const std::string& path, int b, std::size_t n, std::size_t length) {
  if (length == 24 * n) return 8;
  if (length == 12 * n) return 4;
  if (length == 28 * n || length == 16 * n)
    fail("{}: block {} record holds IBLANK values, which are not supported (write the grid without IBLANK)", path,
         b + 1);
  fail("{}: block {} record has {} bytes, expected 3*{}*8 (double) or 3*{}*4 (single precision)", path, b + 1, length,
       n, n);
}
}  // namespace

MultiBlockGrid read_fortran(const std::string& path, const std::string& bytes) {
  std::size_t pos = 0;
  const Record head = read_record(bytes, pos, path, "the block count");
  if (head.length != 4) fail("{}: first record has {} bytes, expected 4 (the block count)", path, head.length);
  const auto nblocks = get<std::int32_t>(bytes, head.begin);
  if (nblocks < 1 || nblocks > kMaxBlocks) fail("{}: {} is not a plausible block count", path, nblocks);
  const Record dr = read_record(bytes, pos, path, "the block dimensions");
  const std::size_t nb = static_cast<std::size_t>(nblocks);
  if (dr.length != 12 * nb)
    fail("{}: dimension record has {} bytes, expected 12*{} (ni nj nk of {} blocks; 2D files are not supported)", path,
         dr.length, nb, nb);
  if (dr.available < dr.length)
    fail("{}: truncated: the dimension record needs {} bytes, file ends after {}", path, dr.length, dr.available);
  const std::vector<Ijk> dims = read_binary_dims(path, bytes, dr.begin, nblocks);
  MultiBlockGrid g;
  for (int b = 0; b < nblocks; ++b) {
    const std::size_t n = point_count(dims[b]);
    const Record r = read_record(bytes, pos, path, fmt::format("block {}", b + 1));
    const std::size_t vs = block_value_size(path, b, n, r.length);
    if (r.available < r.length)
      fail("{}: truncated: block {} needs 3*{} values, file ends after {}", path, b + 1, n, r.available / vs);
    Block blk(fmt::format("block{}", b + 1), dims[b]);  // only now: garbage dimensions must not allocate
    if (vs == 8)
      fill_block(blk, [&](std::size_t i) { return get<double>(bytes, r.begin + 8 * i); });
    else
      fill_block(blk, [&](std::size_t i) { return static_cast<double>(get<float>(bytes, r.begin + 4 * i)); });
    g.blocks.push_back(std::move(blk));
  }
  if (pos != bytes.size()) fail("{}: {} unexpected bytes after the last block", path, bytes.size() - pos);
  return g;
}

MultiBlockGrid read_cstream(const std::string& path, const std::string& bytes) {
  const auto nblocks = get<std::int32_t>(bytes, 0);  // the caller checked it is plausible
  const std::size_t nb = static_cast<std::size_t>(nblocks);
  if (bytes.size() < 4 + 12 * nb)
    fail("{}: truncated: {} blocks need 3*{} dimension integers, file ends after {}", path, nb, nb,
         (bytes.size() - 4) / 4);
  const std::vector<Ijk> dims = read_binary_dims(path, bytes, 4, nblocks);
  std::size_t total = 0;
  for (const Ijk& n : dims) total += 3 * point_count(n);
  const std::size_t data_begin = 4 + 12 * nb;
  // A whole single-precision file cannot be told from a cut double one by its bytes alone
  // except by its exact size; say so rather than report a puzzling truncation.
  const char* hint = bytes.size() == data_begin + 4 * total
                         ? " (the size fits single precision, which is supported only in Fortran files)"
                         : "";
  MultiBlockGrid g;
  std::size_t pos = data_begin;
  for (int b = 0; b < nblocks; ++b) {
    const std::size_t n = point_count(dims[b]);
    if (bytes.size() - pos < 24 * n)
      fail("{}: truncated: block {} needs 3*{} values, file ends after {}{}", path, b + 1, n, (bytes.size() - pos) / 8,
           hint);
    Block blk(fmt::format("block{}", b + 1), dims[b]);  // only now: garbage dimensions must not allocate
    fill_block(blk, [&](std::size_t i) { return get<double>(bytes, pos + 8 * i); });
    pos += 24 * n;
    g.blocks.push_back(std::move(blk));
  }
  if (pos != bytes.size()) fail("{}: {} unexpected bytes after the last block", path, bytes.size() - pos);
  return g;
}

}  // namespace aerohopf::grid::detail
