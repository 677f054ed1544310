// Case-file reading through the option schema: defaults and ranges from the schema, types,
// unknown and renamed keys and --set overrides with file:line messages, groups of keys, readers
// that disagree with their schema, and the schema's markdown.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "aerohopf/core/case_file.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/core/option_schema.hpp"

using aerohopf::CaseFile;
using aerohopf::TableSchema;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const aerohopf::Error& e) {
    return e.what();
  }
  return "";
}

const TableSchema& test_schema() {
  static const TableSchema t{
      "t",
      "",
      {
          aerohopf::text("preset", "coarse", "a string"),
          aerohopf::integer("n", 1, "an integer").range(0, 10),
          aerohopf::number("x", 0.5, "a number").range(0.0, 10.0).in("m"),
          aerohopf::choice("flux", "osher", {"osher", "roe"}, "a choice"),
          aerohopf::numbers("list", {1.0, 2.0}, "numbers").range(0.0, 5.0),
          aerohopf::number("computed", 0.0, "a computed default").computed_default("by preset"),
          aerohopf::integer("dim", 30, "a renamed key").range(2, 1000).was("restart"),
          aerohopf::number("size", 1.0, "in group a").only("a"),
          aerohopf::number("size", 2.0, "in group b").only("b"),
      },
      {{"a", "group a", ""}, {"b", "group b", "Group b's doc."}},
  };
  return t;
}

}  // namespace

TEST(CaseFile, ReadsValuesAndTheSchemasDefaults) {
  auto cf = CaseFile::parse("[t]\npreset = \"tiny\"\nn = 4\nx = 2\n", "case.toml");
  auto s = cf.section(test_schema());
  EXPECT_EQ(s.text("preset"), "tiny");
  EXPECT_EQ(s.integer("n"), 4);
  EXPECT_DOUBLE_EQ(s.number("x"), 2.0);  // integers read as numbers
  EXPECT_EQ(s.choice("flux"), "osher");  // absent: the schema's default
  EXPECT_EQ(s.numbers("list"), (std::vector<double>{1.0, 2.0}));
  EXPECT_DOUBLE_EQ(s.number("computed", 7.5), 7.5);
  EXPECT_NO_THROW(s.finish());
}

