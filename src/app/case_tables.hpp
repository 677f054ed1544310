#pragma once
// Internal to the app: the [case] table and the list of every table a case file may hold. Each
// table's keys are described once in its schema (core/option_schema.hpp), next to its reader.
#include <string>
#include <vector>

#include "aerohopf/core/case_file.hpp"
#include "aerohopf/core/option_schema.hpp"

namespace aerohopf::app {

/// The [case] table's schema (the others are their modules').
const TableSchema& case_schema();
/// Every table a case file may hold, in the order of docs/case_file.md.
const std::vector<const TableSchema*>& case_schemas();

}  // namespace aerohopf::app
