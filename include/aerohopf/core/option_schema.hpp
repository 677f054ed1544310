#pragma once
// The option schema: every case-file key described once, next to the module that reads it, with
// its type, default, range or accepted values, unit and a one-line help. Section (case_file.hpp)
// reads values through it, so a key's default and range exist in one place; `aerohopf keys`
// prints it and docs/case_file.md is generated from it.
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace aerohopf {

enum class KeyType { number, integer, boolean, string, choice, numbers, path };

/// One key of a table. Built with number(), integer(), ... and the chained setters below.
struct KeySpec {
  std::string name;
  KeyType type = KeyType::number;
  double value = 0.0;          ///< the default of a number, integer or boolean
  std::string text;            ///< the default of a string, choice or path
  std::vector<double> values;  ///< the default of an array of numbers
  double min = -1e300, max = 1e300;
  std::vector<std::string> choices;
  std::string unit;
  std::string help;
  /// Non-empty: the default depends on other keys or on the machine, and the reader passes it;
  /// this text says what it is ("by preset", "the machine's cores, at most 2").
  std::string computed;
  /// Non-empty: the key belongs to one variant of the table (a group's name, e.g. "agard445").
  std::string group;
  /// A former name: a case file that still uses it is told this key's name.
  std::string former_name;

  KeySpec& range(double lo, double hi) {
    min = lo;
    max = hi;
    return *this;
  }
  KeySpec& in(std::string u) {
    unit = std::move(u);
    return *this;
  }
  KeySpec& computed_default(std::string what) {
    computed = std::move(what);
    return *this;
  }
  KeySpec& only(std::string g) {
    group = std::move(g);
    return *this;
  }
  KeySpec& was(std::string old) {
    former_name = std::move(old);
    return *this;
  }
};

KeySpec number(std::string name, double def, std::string help);
KeySpec integer(std::string name, int def, std::string help);
KeySpec boolean(std::string name, bool def, std::string help);
KeySpec text(std::string name, std::string def, std::string help);
KeySpec choice(std::string name, std::string def, std::vector<std::string> choices, std::string help);
KeySpec numbers(std::string name, std::vector<double> def, std::string help);
/// A path, resolved against the case file's folder; empty by default.
KeySpec path(std::string name, std::string help);

/// A variant of a table whose keys are read only in it (the grid's generators).
struct KeyGroup {
  std::string name;     ///< matches KeySpec::group
  std::string heading;  ///< the subsection's heading in docs/case_file.md
  std::string doc;      ///< markdown before the group's keys
};

/// One top-level table of a case file, written as one initializer next to its reader:
/// `static const TableSchema t{"flow", "doc", {number(...), ...}};`.
struct TableSchema {
  TableSchema(std::string table_name, std::string table_doc, std::vector<KeySpec> table_keys,
              std::vector<KeyGroup> table_groups = {}, std::string table_notes = {})
      : name(std::move(table_name)),
        doc(std::move(table_doc)),
        keys(std::move(table_keys)),
        groups(std::move(table_groups)),
        notes(std::move(table_notes)) {}

  std::string name;
  std::string doc;  ///< markdown before the table's keys
  std::vector<KeySpec> keys;
  std::vector<KeyGroup> groups;
  std::string notes;  ///< markdown after every key

  /// The key `name` of `group` (or of no group); throws std::logic_error (a reader asking for a
  /// key it never described).
  const KeySpec& key(std::string_view name, std::string_view group = {}) const;
  /// The key whose former name is `name`, or nullptr.
  const KeySpec* renamed(std::string_view name) const;
};

/// The lists one after another: a table's keys with lists made elsewhere among them (the
/// multigrid keys of [steady] and [hopf], the O-grid keys of [grid]).
std::vector<KeySpec> concat(std::initializer_list<std::vector<KeySpec>> lists);

/// "number, 0 to 1", "integer, at least 2", "`osher` | `roe`", ... (the type column).
std::string type_text(const KeySpec& k);
/// The default as docs and `aerohopf keys` print it.
std::string default_text(const KeySpec& k);
/// A number as the docs print it: shortest round-trip form.
std::string number_text(double v);

/// The tables as markdown: `preamble`, then per table a heading, its doc, the key tables (one per
/// group) and its notes. docs/case_file.md is this text.
std::string schema_markdown(const std::vector<const TableSchema*>& tables, std::string_view preamble);
/// One table for a terminal: each key with its type, default, unit and help.
std::string schema_text(const TableSchema& table);

}  // namespace aerohopf
