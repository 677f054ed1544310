#include "aerohopf/core/option_schema.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace aerohopf {

namespace {

constexpr double kNoBound = 1e300;

KeySpec make(std::string name, KeyType type, std::string help) {
  KeySpec k;
  k.name = std::move(name);
  k.type = type;
  k.help = std::move(help);
  return k;
}

std::string join(const std::vector<std::string>& v, std::string_view sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : std::string(sep)) + x;
  return s;
}

/// ", 0 to 1", ", at least 2", ", at most 5" or "" for an unbounded key.
std::string range_text(const KeySpec& k) {
  const bool lo = k.min > -kNoBound, hi = k.max < kNoBound;
  if (lo && hi) return fmt::format(", {} to {}", number_text(k.min), number_text(k.max));
  if (lo) return fmt::format(", at least {}", number_text(k.min));
  if (hi) return fmt::format(", at most {}", number_text(k.max));
  return "";
}

/// `|` escaped for a markdown table cell.
std::string cell(std::string_view s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string code(std::string_view s) { return fmt::format("`{}`", s); }

/// The type column: `markdown` quotes choices as code.
std::string type_column(const KeySpec& k, bool markdown) {
  if (k.type == KeyType::choice) {
    std::vector<std::string> c;
    for (const auto& x : k.choices) c.push_back(markdown ? code(x) : x);
    return join(c, " | ");
  }
  return type_text(k);
}

std::string default_column(const KeySpec& k, bool markdown) {
  std::string d = default_text(k);
  if (!k.computed.empty() || d.empty()) return d;
  return markdown ? code(d) : d;
}

void key_table(std::string& out, const TableSchema& t, const std::string& group) {
  bool units = false;
  for (const auto& k : t.keys) units = units || (k.group == group && !k.unit.empty());
  out += units ? "| key | type | default | unit | meaning |\n|---|---|---|---|---|\n"
               : "| key | type | default | meaning |\n|---|---|---|---|\n";
  for (const auto& k : t.keys) {
    if (k.group != group) continue;
    out += fmt::format("| {} | {} | {} |", code(k.name), cell(type_column(k, true)), cell(default_column(k, true)));
    if (units) out += fmt::format(" {} |", cell(k.unit));
    out += fmt::format(" {} |\n", cell(k.help));
  }
}

void paragraph(std::string& out, const std::string& md) {
  if (md.empty()) return;
  out += md;
  if (md.back() != '\n') out += '\n';
  out += '\n';
}

}  // namespace

KeySpec number(std::string name, double def, std::string help) {
  KeySpec k = make(std::move(name), KeyType::number, std::move(help));
  k.value = def;
  return k;
}

KeySpec integer(std::string name, int def, std::string help) {
  KeySpec k = make(std::move(name), KeyType::integer, std::move(help));
  k.value = def;
  k.min = -2147483647.0;
  k.max = 2147483647.0;
  return k;
}

KeySpec boolean(std::string name, bool def, std::string help) {
  KeySpec k = make(std::move(name), KeyType::boolean, std::move(help));
  k.value = def ? 1.0 : 0.0;
  return k;
}

KeySpec text(std::string name, std::string def, std::string help) {
  KeySpec k = make(std::move(name), KeyType::string, std::move(help));
  k.text = std::move(def);
  return k;
}

KeySpec choice(std::string name, std::string def, std::vector<std::string> choices, std::string help) {
  KeySpec k = make(std::move(name), KeyType::choice, std::move(help));
  k.text = std::move(def);
  k.choices = std::move(choices);
  return k;
}

KeySpec numbers(std::string name, std::vector<double> def, std::string help) {
  KeySpec k = make(std::move(name), KeyType::numbers, std::move(help));
  k.values = std::move(def);
  return k;
}

KeySpec path(std::string name, std::string help) { return make(std::move(name), KeyType::path, std::move(help)); }

std::vector<KeySpec> concat(std::initializer_list<std::vector<KeySpec>> lists) {
  std::vector<KeySpec> keys;
  for (const auto& l : lists) keys.insert(keys.end(), l.begin(), l.end());
  return keys;
}

const KeySpec& TableSchema::key(std::string_view key_name, std::string_view group) const {
  for (const auto& k : keys)
    if (k.name == key_name && k.group == group) return k;
  for (const auto& k : keys)
    if (k.name == key_name && k.group.empty()) return k;
  throw std::logic_error(fmt::format("key '{}.{}' is read but not in the option schema", name, key_name));
}

