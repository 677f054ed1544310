// aerohopf command line: the grid, steady, modes, hopf, trace, transient and verify subcommands.
// Errors print one line and exit with code 2.
#include <malloc.h>
#include <spdlog/spdlog.h>

#include <filesystem>

#include "aerohopf/core/error.hpp"
#include "aerohopf/core/resources.hpp"
#include "commands.hpp"

namespace aerohopf::app {

void add_case_args(CLI::App& cmd, CaseArgs& args) {
  cmd.add_option("case", args.case_file, "Case file (TOML)")->required()->check(CLI::ExistingFile);
  cmd.add_option("--out,-o", args.out_dir, "Output directory (default: out/<case name>)");
  cmd.add_option("--set,-s", args.overrides, "Override a case key, e.g. --set grid.preset=tiny (repeatable)")
      ->take_all();
}

std::string output_dir(const CaseArgs& args) {
  if (!args.out_dir.empty()) return args.out_dir;
  return (std::filesystem::path("out") / std::filesystem::path(args.case_file).stem()).string();
}

const std::vector<std::string>& known_case_tables() {
  static const std::vector<std::string> tables{"case",        "grid", "flow",  "steady",    "structure", "pitch_plunge",
                                               "aeroelastic", "hopf", "trace", "transient", "verify"};
  return tables;
}

CaseFile load_case(const CaseArgs& args) {
  CaseFile cf = CaseFile::load(args.case_file, args.overrides);
  cf.check_top_level(known_case_tables());
  return cf;
}

}  // namespace aerohopf::app

int main(int argc, char** argv) {
  // Blocks of 1 MiB and more (vectors of a state, Jacobians, Krylov bases) are mapped on their
  // own and go back to the system when freed. glibc's default raises this threshold to the
  // largest block freed so far (up to 32 MiB), after which such blocks come from the heap and
  // freed ones stay resident: 20-30 MB of the Hopf stage's peak on AGARD coarse.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  CLI::App app{"aerohopf: flutter boundaries of wings as Hopf bifurcations of the coupled Euler-structure "
               "system.\nRun `aerohopf <command> --help` for a command's options."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "aerohopf 0.1.0");
  bool quiet = false, verbose = false;
  app.add_flag("--quiet,-q", quiet, "Only warnings and errors");
  app.add_flag("--verbose,-v", verbose, "Debug output");
  std::vector<aerohopf::app::Command> commands{aerohopf::app::register_grid_command(app),
                                                aerohopf::app::register_steady_command(app),
                                                aerohopf::app::register_modes_command(app),
                                                aerohopf::app::register_hopf_command(app),
                                                aerohopf::app::register_trace_command(app),
                                                aerohopf::app::register_transient_command(app),
                                                aerohopf::app::register_verify_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  spdlog::set_level(quiet ? spdlog::level::warn : verbose ? spdlog::level::debug : spdlog::level::info);
  if (verbose) {
    aerohopf::set_memory_probe([](const char* where) {
      spdlog::debug("memory at {}: resident {:.1f} MiB, phase peak {:.1f} MiB", where, aerohopf::current_rss_mb(),
                    aerohopf::phase_peak_rss_mb());
    });
  }
  try {
    for (const auto& c : commands)
      if (c.cli->parsed()) c.run();
  } catch (const aerohopf::Error& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("internal error: {}", e.what());
    return 3;
  }
  return 0;
}
