// The multigrid keys of a case file: "multigrid", "ilu" and "auto" (the cycle from
// MultigridSettings::kAutoMinCells cells on), the default each stands for, and an unknown choice
// as a one-line error naming the key.
#include <gtest/gtest.h>

#include <string>

#include "aerohopf/core/case_file.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/flow/multigrid_levels.hpp"

namespace aerohopf::flow {
namespace {

/// Reads [hopf] against a schema whose keys take their defaults from `defaults`.
MultigridSettings read(const std::string& text, const MultigridSettings& defaults) {
  const TableSchema schema{
      "hopf", "",
      concat({multigrid_keys(defaults), {preconditioner_key("flow_preconditioner", defaults, "the choice")}})};
  return read_multigrid_settings(CaseFile::parse(text, "case.toml").section(schema), "flow_preconditioner");
}

TEST(MultigridSettings, AutoUsesTheCycleFromTheThresholdOn) {
  const MultigridSettings a = read("[hopf]\nflow_preconditioner = \"auto\"\n", MultigridSettings::off());
  EXPECT_TRUE(a.on);
  EXPECT_EQ(a.min_cells, MultigridSettings::kAutoMinCells);
  EXPECT_FALSE(a.used_for(MultigridSettings::kAutoMinCells - 1));
  EXPECT_TRUE(a.used_for(MultigridSettings::kAutoMinCells));
  const MultigridSettings m = read("[hopf]\nflow_preconditioner = \"multigrid\"\n", a);
  EXPECT_TRUE(m.used_for(1));
  const MultigridSettings i = read("[hopf]\nflow_preconditioner = \"ilu\"\n", a);
  EXPECT_FALSE(i.used_for(1000000));
}

TEST(MultigridSettings, AbsentKeyKeepsTheDefaultsChoiceAndCycle) {
  MultigridSettings automatic = MultigridSettings::shifted();
  automatic.min_cells = MultigridSettings::kAutoMinCells;
  const MultigridSettings d = read("[hopf]\nmultigrid_smoothing = 3\n", automatic);
  EXPECT_EQ(d.min_cells, MultigridSettings::kAutoMinCells);
  EXPECT_EQ(d.cycle.smoothing, 3);
  EXPECT_EQ(read("[hopf]\n", MultigridSettings::shifted()).min_cells, 0);
  EXPECT_FALSE(read("[hopf]\n", MultigridSettings::off()).on);
}

TEST(MultigridSettings, CoarseningIsPairwiseUnlessStructuredIsAsked) {
  EXPECT_EQ(read("[hopf]\n", MultigridSettings::shifted()).coarsening, MultigridSettings::Coarsening::Pairwise);
  EXPECT_EQ(read("[hopf]\nmultigrid_coarsening = \"structured\"\n", MultigridSettings::shifted()).coarsening,
            MultigridSettings::Coarsening::Structured);
  EXPECT_THROW(read("[hopf]\nmultigrid_coarsening = \"amg\"\n", MultigridSettings::shifted()), Error);
}

TEST(MultigridSettings, UnknownChoiceNamesTheKey) {
  try {
    read("[hopf]\nflow_preconditioner = \"amg\"\n", MultigridSettings::off());
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("flow_preconditioner"), std::string::npos) << what;
    EXPECT_NE(what.find("case.toml"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace aerohopf::flow
