// What every section of `report accuracy` shares: the options' check, the timing rule, and
// the work–precision CSV and figure.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/report/accuracy.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/gnuplot.hpp"
#include "syncseg/tools/io/run_info.hpp"
#include "syncseg/tools/jobs/jobs.hpp"

namespace syncseg::tools {

void AccuracyOptions::validate() const {
  ThreadJobsOptions jobs_options;
  jobs_options.threads = jobs;
  jobs_options.flag = "--jobs";
  jobs_options.validate();
}

std::string SectionSummary::report() const {
  std::string s = fmt::format("{} ({}; --full about {}):", section, format_duration(seconds),
                              format_duration(full_seconds_estimate));
  for (const auto& line : lines) s += "\n  " + line;
  return s;
}

Metadata section_metadata(const AccuracyOptions& options, const std::string& section) {
  Metadata m = options.invocation ? run_metadata(*options.invocation, "") : Metadata{};
  m.push_back({"section", section, ""});
  return m;
}

double seconds_per_call(const std::function<void()>& call, double min_block) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  std::int64_t calls = 0;
  double elapsed = 0.0;
  do {
    call();
    ++calls;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  } while (elapsed < min_block);
  return elapsed / double(calls);
}

double median_seconds_per_call(const std::function<void()>& call, int repeats) {
  std::vector<double> blocks;
  for (int r = 0; r < repeats; ++r) blocks.push_back(seconds_per_call(call));
  return median_of(blocks);
}

double max_of(const std::vector<double>& values) {
  return values.empty() ? 0.0 : *std::max_element(values.begin(), values.end());
}

WorkPrecisionRow error_row(std::string method, double setting, std::int64_t repeats, double seconds,
                           double error_median, double error_max, std::string reference) {
  WorkPrecisionRow r;
  r.method = std::move(method);
  r.setting = format_number(setting);
  r.repeats = repeats;
  r.seconds = seconds;
  r.error_median = error_median;
  r.error_max = error_max;
  r.reference = std::move(reference);
  r.value = r.events_per_second = std::numeric_limits<double>::quiet_NaN();
  return r;
}

void write_timed_work_precision(OutputBatch& batch, const AccuracyOptions& options, const std::string& section,
                                const std::vector<WorkPrecisionRow>& rows, const std::string& error_label,
                                const std::string& seconds_label) {
  Metadata m = section_metadata(options, section);
  m.push_back({"error", error_label, ""});
  m.push_back({"timing", fmt::format("median of {} blocks, each >= 0.01 s of calls, std::chrono::steady_clock",
                                     kTimingRepeats), "rows of repeats 1: one timed run"});
  m.push_back({"mode", options.full ? "full" : "default", ""});
  write_work_precision(batch, options, section, std::move(m), rows, {error_label, seconds_label});
}

void finish_summary(SectionSummary& summary, const AccuracyOptions& options,
                    std::chrono::steady_clock::time_point start, double full_work_ratio) {
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.full_seconds_estimate = options.full ? summary.seconds : summary.seconds * full_work_ratio;
}

