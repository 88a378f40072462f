#include "syncseg/figure.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "syncseg/errors.hpp"
#include "syncseg/text.hpp"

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

namespace {

// Paper's Fig. 2: A dark, B grey; further species get distinct colours.
const char* species_colour(std::size_t s) {
  static const char* colours[] = {"#000000", "#8c8c8c", "#d62728", "#1f77b4", "#2ca02c", "#9467bd"};
  return colours[s % (sizeof colours / sizeof colours[0])];
}

}  // namespace

std::string altitude_plot_script(const AltitudePlot& plot, const std::string& default_output) {
  std::string s;
  s += "# syncseg altitude figure: bead-centre height z against time t, with both plates.\n";
  s += "# Redraw with: gnuplot this-script (or gnuplot -e \"outfile='x.png'\" this-script)\n";
  s += fmt::format("if (!exists(\"outfile\")) outfile = {}\n", gnuplot_string(default_output));
  s += fmt::format("set terminal pngcairo noenhanced size {},{} font 'Sans,11'\n", plot.width, plot.height);
  s += "set encoding utf8\nset output outfile\n";
  s += fmt::format("set title {}\n", gnuplot_string(plot.title));
  s += "set xlabel 't (time unit with g = 980: s for 1 cm beads)'\n";
  s += "set ylabel 'z, bead-centre height (bead diameters)'\n";
  s += fmt::format("set xrange [{}:{}]\n", format_number(plot.t_begin), format_number(plot.t_end));
  const double margin = 0.05 * (plot.room + 2.0 * plot.amplitude);
  s += fmt::format("set yrange [{}:{}]\n", format_number(-plot.amplitude - margin),
                   format_number(plot.room + plot.amplitude + margin));
  s += "set key outside right top\nset grid lc rgb '#dddddd'\nunset colorbox\n";
  s += "set palette defined (0 '#440154', 0.33 '#31688e', 0.66 '#35b779', 1 '#fde725')\n";
  s += fmt::format("Gamma = {}\nomega = {}\nH = {}\n", format_number(plot.amplitude), format_number(plot.omega),
                   format_number(plot.room));
  s += "bottom(t) = Gamma*sin(omega*t)\ntop(t) = H + Gamma*sin(omega*t)\n";
  // Enough samples for smooth plates: ~200 per period over the window.
  const double periods = (plot.t_end - plot.t_begin) * plot.omega / (2.0 * 3.14159265358979323846);
  s += fmt::format("set samples {}\n", std::clamp<long long>(static_cast<long long>(periods * 200.0), 500, 100000));

  for (std::size_t b = 0; b < plot.beads.size(); ++b) {
    s += fmt::format("$bead{} << EOD\n", b);
    for (const auto& [t, z] : plot.beads[b].points) s += format_number(t) + " " + format_number(z) + "\n";
    s += "EOD\n";
  }

  std::vector<std::string> clauses = {
      "bottom(x) with lines lw 3 lc rgb '#555555' title 'bottom plate (contact height)'",
      "top(x) with lines lw 3 lc rgb '#555555' dashtype 2 title 'top plate (contact height)'",
  };
  std::vector<bool> species_titled(plot.species_names.size(), false);
  const std::size_t n = plot.beads.size();
  for (std::size_t b = 0; b < n; ++b) {
    const std::size_t sp = plot.beads[b].species;
    const std::string name = sp < plot.species_names.size() ? plot.species_names[sp] : "?";
    std::string title = "notitle";
    if (sp < species_titled.size() && !species_titled[sp]) {
      species_titled[sp] = true;
      std::size_t count = 0;
      for (const auto& other : plot.beads) count += other.species == sp ? 1 : 0;
      title = "title " + gnuplot_string(fmt::format("{} ({} bead{})", name, count, count == 1 ? "" : "s"));
    }
    std::string colour;
    if (plot.colour_by_species)
      colour = fmt::format("lc rgb '{}'", species_colour(sp));
    else
      colour = fmt::format("lc palette frac {}", n > 1 ? format_number(double(b) / double(n - 1)) : "0");
    clauses.push_back(fmt::format("$bead{} using 1:2 with lines lw {} {} {}", b, plot.colour_by_species ? 2 : 1.5,
                                  colour, title));
  }
  s += "plot " + join(clauses, ", \\\n     ") + "\n";
  return s;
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
  const bool wrote = std::filesystem::exists(output, ec) && std::filesystem::file_size(output, ec) > 0;
  if (ok && wrote) return;
  // gnuplot's first complaint, for a one-line message.
  std::string first;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.find_first_not_of(" \t^") != std::string::npos) {
      first = line;
      if (line.find("rror") != std::string::npos || line.find("line") != std::string::npos) break;
    }
  const std::string why = !WIFEXITED(status) ? "killed by a signal"
                          : ok                ? "no image written"
                                              : fmt::format("exit status {}", WEXITSTATUS(status));
  throw RunError(fmt::format("gnuplot failed ({}){}", why, first.empty() ? "" : ": " + first));
}

}  // namespace syncseg::tools
