// run_gnuplot: see plot.hpp.
#include "plot.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>

#include "aerohopf/core/atomic_file.hpp"

namespace aerohopf::app {

bool run_gnuplot(const std::string& dir, const std::string& name, const std::string& script) {
  const std::string gp = dir + "/" + name + ".gp";
  write_text_atomically(gp, "set terminal pngcairo size 1000,700 noenhanced\nset output '" + name + ".png'\n" + script);
  const std::string cmd = "cd '" + dir + "' && gnuplot '" + name + ".gp' > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    spdlog::warn("gnuplot failed or is missing: {} not written (the script is {})", name + ".png", gp);
    return false;
  }
  return true;
}

}  // namespace aerohopf::app
