// The TOML boundary/connectivity file beside a Plot3D grid (format in docs/boundary_file.md).
// Indices are 1-based in the file (CGNS PointRange convention) and 0-based in memory. Reading
// is strict: every key is checked, and every message names the file and line, because these
// files are often written by hand or by other tools.
#include "aerohopf/grid/boundary_file.hpp"

#include <toml++/toml.h>

#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>

#include "aerohopf/core/atomic_file.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/core/input_file.hpp"

namespace aerohopf::grid {

namespace {

constexpr int kFormat = 1;

// ---- writing -------------------------------------------------------------------------------

/// A TOML basic string: quotes, backslashes and control characters escaped.
std::string toml_quote(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      q += '\\';
      q += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      q += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
    } else {
      q += c;
    }
  }
  return q + "\"";
}

std::string triple(const Ijk& p) { return fmt::format("[{}, {}, {}]", p[0], p[1], p[2]); }
std::string ijk1(const Ijk& p) { return triple(p + Ijk{1, 1, 1}); }
std::string range1(const PointRange& r) { return fmt::format("[{}, {}]", ijk1(r.begin), ijk1(r.end)); }

void write_patch(std::ostream& os, const Patch& p) {
  os << "\n[[block.patch]]\n";
  os << "type = " << toml_quote(bc_name(p.type)) << '\n';
  os << "range = " << range1(p.range) << '\n';
  if (p.type == BcType::Connection) {
    const auto& t = p.transform.code();
    os << "donor = " << p.donor_block + 1 << '\n';
    os << "donor_range = " << range1(p.donor_range) << '\n';
    os << fmt::format("transform = [{}, {}, {}]\n", t[0], t[1], t[2]);
  }
  if (!p.family.empty()) os << "family = " << toml_quote(p.family) << '\n';
}

// ---- reading -------------------------------------------------------------------------------

std::string where(const std::string& path, const toml::node& n) {
  const int line = static_cast<int>(n.source().begin.line);
  return line > 0 ? fmt::format("{}:{}", path, line) : path;
}

std::string join(std::initializer_list<const char*> keys) {
  std::string s;
  for (const char* k : keys) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

void check_keys(const std::string& path, const toml::table& t, std::initializer_list<const char*> accepted,
                const std::string& what) {
  for (const auto& [k, v] : t) {
    bool ok = false;
    for (const char* a : accepted) ok = ok || k.str() == a;
    if (!ok) fail("{}: unknown key '{}' in {}; accepted: {}", where(path, v), k.str(), what, join(accepted));
  }
}

const toml::node& require(const std::string& path, const toml::table& t, const char* key, const std::string& what) {
  const toml::node* n = t.get(key);
  if (n == nullptr) fail("{}: {} is missing the required key '{}'", where(path, t), what, key);
  return *n;
}

int to_int(const std::string& path, const toml::node& n, const std::string& what, int lo, int hi) {
  const auto v = n.value_exact<std::int64_t>();
  if (!v) fail("{}: {} must be an integer", where(path, n), what);
  if (*v < lo || *v > hi) fail("{}: {} = {} is out of range [{}, {}]", where(path, n), what, *v, lo, hi);
  return static_cast<int>(*v);
}

std::string to_string_value(const std::string& path, const toml::node& n, const std::string& what) {
  const auto v = n.value_exact<std::string>();
  if (!v) fail("{}: {} must be a string", where(path, n), what);
  return *v;
}

/// [a, b, c] of integers in [lo, hi] each (hi per direction when given).
Ijk to_triple(const std::string& path, const toml::node& n, const std::string& what, int lo, const Ijk& hi) {
  const toml::array* a = n.as_array();
  if (a == nullptr || a->size() != 3) fail("{}: {} must be an array of 3 integers", where(path, n), what);
  Ijk r{};
  for (int d = 0; d < 3; ++d)
    r[d] = to_int(path, *a->get(static_cast<std::size_t>(d)), fmt::format("{} {}", what, "ijk"[d]), lo, hi[d]);
  return r;
}

/// [[i, j, k], [i, j, k]], 1-based within the block's points; returned 0-based.
PointRange to_range(const std::string& path, const toml::node& n, const std::string& what, const Ijk& np) {
  const toml::array* a = n.as_array();
  if (a == nullptr || a->size() != 2)
    fail("{}: {} must be [[i, j, k], [i, j, k]] (begin and end points, 1-based)", where(path, n), what);
  PointRange r;
  r.begin = to_triple(path, *a->get(0), what + " begin", 1, np) - Ijk{1, 1, 1};
  r.end = to_triple(path, *a->get(1), what + " end", 1, np) - Ijk{1, 1, 1};
  return r;
}

/// Runs f, prefixing any aerohopf::Error it throws with a location.
template <class F>
auto at(const std::string& location, F f) {
  try {
    return f();
  } catch (const Error& e) {
    fail("{}: {}", location, e.what());
  }
}

Patch read_patch(const std::string& path, const toml::table& t, const std::string& what, const Block& blk,
                 const MultiBlockGrid& g) {
  Patch p;
  const toml::node& type = require(path, t, "type", what);
  p.type = at(where(path, type) + ": " + what, [&] { return parse_bc(to_string_value(path, type, what + " type")); });
  const std::string kind = fmt::format("{}, a {} patch", what, bc_name(p.type));
  if (p.type == BcType::Connection)
    check_keys(path, t, {"type", "range", "donor", "donor_range", "transform", "family"}, kind);
  else
    check_keys(path, t, {"type", "range", "family"}, kind);
  p.range = to_range(path, require(path, t, "range", what), what + " range", blk.n_points());
  if (const toml::node* f = t.get("family")) p.family = to_string_value(path, *f, what + " family");
  if (p.type != BcType::Connection) return p;
  const int nblocks = static_cast<int>(g.blocks.size());
  p.donor_block = to_int(path, require(path, t, "donor", what), what + " donor", 1, nblocks) - 1;
  const Block& donor = g.blocks[static_cast<std::size_t>(p.donor_block)];
  p.donor_range = to_range(path, require(path, t, "donor_range", what), what + " donor_range", donor.n_points());
  const toml::node& tn = require(path, t, "transform", what);
  const Ijk code = to_triple(path, tn, what + " transform", -3, {3, 3, 3});
  p.transform = at(where(path, tn) + ": " + what, [&] { return Transform(code); });
  const std::string bad = connection_orientation_error(p);  // here, where the line is known
  if (!bad.empty()) fail("{}: {}: {}", where(path, tn), what, bad);
  return p;
}

/// Reads one [[block]] table: checks its points against the grid's block, returns its patches.
std::vector<Patch> read_block(const std::string& path, const toml::table& t, int b, const MultiBlockGrid& g,
                              std::string& name) {
  const std::string what = fmt::format("block {}", b + 1);
  check_keys(path, t, {"name", "points", "patch"}, what);
  name = to_string_value(path, require(path, t, "name", what), what + " name");
  const Block& blk = g.blocks[static_cast<std::size_t>(b)];
  const toml::node& pn = require(path, t, "points", what);
  const int big = std::numeric_limits<int>::max();
  const Ijk np = to_triple(path, pn, what + " points", 2, {big, big, big});
  if (np != blk.n_points())
    fail("{}: {} '{}' has points = {} but the grid's block {} has {} x {} x {} points", where(path, pn), what, name,
         triple(np), b + 1, blk.n_points()[0], blk.n_points()[1], blk.n_points()[2]);
  std::vector<Patch> patches;
  const toml::node* list = t.get("patch");
  if (list == nullptr) return patches;  // check_topology reports the uncovered faces
  const toml::array* a = list->as_array();
  if (a == nullptr || !a->is_array_of_tables())
    fail("{}: {} patch must be a list of [[block.patch]] tables", where(path, *list), what);
  for (std::size_t i = 0; i < a->size(); ++i)
    patches.push_back(read_patch(path, *a->get(i)->as_table(), fmt::format("{} patch {}", what, i + 1), blk, g));
  return patches;
}

toml::table parse_toml(const std::string& path) {
  const std::string text = read_input_file(path, "boundary file");
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    fail("{}:{}: {}", path, e.source().begin.line, e.description());
  }
}

}  // namespace

