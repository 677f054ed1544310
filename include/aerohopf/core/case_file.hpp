#pragma once
// Case files: TOML read with toml++, with `--set key=value` overrides. Each module reads its own
// table through a Section, which checks types and ranges and rejects unknown keys, naming the
// file, line, key and the accepted values.
#include <toml++/toml.h>

#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace aerohopf {

class Section;

/// A parsed case file plus command-line overrides.
class CaseFile {
 public:
  /// Parses `path`, then applies overrides of the form "table.key=value" (value in TOML syntax;
  /// a bare word is taken as a string). Throws aerohopf::Error naming file and line on bad TOML.
  static CaseFile load(const std::string& path, const std::vector<std::string>& overrides = {});
  /// Same from text; `name` is used in messages in place of a file name.
  static CaseFile parse(std::string_view text, const std::string& name,
                        const std::vector<std::string>& overrides = {});

  /// The table `[name]` (an empty section if absent).
  Section section(std::string_view name) const;
  /// Throws if the file has a top-level table or key not in `known`, or one of them is not a table.
  void check_top_level(const std::vector<std::string>& known) const;
  /// "file:line" (or the --set text) of a top-level key.
  std::string where(std::string_view key) const;
  /// Every value as "table.key" -> its TOML text, sorted by key (what a checkpoint's digest covers).
  std::map<std::string, std::string> flattened() const;
  /// Directory of the case file (relative paths inside it are resolved against it).
  const std::string& directory() const { return dir_; }
  const std::string& name() const { return name_; }
  const toml::table& root() const { return *root_; }

 private:
  void apply_override(const std::string& assignment);
  std::string name_;
  std::string dir_;
  std::shared_ptr<toml::table> root_;
  std::shared_ptr<std::map<std::string, std::string>> origins_;  ///< key -> "--set ..." text
};

/// A view of one table of a case file. Every get_* records the key as known; finish() rejects
/// any key in the table that was never asked for.
class Section {
 public:
  Section(const toml::table* table, std::string file, std::string prefix, std::string dir,
          std::shared_ptr<const std::map<std::string, std::string>> origins = nullptr);

  double get_double(std::string_view key, double def, double min = -1e300, double max = 1e300) const;
  int get_int(std::string_view key, int def, int min = -2147483647, int max = 2147483647) const;
  bool get_bool(std::string_view key, bool def) const;
  std::string get_string(std::string_view key, const std::string& def) const;
  /// A string restricted to `allowed`; the error lists the accepted values.
  std::string get_choice(std::string_view key, const std::string& def,
                         const std::vector<std::string>& allowed) const;
  /// An array of numbers, each in [min, max] (so always finite).
  std::vector<double> get_doubles(std::string_view key, const std::vector<double>& def, double min = -1e300,
                                  double max = 1e300) const;
  /// A path value, resolved relative to the case file's directory.
  std::string get_path(std::string_view key, const std::string& def) const;
  bool has(std::string_view key) const;
  /// Throws aerohopf::Error for the first key that no get_* asked for.
  void finish() const;
  /// "file:line" (or the --set text) of `key`, or of the table if the key is absent.
  std::string where(std::string_view key) const;
  std::string full_key(std::string_view key) const;

 private:
  const toml::node* node(std::string_view key) const;
  [[noreturn]] void type_error(std::string_view key, const char* expected) const;
  const toml::table* table_;
  std::string file_;
  std::string prefix_;
  std::string dir_;
  std::shared_ptr<const std::map<std::string, std::string>> origins_;
  mutable std::set<std::string, std::less<>> seen_;
};

}  // namespace aerohopf