TEST(CaseFile, UnknownKeyNamesFileLineAndAcceptedKeys) {
  auto cf = CaseFile::parse("[t]\npreset = \"tiny\"\n\nbogus = 3\n", "case.toml");
  auto s = cf.section(test_schema());
  s.text("preset");
  const std::string msg = error_of([&] { s.finish(); });
  EXPECT_NE(msg.find("case.toml:4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("t.bogus"), std::string::npos) << msg;
  EXPECT_NE(msg.find("preset"), std::string::npos) << msg;
}

TEST(CaseFile, RenamedKeyIsNamedWithItsNewName) {
  auto cf = CaseFile::parse("[t]\n\nrestart = 20\n", "case.toml");
  auto s = cf.section(test_schema());
  EXPECT_EQ(s.integer("dim"), 30);
  const std::string msg = error_of([&] { s.finish(); });
  EXPECT_NE(msg.find("case.toml:3: key 't.restart' is now called 't.dim'"), std::string::npos) << msg;
}

TEST(CaseFile, RangeTypeAndChoiceErrorsUseTheSchemasRange) {
  auto cf = CaseFile::parse("[t]\nx = -0.5\npreset = 3\nflux = \"hllc\"\nn = 11\nlist = [1, 6]\n", "c.toml");
  auto s = cf.section(test_schema());
  const std::string range = error_of([&] { s.number("x"); });
  EXPECT_NE(range.find("c.toml:2: key 't.x' = -0.5 is out of range [0, 10]"), std::string::npos) << range;
  EXPECT_NE(error_of([&] { s.text("preset"); }).find("must be a string"), std::string::npos);
  const std::string m = error_of([&] { s.choice("flux"); });
  EXPECT_NE(m.find("osher, roe"), std::string::npos) << m;
  EXPECT_NE(error_of([&] { s.integer("n"); }).find("out of range [0, 10]"), std::string::npos);
  EXPECT_NE(error_of([&] { s.numbers("list"); }).find("element 2 = 6"), std::string::npos);
}

TEST(CaseFile, ReaderThatDisagreesWithItsSchemaIsALogicError) {
  auto cf = CaseFile::parse("[t]\n", "c.toml");
  auto s = cf.section(test_schema());
  EXPECT_THROW(s.number("undescribed"), std::logic_error);
  EXPECT_THROW(s.integer("x"), std::logic_error);        // described as a number
  EXPECT_THROW(s.number("computed"), std::logic_error);  // its default is the reader's
  EXPECT_THROW(s.number("x", 1.0), std::logic_error);    // its default is the schema's
}

TEST(CaseFile, GroupSelectsItsVariantOfAKey) {
  auto cf = CaseFile::parse("[t]\n", "c.toml");
  auto s = cf.section(test_schema());
  s.use_group("a");
  EXPECT_DOUBLE_EQ(s.number("size"), 1.0);
  s.use_group("b");
  EXPECT_DOUBLE_EQ(s.number("size"), 2.0);
  EXPECT_EQ(s.integer("n"), 1);  // ungrouped keys in every group
}

TEST(CaseFile, OverridesReplaceAndCreateKeys) {
  auto cf = CaseFile::parse("[t]\npreset = \"coarse\"\n", "c.toml", {"t.preset=tiny", "t.n=3", "t.x=0.96"});
  EXPECT_EQ(cf.section(test_schema()).text("preset"), "tiny");
  EXPECT_EQ(cf.section(test_schema()).integer("n"), 3);
  EXPECT_DOUBLE_EQ(cf.section(test_schema()).number("x"), 0.96);
  auto bad = CaseFile::parse("", "c.toml", {"t.bogus=1"});
  const std::string m = error_of([&] { bad.section(test_schema()).finish(); });
  EXPECT_NE(m.find("--set t.bogus=1"), std::string::npos) << m;
}

TEST(CaseFile, TopLevelCheckAndSyntaxError) {
  auto cf = CaseFile::parse("[gird]\nx = 1\n", "c.toml");
  EXPECT_NE(error_of([&] { cf.check_top_level({"grid"}); }).find("unknown table or key 'gird'"), std::string::npos);
  EXPECT_NE(error_of([] { CaseFile::parse("[grid\n", "c.toml"); }).find("c.toml:1"), std::string::npos);
}

TEST(OptionSchema, MarkdownHasOneRowPerKeyWithTypeDefaultUnitAndHelp) {
  const std::string md = aerohopf::schema_markdown({&test_schema()}, "# Title\n");
  EXPECT_EQ(md.rfind("# Title\n\n## `[t]`\n", 0), 0u) << md;
  EXPECT_NE(md.find("| `x` | number, 0 to 10 | `0.5` | m | a number |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `flux` | `osher` \\| `roe` | `osher` |  | a choice |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `list` | array of numbers, each 0 to 5 | `[1, 2]` |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `computed` | number | by preset |"), std::string::npos) << md;
  EXPECT_NE(md.find("### group b\n\nGroup b's doc.\n\n| key | type | default | meaning |\n|---|---|---|---|\n"
                    "| `size` | number | `2` | in group b |"),
            std::string::npos)
      << md;
}

TEST(OptionSchema, NumbersPrintInTheirShortestExactForm) {
  EXPECT_EQ(aerohopf::number_text(0.5), "0.5");
  EXPECT_EQ(aerohopf::number_text(1e10), "1e10");
  EXPECT_EQ(aerohopf::number_text(1e-4), "0.0001");
  EXPECT_EQ(aerohopf::number_text(1e-13), "1e-13");
  EXPECT_EQ(aerohopf::number_text(3.151e9), "3.151e9");
  EXPECT_EQ(aerohopf::number_text(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(aerohopf::number_text(100000), "100000");
  EXPECT_EQ(aerohopf::number_text(-1e300), "-1e300");  // the unbounded range's ends (the fuzzer's find)
  EXPECT_EQ(aerohopf::number_text(std::numeric_limits<double>::infinity()), "inf");
}