double median_of(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

namespace {

// The methods in the order of their first row.
std::vector<std::string> methods_of(const std::vector<WorkPrecisionRow>& rows) {
  std::vector<std::string> methods;
  for (const auto& r : rows)
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
  return methods;
}

// One panel: a data block and a line per method of the panel's rows.
std::string panel_plot(const std::vector<WorkPrecisionRow>& rows, const std::string& panel, bool error_bars,
                       int& block) {
  std::string s;
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = 0.0;
  std::vector<std::string> clauses;
  int dropped = 0;
  const auto methods = methods_of(rows);
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::string data;
    for (const auto& r : rows) {
      if (r.method != methods[m] || r.panel != panel) continue;
      const double y = error_bars ? r.value : r.error_max;
      if (!(r.seconds > 0.0) || !std::isfinite(y) || (!error_bars && !(y > 0.0))) {
        ++dropped;  // a zero error has no place on a log axis (the CSV keeps it)
        continue;
      }
      x_lo = std::min(x_lo, r.seconds), x_hi = std::max(x_hi, r.seconds);
      const double bar = std::isfinite(r.error_median) ? r.error_median : 0.0;
      data += fmt::format("{} {} {} \"{}\"\n", format_number(r.seconds), format_number(y), format_number(bar),
                          r.setting);
    }
    if (data.empty()) continue;
    const int b = block++;
    s += fmt::format("$m{} << EOD\n{}EOD\n", b, data);
    if (error_bars)
      clauses.push_back(fmt::format("$m{} using 1:2:3 with yerrorlines lw 1.5 pt 7 ps 0.7 lc {} title {}", b, m + 1,
                                    gnuplot_string(methods[m])));
    else
      clauses.push_back(fmt::format("$m{} using 1:2 with linespoints lw 1.5 pt 7 ps 0.7 lc {} title {}", b, m + 1,
                                    gnuplot_string(methods[m] + " (max over repeats)")));
    clauses.push_back(fmt::format("$m{} using 1:2:4 with labels offset char 0.6,0.5 left font ',7' tc lt {} notitle", b,
                                  m + 1));
  }
  if (clauses.empty())
    return s + "set label 1 'no point to draw (every error is 0)' at graph 0.5, 0.5 center\nset xrange [1:10]\n"
               "set yrange [1:10]\nplot NaN notitle\nunset label 1\n";
  const auto [lo, hi] = log_axis_range(x_lo, x_hi, 1.5);
  s += fmt::format("set xrange [{}:{}]\n", format_number(lo), format_number(hi));
  if (dropped > 0)
    s += fmt::format("set label 2 '{} point(s) of error 0 not drawn (see the CSV)' at graph 0.01, graph 0.97 left\n",
                     dropped);
  s += "plot " + join(clauses, ", \\\n     ") + "\n";
  if (dropped > 0) s += "unset label 2\n";
  return s;
}

std::string figure_script(const std::string& section, const std::vector<WorkPrecisionRow>& rows,
                          const WorkPrecisionFigure& figure) {
  std::vector<std::string> panels;
  for (const auto& r : rows)
    if (std::find(panels.begin(), panels.end(), r.panel) == panels.end()) panels.push_back(r.panel);
  std::string s = fmt::format("# syncseg report accuracy, section {}: {} against run time.\n", section,
                              figure.error_label);
  s += fmt::format("if (!exists(\"outfile\")) outfile = {}\n", gnuplot_string(section + "_work_precision.png"));
  s += fmt::format("set terminal pngcairo noenhanced size 1000,{} font 'Sans,10'\nset encoding utf8\n"
                   "set output outfile\n", 250 + 450 * panels.size());
  const std::string title = fmt::format("{}: {} against run time", section, figure.error_label);
  if (panels.size() > 1) s += fmt::format("set multiplot layout {},1 title {}\n", panels.size(), gnuplot_string(title));
  else s += fmt::format("set title {}\n", gnuplot_string(title));
  s += fmt::format("set xlabel {}\nset logscale x\nset format x '%g'\n", gnuplot_string(figure.seconds_label));
  if (!figure.error_bars) s += "set logscale y\nset format y '%.0e'\n";
  s += "set grid lc rgb '#dddddd'\nset key outside below left Left reverse maxcols 2\n";
  int block = 0;
  for (const auto& panel : panels) {
    s += fmt::format("set ylabel {}\n", gnuplot_string(panel.empty() ? figure.error_label
                                                                       : panel + ": " + figure.error_label));
    s += panel_plot(rows, panel, figure.error_bars, block);
  }
  if (panels.size() > 1) s += "unset multiplot\n";
  return s;
}

}  // namespace

void write_work_precision(OutputBatch& batch, const AccuracyOptions& options, const std::string& section,
                          Metadata metadata, const std::vector<WorkPrecisionRow>& rows,
                          const WorkPrecisionFigure& figure) {
  metadata.push_back({"columns", "method (a line of the diagram), setting (the point's label), repeats, seconds "
                                 "(median wall seconds per run), error_median, error_max, reference, value (the "
                                 "quantity measured, NaN where none), events_per_second (edmd events per wall second, "
                                 "NaN where not timed per run)", ""});
  {
    CsvWriter csv(batch.stage(section + "_work_precision.csv"), metadata,
                  {"method", "setting", "repeats", "seconds", "error_median", "error_max", "reference", "value",
                   "events_per_second"});
    for (const auto& r : rows)
      csv.row(r.method, r.setting, r.repeats, r.seconds, r.error_median, r.error_max, r.reference, r.value,
              r.events_per_second);
    csv.close();
  }
  if (!options.gnuplot.empty())
    render_figure(batch, options.gnuplot, section + "_work_precision", figure_script(section, rows, figure),
                  options.keep_script);
}

}  // namespace syncseg::tools
