#pragma once
// What every output header records about the run itself: the program version, the
// command line, the date and the units.

#include <string>
#include <vector>

#include "syncseg/tools/io/metadata.hpp"

namespace syncseg::tools {

/// "0.1.0" or "0.1.0 (git v0.1.0-3-gabc1234-dirty)".
std::string program_version();

/// How the program was started; handed to every subcommand when it is registered.
struct Invocation {
  std::vector<std::string> arguments;  ///< argv, program name first

  static Invocation from_argv(int argc, const char* const* argv);
  /// The command line, shell-quoted where needed ("syncseg bounce fig1.toml --gamma 0.12").
  std::string command_line() const;
};

/// The current UTC time, ISO 8601 ("2024-05-01T12:34:56Z").
std::string utc_timestamp();

/// program, command, scene (or "none"), date and the unit conventions.
Metadata run_metadata(const Invocation& invocation, const std::string& scene_file);

}  // namespace syncseg::tools
