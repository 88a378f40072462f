#include "syncseg/tools/io/run_info.hpp"

#include <chrono>
#include <ctime>
#include <filesystem>

#include <fmt/format.h>

#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/cli/version.hpp"

namespace syncseg::tools {

std::string program_version() {
  const std::string git = SYNCSEG_GIT_DESCRIBE;
  return git.empty() ? std::string(SYNCSEG_VERSION) : fmt::format("{} (git {})", SYNCSEG_VERSION, git);
}

Invocation Invocation::from_argv(int argc, const char* const* argv) {
  Invocation inv;
  for (int i = 0; i < argc; ++i) inv.arguments.emplace_back(argv[i]);
  return inv;
}

std::string Invocation::command_line() const {
  std::vector<std::string> quoted;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    // The program by its name, not the build directory it happens to live in.
    const std::string word = i == 0 ? std::filesystem::path(arguments[i]).filename().string() : arguments[i];
    quoted.push_back(shell_quote(word));
  }
  return join(quoted, " ");
}

std::string utc_timestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

Metadata run_metadata(const Invocation& invocation, const std::string& scene_file) {
  return {
      {"program", "syncseg " + program_version(), ""},
      {"command", invocation.command_line(), ""},
      {"scene", scene_file.empty() ? "none (flags and defaults)" : scene_file, ""},
      {"date", utc_timestamp(), ""},
      {"units", "lengths in bead diameters; time in the unit where g = 980 (seconds for 1 cm beads); "
                "phases in radians, plate displacement Gamma sin(phase)", ""},
  };
}

}  // namespace syncseg::tools
