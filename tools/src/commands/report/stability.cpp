// `syncseg report stability`: runs the stiff and extreme cases of tools/report/ (the tests run
// the same ones), prints one row per case, writes stability.csv and stability.md (the table
// the README holds) into --out, and exits 1 when any case fails (after writing).

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/commands/report/report.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/file.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/report/stability_cases.hpp"
#include "syncseg/tools/run/folder_lock.hpp"
#include "syncseg/tools/scene/output_location.hpp"

namespace syncseg::tools {
namespace {

using stability::Case;
using stability::Outcome;

struct Row {
  const Case* c;
  Outcome o;
};

/// A measured number, or "-" for one the case does not measure.
std::string shown(double x) { return std::isnan(x) ? std::string("-") : fmt::format("{:.3g}", x); }

std::string markdown_cell(std::string text) {
  for (std::size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2)) text.replace(at, 1, "\\|");
  return text;
}

std::string markdown_table(const std::vector<Row>& rows) {
  std::string md =
      "| case | engine | parameters | what should happen, and why | what happened | value | error | condition | time (s) "
      "| events | result |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [c, o] : rows)
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {:.2g} | {} | {} |\n", markdown_cell(c->name),
                      stability::to_string(c->engine), markdown_cell(c->parameters), markdown_cell(c->expectation),
                      markdown_cell(o.message), shown(o.value), shown(o.error), shown(o.condition), o.seconds, o.events,
                      o.passed() ? (o.status == stability::Status::Refused ? "refused, as expected" : "pass") : "**FAIL**");
  return md;
}

void write_outputs(const ReportFlags& flags, const Invocation& invocation, const std::vector<Row>& rows,
                   const std::string& form) {
  OutputBatch batch(flags.out);
  batch.track_as("report stability");
  Metadata metadata = run_metadata(invocation, "");
  metadata.push_back({"form", form, ""});
  metadata.push_back({"units", "lengths in bead diameters, time in the unit where g = 980; value and error as each case says", ""});
  {
    CsvWriter csv(batch.stage("stability.csv"), metadata,
                  {"group", "case", "engine", "parameters", "expectation", "result", "message", "value", "error",
                   "condition", "seconds", "events"});
    for (const auto& [c, o] : rows)
      csv.row(c->group, c->name, stability::to_string(c->engine), c->parameters, c->expectation,
              o.passed() ? (o.status == stability::Status::Refused ? "refused" : "pass") : "fail", o.message, o.value,
              o.error, o.condition, o.seconds, o.events);
    csv.close();
  }
  write_file(batch.stage("stability.md"), markdown_table(rows));
  print_written(batch.commit(), batch);
}

void run_report_stability(const ReportFlags& flags, const std::string& only, const Invocation& invocation) {
  std::vector<const Case*> chosen;
  for (const auto& c : stability::cases())
    if ((flags.full || !c.full_only) && !(flags.quick && c.group == "long") &&
        (only.empty() || c.name.find(only) != std::string::npos))
      chosen.push_back(&c);
  if (chosen.empty())
    throw InputError(fmt::format("--case: \"{}\" is in no case's name of this form; allowed: a part of a case's name "
                                 "(e.g. \"edmd N = 1\"; `--full` adds the full form's)",
                                 only));
  check_output_file("--out", flags.out / "stability.csv");  // before minutes of running
  const FolderLock lock(flags.out, "--out", "--out");       // one run per folder, before any output
  const std::string form = flags.full ? "full" : flags.quick ? "quick" : "default";

  std::vector<Row> rows;
  double edmd_events = 0.0, edmd_seconds = 0.0, long_events = 0.0, long_seconds = 0.0, total_seconds = 0.0;
  int failures = 0;
  for (const Case* c : chosen) {
    if (!flags.quiet) fmt::print(stderr, "[{}/{}] {} ...\n", rows.size() + 1, chosen.size(), c->name);
    const Outcome o = stability::run_case(*c);
    rows.push_back({c, o});
    total_seconds += o.seconds;
    // The full form's extra cost is the long run's: its rate, else the other edmd cases'.
    const bool long_run = c->group == "long";
    if (c->engine == stability::Engine::Edmd && o.events > 0 && (long_run || long_seconds == 0.0))
      (long_run ? long_events : edmd_events) += double(o.events), (long_run ? long_seconds : edmd_seconds) += o.seconds;
    failures += o.passed() ? 0 : 1;
  }

  fmt::print("syncseg report stability ({} form): {} cases\n\n", form, rows.size());
  for (const auto& [c, o] : rows) {
    fmt::print("{:<8} {:<40} value {:>9}  error {:>9}  cond {:>9}  {:>7.3f} s  {:>10} events\n",
               o.passed() ? (o.status == stability::Status::Refused ? "REFUSED" : "PASS") : "FAIL", c->name,
               shown(o.value), shown(o.error), shown(o.condition), o.seconds, o.events);
    fmt::print("         expected: {}\n         happened: {}\n", c->expectation, o.message);
  }
  fmt::print("\n{} of {} cases pass ({} refused as expected); {:.1f} s in all\n", int(rows.size()) - failures,
             rows.size(), std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.o.status == stability::Status::Refused; }),
             total_seconds);
  if (!flags.full && (long_seconds > 0.0 || edmd_seconds > 0.0)) {
    // The full form adds the 1e9-event run: at the long run's event rate (the small cases'
    // rate, with their invariant checks, underestimates it).
    const double rate = long_seconds > 0.0 ? long_events / long_seconds : edmd_events / edmd_seconds;
    const double extra = double(stability::kFullLongRunEvents) / rate;
    fmt::print("the full form (--full) adds the {:.0e}-event run: about {:.0f} min more at {:.2g} events/s ({})\n",
               double(stability::kFullLongRunEvents), extra / 60.0, rate,
               long_seconds > 0.0 ? "this run's long case" : "this run's small edmd cases: an upper bound");
  }
  write_outputs(flags, invocation, rows, form);
  if (failures > 0) throw RunError(fmt::format("{} of {} stability cases failed (see the table above)", failures, rows.size()));
}

}  // namespace

void register_report_stability(CLI::App& report, const Invocation& invocation, std::shared_ptr<const ReportFlags> flags) {
  CLI::App* sub = report.add_subcommand(
      "stability",
      "The stiff and extreme cases (ε at 0 and 1, Γω²/g at 1, f and H over their range, g = 0, grazing, multipliers "
      "near ±1, near-simultaneous events, dense packing, N = 0-2, late times, a long run): one row per case with what "
      "should happen and what did; stability.csv and stability.md in --out; exit 1 if any case fails.");
  auto only = std::make_shared<std::string>();
  sub->add_option("--case", *only, "run only the cases whose name contains this (e.g. \"edmd N = 1\")");
  sub->fallthrough();  // the shared flags (--out, --full, --quick) may follow the report's name
  sub->callback([flags, only, &invocation] { run_report_stability(*flags, *only, invocation); });
}

}  // namespace syncseg::tools
