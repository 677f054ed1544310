// Readers for Tecplot-zone and CSV mode files and the CSV writer. Parsing is line by line so
// that every error names the file and the line; values are converted to SI on reading.
#include "aerohopf/structure/mode_files.hpp"

#include "aerohopf/core/atomic_file.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/core/input_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <ostream>
#include <regex>
#include <sstream>
#include <utility>

namespace aerohopf::structure {

namespace {

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

/// Parses one double filling the whole token (strtod accepts Fortran-style "0.1E+01").
bool parse_double(const std::string& tok, double& v) {
  if (tok.empty()) return false;
  char* end = nullptr;
  v = std::strtod(tok.c_str(), &end);
  return end == tok.c_str() + tok.size() && std::isfinite(v);
}

/// Splits on `sep` (or on whitespace if sep == 0) and parses every token as a double.
bool parse_numbers(const std::string& line, char sep, std::vector<double>& out) {
  out.clear();
  std::vector<std::string> toks;
  if (sep == 0) {
    std::istringstream in(line);
    std::string t;
    while (in >> t) toks.push_back(t);
  } else {
    std::string t;
    std::istringstream in(line);
    while (std::getline(in, t, sep)) toks.push_back(trim(t));
    if (!line.empty() && line.back() == sep) toks.emplace_back();
  }
  for (const std::string& t : toks) {
    double v = 0;
    if (!parse_double(t, v)) return false;
    out.push_back(v);
  }
  return true;
}

/// The most points a mode file may declare (a structural model's surface has thousands).
constexpr double kMaxModePoints = 1e8;

std::ifstream open_or_fail(const std::string& path) {
  check_input_file(path, "mode file", kMaxTextInputBytes);
  std::ifstream in(path);
  AEROHOPF_CHECK(in.good(), "{}: cannot open mode file", path);
  return in;
}

/// The non-blank lines of a file, numbered from 1.
struct NonBlankLines {
  explicit NonBlankLines(std::ifstream file) : in(std::move(file)) {}
  std::ifstream in;
  std::string line;
  int lineno = 0;
  /// The next non-blank line into `line`; false at the end of the file.
  bool next() {
    while (std::getline(in, line)) {
      ++lineno;
      if (!trim(line).empty()) return true;
    }
    return false;
  }
};

/// The n rows 'x y z dx dy dz' of a Tecplot zone after its ZONE line: the mode shape. The first
/// zone's points become m.points; every later zone must repeat them.
std::vector<Eigen::Vector3d> read_tecplot_zone(const std::string& path, NonBlankLines& lines, std::size_t n,
                                               const ModeFileUnits& units, ModeSet& m) {
  const std::string& line = lines.line;
  const int& lineno = lines.lineno;
  const bool first = m.shapes.empty();
  std::vector<double> v;
  std::vector<Eigen::Vector3d> shape;
  shape.reserve(std::min<std::size_t>(n, 100000));  // grows with the rows read, not the count declared
  for (std::size_t p = 0; p < n; ++p) {
    AEROHOPF_CHECK(lines.next(), "{}:{}: end of file inside zone {} after {} of {} rows", path, lineno,
                   m.shapes.size() + 1, p, n);
    AEROHOPF_CHECK(parse_numbers(line, 0, v) && v.size() == 6, "{}:{}: expected 6 numbers 'x y z dx dy dz', got '{}'",
                   path, lineno, trim(line));
    const Eigen::Vector3d x = Eigen::Vector3d(v[0], v[1], v[2]) * units.length_m;
    if (first) {
      m.points.push_back(x);
    } else {
      AEROHOPF_CHECK((x - m.points[p]).norm() <= 1e-6 * units.length_m * (1.0 + x.norm() / units.length_m),
                     "{}:{}: point {} differs from the same point of the first zone", path, lineno, p + 1);
    }
    shape.emplace_back(Eigen::Vector3d(v[3], v[4], v[5]) * units.length_m);
  }
  return shape;
}

/// A comment line t of a CSV mode file: '# frequencies_hz:', '# generalized_masses:' or '# grid:'
/// and its numbers into m (have_f, have_m: the first two seen); any other comment is skipped.
void read_csv_header(const std::string& path, int lineno, const std::string& t, ModeSet& m, bool& have_f,
                     bool& have_m) {
  const std::string body = trim(t.substr(1));
  const std::size_t colon = body.find(':');
  if (colon == std::string::npos) return;
  const std::string key = trim(body.substr(0, colon)), val = body.substr(colon + 1);
  if (key != "frequencies_hz" && key != "generalized_masses" && key != "grid") return;
  AEROHOPF_CHECK(m.points.empty(), "{}:{}: '# {}:' after the first data row (the header lines come first)", path,
                 lineno, key);
  std::vector<double> v;
  AEROHOPF_CHECK(parse_numbers(trim(val), 0, v), "{}:{}: '{}' must be followed by numbers, got '{}'", path, lineno, key,
                 trim(val));
  if (key == "frequencies_hz") {
    m.frequencies_hz = v;
    have_f = true;
  } else if (key == "generalized_masses") {
    m.generalized_masses = v;
    have_m = true;
  } else {
    AEROHOPF_CHECK(v.size() == 2 && v[0] >= 2 && v[1] >= 2 && v[0] <= kMaxModePoints && v[1] <= kMaxModePoints &&
                       v[0] * v[1] <= kMaxModePoints && v[0] == std::floor(v[0]) && v[1] == std::floor(v[1]),
                   "{}:{}: '# grid:' needs two integers >= 2 whose product is at most {}", path, lineno,
                   kMaxModePoints);
    // Clamped although checked: the conversion may be evaluated ahead of the check, and one out
    // of range raises the invalid-operation flag (a trap where floating-point traps are on).
    m.grid_ni = static_cast<int>(std::clamp(v[0], 0.0, kMaxModePoints));
    m.grid_nj = static_cast<int>(std::clamp(v[1], 0.0, kMaxModePoints));
  }
}

}  // namespace

ModeSet read_tecplot_modes(const std::string& path, const ModeFileUnits& units,
                           const std::vector<double>& frequencies_hz, double generalized_mass) {
  AEROHOPF_CHECK(units.length_m > 0 && units.mass_kg > 0, "{}: unit scales must be positive", path);
  AEROHOPF_CHECK(generalized_mass > 0, "{}: generalized mass {} must be positive", path, generalized_mass);
  NonBlankLines lines(open_or_fail(path));
  const std::string& line = lines.line;
  const int& lineno = lines.lineno;
  AEROHOPF_CHECK(lines.next(), "{}: empty file", path);  // title
  AEROHOPF_CHECK(lines.next(), "{}:{}: missing the point-count line", path, lineno + 1);
  double count = 0;
  AEROHOPF_CHECK(parse_double(trim(line), count) && count >= 1 && count <= kMaxModePoints && count == std::floor(count),
                 "{}:{}: expected the point count (1 to {}), got '{}'", path, lineno, kMaxModePoints, trim(line));
  const std::size_t n = static_cast<std::size_t>(std::clamp(count, 0.0, kMaxModePoints));  // as for '# grid:' below
  const std::regex zone_re(R"(^\s*ZONE\b.*\bI\s*=\s*(\d+)\s*,?\s*J\s*=\s*(\d+))", std::regex::icase);
  ModeSet m;
  while (lines.next()) {
    std::smatch z;
    AEROHOPF_CHECK(std::regex_search(line, z, zone_re), "{}:{}: expected 'ZONE I = .. J = ..', got '{}'", path, lineno,
                   trim(line));
    AEROHOPF_CHECK(z[1].length() <= 9 && z[2].length() <= 9, "{}:{}: zone dimensions {} x {} are implausibly large",
                   path, lineno, z[1].str(), z[2].str());
    const int ni = std::stoi(z[1].str()), nj = std::stoi(z[2].str());
    AEROHOPF_CHECK(static_cast<std::size_t>(ni) * static_cast<std::size_t>(nj) == n,
                   "{}:{}: zone of {} x {} points, but the file declares {} points", path, lineno, ni, nj, n);
    const bool first = m.shapes.empty();
    if (first) {
      m.grid_ni = ni;
      m.grid_nj = nj;
    }
    AEROHOPF_CHECK(ni == m.grid_ni && nj == m.grid_nj, "{}:{}: zone is {} x {}, the first zone was {} x {}", path,
                   lineno, ni, nj, m.grid_ni, m.grid_nj);
    m.shapes.push_back(read_tecplot_zone(path, lines, n, units, m));
  }
  AEROHOPF_CHECK(!m.shapes.empty(), "{}: no ZONE found", path);
  // Zones beyond the frequencies given (Yates' file has an in-plane sixth mode) are dropped.
  if (!frequencies_hz.empty() && frequencies_hz.size() < m.shapes.size()) m.shapes.resize(frequencies_hz.size());
  m.frequencies_hz = frequencies_hz;
  m.generalized_masses.assign(m.shapes.size(), generalized_mass * units.mass_kg * units.length_m * units.length_m);
  check_mode_set(m, path.c_str());
  return m;
}

ModeSet read_csv_modes(const std::string& path) {
  std::ifstream in = open_or_fail(path);
  ModeSet m;
  bool have_f = false, have_m = false;
  int lineno = 0, first_row = 0;
  std::string line;
  std::vector<double> v;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      read_csv_header(path, lineno, t, m, have_f, have_m);
      continue;
    }
    AEROHOPF_CHECK(have_f && have_m, "{}:{}: data before the '# frequencies_hz:' and '# generalized_masses:' lines",
                   path, lineno);
    const std::size_t n_modes = m.frequencies_hz.size();
    AEROHOPF_CHECK(n_modes >= 1 && m.generalized_masses.size() == n_modes,
                   "{}:{}: {} frequencies but {} generalized masses", path, lineno, n_modes,
                   m.generalized_masses.size());
    AEROHOPF_CHECK(parse_numbers(t, ',', v) && v.size() == 3 + 3 * n_modes,
                   "{}:{}: expected {} comma-separated numbers (x,y,z then dx,dy,dz for {} modes), got '{}'", path,
                   lineno, 3 + 3 * n_modes, n_modes, t);
    if (m.shapes.empty()) {
      m.shapes.resize(n_modes);
      first_row = lineno;
    }
    m.points.emplace_back(v[0], v[1], v[2]);
    for (std::size_t k = 0; k < n_modes; ++k) m.shapes[k].emplace_back(v[3 + 3 * k], v[4 + 3 * k], v[5 + 3 * k]);
  }
  AEROHOPF_CHECK(!m.points.empty(), "{}: no data rows", path);
  AEROHOPF_CHECK(
      m.grid_ni == 0 || static_cast<std::size_t>(m.grid_ni) * static_cast<std::size_t>(m.grid_nj) == m.points.size(),
      "{}:{}: '# grid: {} {}' does not match the {} rows", path, first_row, m.grid_ni, m.grid_nj, m.points.size());
  check_mode_set(m, path.c_str());
  return m;
}

