// syncseg: the project's one command-line program. It only builds the App; every
// subcommand lives in its own file of the syncseg_tools library.

#include <CLI/CLI.hpp>

#include "syncseg/tools/cli/cli.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/io/run_info.hpp"

int main(int argc, char** argv) {
  using namespace syncseg::tools;
  const Invocation invocation = Invocation::from_argv(argc, argv);
  CLI::App app{"syncseg: phase synchronization and segregation in a vibrated granular bilayer.\n"
               "Units: lengths in bead diameters, time in the unit where g = 980 (s for 1 cm beads).",
               "syncseg"};
  app.set_version_flag("--version", "syncseg " + program_version());
  app.require_subcommand(1);
  register_bounce(app, invocation);
  register_window(app, invocation);
  register_orbit(app, invocation);
  register_windows_map(app, invocation);
  register_fig3(app, invocation);
  register_simulate(app, invocation);
  register_phase_diagram(app, invocation);
  register_bench(app, invocation);
  register_report(app, invocation);
  return run_app(app, argc, argv);
}
