#include "syncseg/tools/io/gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/io/file.hpp"

extern char** environ;

namespace syncseg::tools {

std::string gnuplot_string(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') out += '\'';
    if (c != '\n') out += c;
  }
  return out + "'";
}

std::pair<double, double> log_axis_range(double lo, double hi, double factor) {
  const double low = lo / factor, high = hi * factor;
  // Where the widening rounded away, double the range: even the smallest double doubles exactly.
  return {low, high > low ? high : 2.0 * low};
}

std::optional<std::filesystem::path> find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  for (const auto& dir : split(path, ':')) {
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / program;
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) return candidate;
  }
  return std::nullopt;
}

void run_gnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& script,
                 const std::filesystem::path& output, const std::filesystem::path& log) {
  const std::string program = gnuplot.string();
  const std::string assignment = "outfile=" + gnuplot_string(output.string());
  const std::string script_path = script.string();
  std::vector<char*> argv = {const_cast<char*>(program.c_str()), const_cast<char*>("-e"),
                             const_cast<char*>(assignment.c_str()), const_cast<char*>(script_path.c_str()), nullptr};

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw RunError(fmt::format("cannot run {}: {}", program, std::strerror(spawned)));

  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw RunError(fmt::format("waiting for {}: {}", program, std::strerror(errno)));

  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(output, ec);
  const auto cause = [&] {
    const auto why = write_failure_cause(output.parent_path().empty() ? "." : output.parent_path(), ec ? 0 : size);
    return why ? ": " + *why : std::string();
  };
  if (ok) {
    // gnuplot exits 0 although its image could not be written whole (a full disk): only the
    // file itself says whether it is.
    const auto defect = ec ? std::optional<std::string>("not written") : figure_defect(output);
    if (!defect) return;
    throw RunError(fmt::format("cannot write {}{} (gnuplot's image: {})", output.string(), cause(), *defect));
  }
  // gnuplot's first complaint, for a one-line message.
  std::string first;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.find_first_not_of(" \t^") != std::string::npos) {
      first = line;
      if (line.find("rror") != std::string::npos || line.find("line") != std::string::npos) break;
    }
  const std::string why =
      !WIFEXITED(status) ? "killed by a signal" : fmt::format("exit status {}", WEXITSTATUS(status));
  throw RunError(fmt::format("gnuplot failed ({}){}{}", why, first.empty() ? "" : ": " + first, cause()));
}

void render_figure(OutputBatch& batch, const std::filesystem::path& gnuplot, const std::string& base,
                   const std::string& script, bool keep_script) {
  const std::filesystem::path script_path = keep_script ? batch.stage(base + ".gp") : batch.scratch(base + ".gp");
  const std::filesystem::path png = batch.stage(base + ".png");
  write_file(script_path, script);
  run_gnuplot(gnuplot, script_path, png, batch.scratch(base + ".gnuplot.log"));
}

}  // namespace syncseg::tools
