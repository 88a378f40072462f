#pragma once
// Running a CLI11 App with the program's error conventions: one line on stderr and
// exit status 2 for bad input (flags, scenes), 1 for a run that failed, 0 otherwise.

#include <CLI/CLI.hpp>

namespace syncseg::tools {

/// Parse and run `app` (the subcommand callbacks do the work); returns the exit status.
int run_app(CLI::App& app, int argc, const char* const* argv);

}  // namespace syncseg::tools
