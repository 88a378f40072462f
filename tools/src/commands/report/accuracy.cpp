// `syncseg report accuracy [--section a,b] [--jobs N] [--no-figures] [--keep-script]`, with
// the report group's --out, --full and -q: work–precision diagrams, one section each
// (accuracy_<...>.cpp): error against run time, as CSV and PNG, and a few summary lines per
// section; then how long --full would take.

#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/commands/report/accuracy.hpp"
#include "syncseg/tools/commands/report/report.hpp"
#include "syncseg/tools/io/gnuplot.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/run/folder_lock.hpp"
#include "syncseg/tools/scene/output_location.hpp"

namespace syncseg::tools {
namespace {

using Section = std::function<SectionSummary(const AccuracyOptions&, OutputBatch&)>;

const std::vector<std::pair<std::string, Section>>& sections() {
  static const std::vector<std::pair<std::string, Section>> all = {
      {"core_contact", run_core_contact},
      {"core_engine", run_core_engine},
      {"ps_orbit", run_ps_orbit},
      {"ps_window", run_ps_window},
      {"ps_jacobian", run_ps_jacobian},
      {"attractor", run_attractor},
      {"edmd_energy", run_edmd_energy},
      {"edmd_one_bead", run_edmd_one_bead},
      {"statistics", run_statistics},
  };
  return all;
}

// The flags of its own; --out, --full and -q are the report group's (ReportFlags).
struct AccuracyFlags {
  std::vector<std::string> sections;
  bool no_figures = false, keep_script = false;
  std::int64_t jobs = 0;
};

void run_report_accuracy(const AccuracyFlags& flags, const ReportFlags& shared, const Invocation& invocation) {
  if (shared.quick)
    throw InputError("--quick: not a form of report accuracy (allowed: the default form or --full; --section runs "
                     "fewer sections)");
  std::vector<std::string> names;
  for (const auto& [name, section] : sections()) names.push_back(name);
  std::vector<std::string> chosen = flags.sections.empty() ? names : flags.sections;
  for (const auto& s : chosen)
    if (std::find(names.begin(), names.end(), s) == names.end())
      throw InputError(fmt::format("--section: '{}' is out of range: allowed {}", s, join(names)));
  AccuracyOptions options;
  options.full = shared.full;
  options.quiet = shared.quiet;
  options.jobs = flags.jobs;
  options.keep_script = flags.keep_script;
  options.invocation = &invocation;
  options.validate();
  if (!flags.no_figures) {
    const auto gnuplot = find_on_path("gnuplot");
    if (!gnuplot) throw InputError("gnuplot: not found on PATH: install it, or pass --no-figures for the CSVs only");
    options.gnuplot = *gnuplot;
  }
  const std::filesystem::path out = shared.out;
  check_output_file("--out", out / "x");
  const auto lock = lock_folder_of(out / "x", "--out", "--out");

  OutputBatch batch(out);
  batch.track_as("report accuracy");
  std::vector<SectionSummary> summaries;
  for (const auto& [name, section] : sections())
    if (std::find(chosen.begin(), chosen.end(), name) != chosen.end()) summaries.push_back(section(options, batch));
  const auto written = batch.commit();
  double seconds = 0.0, full_seconds = 0.0;
  for (const auto& s : summaries) {
    fmt::print("{}\n", s.report());
    seconds += s.seconds, full_seconds += s.full_seconds_estimate;
  }
  fmt::print("report accuracy: {} ({} section(s)); --full {} about {}\n", format_duration(seconds), summaries.size(),
             shared.full ? "took" : "would take", format_duration(full_seconds));
  print_written(written, batch);
}

}  // namespace

void register_report_accuracy(CLI::App& report, const Invocation& invocation,
                              std::shared_ptr<const ReportFlags> shared) {
  auto flags = std::make_shared<AccuracyFlags>();
  CLI::App* sub = report.add_subcommand(
      "accuracy",
      "Work-precision diagrams: error against run time per section, each against an independent reference "
      "(core_contact: first-contact times; core_engine: the one-bead engine's impact times; ps_orbit, ps_window, "
      "ps_jacobian: the orbit solver, the window search and D against 50-digit roots; attractor: the "
      "unique-attractor level against a census of starts; edmd_energy: the elastic limit's energy balance; "
      "edmd_one_bead: N = 1 against core's engine; statistics: the spread over seeds of the segregation verdict and "
      "of the L(t) exponent), as <section>_work_precision.csv and .png (and attractor_census.csv) in --out.");
  sub->add_option("--section", flags->sections, "sections to run (comma-separated; default: all)")->delimiter(',');
  sub->add_option("--jobs", flags->jobs, "threads for the statistics section's seeds (0: one per core)")
      ->capture_default_str();
  sub->add_flag("--no-figures", flags->no_figures, "CSVs only (no gnuplot)");
  sub->add_flag("--keep-script", flags->keep_script, "also write each figure's gnuplot script");
  sub->fallthrough();  // the shared flags (--out, --full, -q) may follow the report's name
  sub->callback([flags, shared, &invocation] { run_report_accuracy(*flags, *shared, invocation); });
}

}  // namespace syncseg::tools