const KeySpec* TableSchema::renamed(std::string_view old) const {
  for (const auto& k : keys)
    if (!k.former_name.empty() && k.former_name == old) return &k;
  return nullptr;
}

std::string number_text(double v) {
  // Whole numbers below 10^6 in full; otherwise the shortest %g form that reads back as v.
  char buf[40];
  if (v > -1e6 && v < 1e6 && v == std::floor(v)) {  // range first: the cast of a larger v is undefined
    std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v));
    return buf;
  }
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  // 1e+10 -> 1e10, 1e-05 -> 1e-5
  if (const auto e = s.find('e'); e != std::string::npos) {
    std::string mant = s.substr(0, e), ex = s.substr(e + 1);
    const bool neg = !ex.empty() && ex[0] == '-';
    if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) ex.erase(0, 1);
    while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
    s = mant + "e" + (neg ? "-" : "") + ex;
  }
  return s;
}

std::string type_text(const KeySpec& k) {
  switch (k.type) {
    case KeyType::number:
      return "number" + range_text(k);
    case KeyType::integer: {
      const bool lo = k.min > -2147483647.0, hi = k.max < 2147483647.0;
      if (lo && hi) return fmt::format("integer, {} to {}", number_text(k.min), number_text(k.max));
      if (lo) return fmt::format("integer, at least {}", number_text(k.min));
      if (hi) return fmt::format("integer, at most {}", number_text(k.max));
      return "integer";
    }
    case KeyType::boolean:
      return "boolean";
    case KeyType::string:
      return "string";
    case KeyType::choice:
      return join(k.choices, " | ");
    case KeyType::numbers: {
      const std::string r = range_text(k);
      return r.empty() ? "array of numbers" : "array of numbers, each" + r.substr(1);
    }
    case KeyType::path:
      return "path";
  }
  return "";
}

std::string default_text(const KeySpec& k) {
  if (!k.computed.empty()) return k.computed;
  switch (k.type) {
    case KeyType::number:
      return number_text(k.value);
    case KeyType::integer:
      return fmt::format("{}", static_cast<long long>(k.value));
    case KeyType::boolean:
      return k.value != 0.0 ? "true" : "false";
    case KeyType::string:
    case KeyType::choice:
      return k.text.empty() ? "\"\"" : k.text;
    case KeyType::numbers: {
      std::vector<std::string> v;
      for (double x : k.values) v.push_back(number_text(x));
      return "[" + join(v, ", ") + "]";
    }
    case KeyType::path:
      return k.text;
  }
  return "";
}

std::string schema_markdown(const std::vector<const TableSchema*>& tables, std::string_view preamble) {
  std::string out(preamble);
  if (!out.empty() && out.back() != '\n') out += '\n';
  for (const TableSchema* t : tables) {
    while (!out.empty() && out.back() == '\n') out.pop_back();
    out += fmt::format("\n\n## `[{}]`\n\n", t->name);
    paragraph(out, t->doc);
    bool ungrouped = false;
    for (const auto& k : t->keys) ungrouped = ungrouped || k.group.empty();
    if (ungrouped) {
      key_table(out, *t, "");
      out += '\n';
    }
    for (const auto& g : t->groups) {
      out += fmt::format("### {}\n\n", g.heading);
      paragraph(out, g.doc);
      key_table(out, *t, g.name);
      out += '\n';
    }
    paragraph(out, t->notes);
  }
  while (out.size() > 1 && out[out.size() - 1] == '\n' && out[out.size() - 2] == '\n') out.pop_back();
  return out;
}

std::string schema_text(const TableSchema& t) {
  std::string out = fmt::format("[{}]\n", t.name);
  std::string group;
  for (const auto& k : t.keys) {
    if (k.group != group) {
      group = k.group;
      for (const auto& g : t.groups)
        if (g.name == group) out += fmt::format("  -- {}\n", g.heading);
    }
    const std::string unit = k.unit.empty() ? "" : " [" + k.unit + "]";
    out += fmt::format("  {} = {}{}   ({})\n      {}\n", k.name, default_column(k, false), unit, type_column(k, false),
                       k.help);
  }
  return out;
}

}  // namespace aerohopf
