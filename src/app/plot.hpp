#pragma once
// Plots through gnuplot (Debian's gnuplot-nox, installed by scripts/setup): a script is written
// next to its data and run; a missing or failing gnuplot is a warning, never a failed run (the
// CSV it plots is already written).
#include <string>

namespace aerohopf::app {

/// Writes `dir`/`name`.gp and runs gnuplot on it from `dir`, which should write `name`.png.
/// Returns whether gnuplot succeeded.
bool run_gnuplot(const std::string& dir, const std::string& name, const std::string& script);

}  // namespace aerohopf::app
