#include "syncseg/tools/figures/altitude.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/io/gnuplot.hpp"

namespace syncseg::tools {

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

}  // namespace syncseg::tools