void write_boundary_file(const std::string& path, const MultiBlockGrid& g) {
  write_file_atomically(path, [&](std::ostream& os) {
    os << "# aerohopf boundary file, format " << kFormat << '\n';
    os << "# Point indices are 1-based and inclusive (CGNS PointRange); see docs/boundary_file.md.\n";
    os << "format = " << kFormat << '\n';
    for (const auto& b : g.blocks) {
      os << "\n[[block]]\n";
      os << "name = " << toml_quote(b.name()) << '\n';
      os << "points = " << triple(b.n_points()) << '\n';
      for (const auto& p : b.patches()) write_patch(os, p);
    }
  });
}

void read_boundary_file(const std::string& path, MultiBlockGrid& g) {
  const toml::table root = parse_toml(path);
  check_keys(path, root, {"format", "block"}, "the top level");
  const toml::node& fn = require(path, root, "format", "the file");
  const int format = to_int(path, fn, "format", 0, std::numeric_limits<int>::max());
  if (format != kFormat)
    fail("{}: format = {} is not supported (this version reads format {})", where(path, fn), format, kFormat);
  const toml::node& list = require(path, root, "block", "the file");
  const toml::array* blocks = list.as_array();
  if (blocks == nullptr || !blocks->is_array_of_tables())
    fail("{}: block must be a list of [[block]] tables", where(path, list));
  if (blocks->size() != g.blocks.size())
    fail("{}: the file has {} [[block]] entries but the grid has {} blocks", where(path, list), blocks->size(),
         g.blocks.size());
  std::vector<std::string> names(g.blocks.size());
  std::vector<std::vector<Patch>> patches;
  for (std::size_t b = 0; b < g.blocks.size(); ++b)
    patches.push_back(read_block(path, *blocks->get(b)->as_table(), static_cast<int>(b), g, names[b]));
  // Swap the new names and patches in; swap back if the topology is wrong, so that a bad file
  // leaves the grid as it was.
  auto swap_in = [&] {
    for (std::size_t b = 0; b < g.blocks.size(); ++b) {
      std::swap(g.blocks[b].patches(), patches[b]);
      std::string old = g.blocks[b].name();
      g.blocks[b].set_name(std::move(names[b]));
      names[b] = std::move(old);
    }
  };
  swap_in();
  try {
    check_topology(g);
  } catch (const Error& e) {
    swap_in();
    // check_topology speaks in 0-based indices, while the file holds 1-based ones.
    fail("{}: {} (indices here are 0-based; add 1 for the file's)", path, e.what());
  }
}

}  // namespace aerohopf::grid