void write_csv_modes(const std::string& path, const ModeSet& modes) {
  check_mode_set(modes, path.c_str());
  AEROHOPF_CHECK(modes.frequencies_hz.size() == modes.shapes.size(),
                 "{}: the CSV format needs one frequency per mode ({} for {} modes)", path, modes.frequencies_hz.size(),
                 modes.shapes.size());
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# aerohopf mode file (docs/mode_file.md): SI units, shapes in m per unit q\n";
    out << "# frequencies_hz:";
    for (double f : modes.frequencies_hz) out << fmt::format(" {:.17g}", f);
    out << "\n# generalized_masses:";
    for (double g : modes.generalized_masses) out << fmt::format(" {:.17g}", g);
    out << "\n";
    if (modes.structured()) out << fmt::format("# grid: {} {}\n", modes.grid_ni, modes.grid_nj);
    out << "# x,y,z";
    for (int k = 1; k <= modes.num_modes(); ++k) out << fmt::format(",dx{0},dy{0},dz{0}", k);
    out << "\n";
    for (std::size_t p = 0; p < modes.points.size(); ++p) {
      const Eigen::Vector3d& x = modes.points[p];
      out << fmt::format("{:.17g},{:.17g},{:.17g}", x(0), x(1), x(2));
      for (const auto& s : modes.shapes) out << fmt::format(",{:.17g},{:.17g},{:.17g}", s[p](0), s[p](1), s[p](2));
      out << "\n";
    }
  });
}

}  // namespace aerohopf::structure
