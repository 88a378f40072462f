// `syncseg report accuracy`: runs the work-precision sections (accuracy_*.cpp) and writes
// their CSVs and PNGs, all or nothing.

#include "syncseg/tools/commands/report/accuracy.hpp"

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>

#include <fmt/format.h>

#include "syncseg/core/params.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/gnuplot.hpp"
#include "syncseg/tools/io/run_info.hpp"

namespace syncseg::tools {
namespace {

using SectionRunner = SectionSummary (*)(const AccuracyOptions&, OutputBatch&);

struct Section {
  const char* name;
  SectionRunner run;
  const char* what;
};

const std::vector<Section>& sections() {
  static const std::vector<Section> all = {
      {"core_contact", run_core_contact, "first-contact time error against time per solve, over the tolerance"},
      {"core_engine", run_core_engine, "the one-bead engine's impact times over a long run, over the contact tolerance"},
      {"ps_orbit", run_ps_orbit, "orbit (phi1, V, multipliers) error against time, over the orbit solver's tolerance"},
      {"ps_window", run_ps_window, "window ends against time, over the window search's tolerance; and brute force"},
      {"ps_jacobian", run_ps_jacobian, "analytic D against central finite differences over the step"},
      {"attractor", run_attractor, "the unique-attractor level against a census of initial conditions"},
  };
  return all;
}

struct Flags {
  std::vector<std::string> sections;
  bool full = false;
  std::string out = "out/accuracy";
  bool keep_script = false;
};

void run_report_accuracy(const Flags& flags, const Invocation& invocation) {
  std::vector<const Section*> chosen;
  if (flags.sections.empty()) {
    for (const auto& s : sections()) chosen.push_back(&s);
  } else {
    std::set<std::string> seen;
    for (const auto& name : flags.sections) {
      const Section* found = nullptr;
      for (const auto& s : sections())
        if (name == s.name) found = &s;
      if (!found) {
        std::string allowed;
        for (const auto& s : sections()) allowed += std::string(allowed.empty() ? "" : ", ") + s.name;
        throw InputError(fmt::format("--section: '{}' is not a section (allowed: {})", name, allowed));
      }
      if (seen.insert(name).second) chosen.push_back(found);
    }
  }
  if (!find_on_path("gnuplot")) throw RunError("report accuracy: gnuplot is not on PATH (install gnuplot-nox)");
  AccuracyOptions options;
  options.full = flags.full;
  options.keep_script = flags.keep_script;
  options.validate();

  OutputBatch batch(flags.out);
  batch.track_as("report accuracy");
  double total = 0.0, full_total = 0.0;
  (void)invocation;
  for (const Section* s : chosen) {
    const auto t0 = std::chrono::steady_clock::now();
    SectionSummary summary = s->run(options, batch);
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    total += summary.seconds;
    full_total += summary.seconds * (flags.full ? 1.0 : summary.full_work_ratio);
    fmt::print("{} ({}): {:.1f} s\n", s->name, s->what, summary.seconds);
    for (const auto& line : summary.lines) fmt::print("  {}\n", line);
  }
  fmt::print("total {:.1f} s; the --full form takes {} (estimated from this run's timings)\n", total,
             flags.full ? fmt::format("{:.0f} s (this run)", total) : fmt::format("~{:.0f} s", full_total));
  print_written(batch.commit(), batch);
}

}  // namespace

void AccuracyOptions::validate() const {
  core::require_positive("report.min_block_seconds", min_block_seconds);
  if (repeats < 1) throw core::ParameterError("report.repeats", repeats, ">= 1");
}

double median_of(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

void write_work_precision(OutputBatch& batch, const std::string& section, const std::string& error_label,
                          const std::vector<WorkPrecisionRow>& rows, const AccuracyOptions& options) {
  Metadata metadata;
  metadata.push_back({"section", section, ""});
  metadata.push_back({"error", error_label, ""});
  std::set<std::string> references;
  for (const auto& r : rows) references.insert(r.method + ": " + r.reference);
  for (const auto& ref : references) metadata.push_back({"reference", ref, ""});
  metadata.push_back({"timing", fmt::format("median of {} blocks, each >= {} s, std::chrono::steady_clock", options.repeats,
                                            format_number(options.min_block_seconds)),
                      ""});
  metadata.push_back({"mode", options.full ? "full" : "default", ""});
  {
    CsvWriter csv(batch.stage(section + "_work_precision.csv"), metadata,
                  {"method", "setting", "repeats", "seconds_per_call", "median_error", "max_error", "reference"});
    for (const auto& r : rows)
      csv.row(r.method, r.setting, r.repeats, r.seconds_per_call, r.median_error, r.max_error, r.reference);
    csv.close();
  }

  // The figure: log-log, one line per method (in order of appearance), points labelled; the
  // largest error over the cases (what a user choosing a setting must expect), median time.
  std::vector<std::string> methods;
  for (const auto& r : rows)
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
  // Errors of exactly 0 (agreement to the last bit) are drawn at a floor a decade below the least nonzero one.
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = 0, y_lo = std::numeric_limits<double>::infinity(), y_hi = 0;
  for (const auto& r : rows) {
    if (!(r.seconds_per_call > 0) || !std::isfinite(r.max_error)) continue;
    x_lo = std::min(x_lo, r.seconds_per_call);
    x_hi = std::max(x_hi, r.seconds_per_call);
    if (r.max_error > 0) {
      y_lo = std::min(y_lo, r.max_error);
      y_hi = std::max(y_hi, r.max_error);
    }
  }
  if (!(x_hi > 0)) x_lo = x_hi = 1.0;
  if (!(y_hi > 0)) y_lo = y_hi = 1.0;
  const double zero_floor = y_lo / 10.0;
  const auto [xa, xb] = log_axis_range(x_lo, x_hi, 1.5);
  const auto [ya, yb] = log_axis_range(zero_floor, y_hi, 3.0);
  std::string s;
  s += "if (!exists(\"outfile\")) outfile = " + gnuplot_string(section + "_work_precision.png") + "\n";
  s += "set terminal pngcairo noenhanced size 1000,760 font 'Sans,11'\nset output outfile\n";
  s += "set logscale xy\nset format x '%.1e'\nset mxtics 10\nset format y '%.0e'\nset grid\n";
  s += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", format_number(xa), format_number(xb), format_number(ya),
                   format_number(yb));
  s += "set xlabel 'seconds per call (median)'\n";
  s += "set ylabel " + gnuplot_string(error_label + " (largest over the cases; 0 drawn at the bottom)") + "\n";
  s += "set title " + gnuplot_string("work-precision: " + section) + "\nset key below\n";
  std::vector<std::string> clauses;
  for (std::size_t m = 0; m < methods.size(); ++m) {
    s += fmt::format("$m{} << EOD\n", m);
    for (const auto& r : rows) {
      if (r.method != methods[m] || !(r.seconds_per_call > 0) || !std::isfinite(r.max_error)) continue;
      const double y = r.max_error > 0 ? r.max_error : zero_floor;
      s += format_number(r.seconds_per_call) + " " + format_number(y) + " \"" + fmt::format("{:.0e}", r.setting) + "\"\n";
    }
    s += "EOD\n";
    clauses.push_back(fmt::format("$m{} using 1:2 with linespoints lw 2 pt {} lc {} title {}", m, 5 + 2 * int(m % 4),
                                  m + 1, gnuplot_string(methods[m])));
    clauses.push_back(fmt::format("$m{} using 1:2:3 with labels offset 0.8,0.6 font 'Sans,8' tc lt {} notitle", m, m + 1));
  }
  if (clauses.empty()) clauses.push_back("NaN notitle");
  s += "plot ";
  for (std::size_t k = 0; k < clauses.size(); ++k) s += (k ? ", \\\n     " : "") + clauses[k];
  s += "\n";
  render_figure(batch, *find_on_path("gnuplot"), section + "_work_precision", s, options.keep_script);
}

void register_report_accuracy(CLI::App& report, const Invocation& invocation) {
  auto flags = std::make_shared<Flags>();
  CLI::App* sub = report.add_subcommand(
      "accuracy",
      "Work-precision diagrams: error against run time for core's contact solver, the orbit solver, the window "
      "search, the Jacobian D and the unique-attractor level, each against an independent reference. Writes "
      "<section>_work_precision.csv and .png (and attractor_census.csv) to --out.");
  std::string names;
  for (const auto& s : sections()) names += std::string(names.empty() ? "" : ", ") + s.name;
  sub->add_option("--section", flags->sections, "sections to run, comma-separated (default all): " + names)
      ->delimiter(',');
  sub->add_flag("--full", flags->full, "the expensive settings (the full census; the default form says how long it takes)");
  sub->add_option("--out", flags->out, "output directory (default out/accuracy)");
  sub->add_flag("--keep-script", flags->keep_script, "also keep the gnuplot scripts");
  sub->callback([flags, &invocation] { run_report_accuracy(*flags, invocation); });
}

}  // namespace syncseg::tools
