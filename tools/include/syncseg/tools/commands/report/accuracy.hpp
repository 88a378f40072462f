#pragma once
// `syncseg report accuracy`: work–precision diagrams, error against run time, one section
// per diagram. Each section measures its rows, stages <section>_work_precision.csv and a
// log–log PNG in the batch, and returns a few summary lines.
//
// Shared here: the options, the row of a diagram, how a section writes it, and the
// timing rule (medians of blocks of at least ~10 ms of steady_clock time).

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "syncseg/tools/io/metadata.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/io/run_info.hpp"

namespace syncseg::tools {

struct AccuracyOptions {
  bool full = false;            ///< the expensive settings (paper-sized runs, long runs)
  bool quiet = false;           ///< no progress lines on stderr
  std::int64_t jobs = 0;        ///< threads for sections that run independent jobs (0: one per core)
  std::filesystem::path gnuplot;  ///< empty: no PNGs, CSVs only
  bool keep_script = false;     ///< also stage each figure's gnuplot script
  std::uint64_t seed = 1;       ///< of every sampled case (contact flights, census starts)
  const Invocation* invocation = nullptr;  ///< for output headers; may be null (tests)
  /// Throws InputError naming the field, its value and the allowed range.
  void validate() const;
};

/// What a section says when it is done: its lines for the terminal, and its cost.
struct SectionSummary {
  std::string section;
  std::vector<std::string> lines;
  double seconds = 0.0;            ///< wall time of this run of the section
  double full_seconds_estimate = 0.0;  ///< the estimated wall time of its --full form
  std::string report() const;
};

/// One point of a work–precision diagram: a method at a setting.
struct WorkPrecisionRow {
  std::string method;             ///< one line of the diagram
  std::string setting;            ///< the point's label (the tolerance, tc, seeds, ...)
  std::int64_t repeats = 0;       ///< repeats behind the medians
  double seconds = 0.0;           ///< median wall seconds per call
  double error_median = 0.0, error_max = 0.0;
  std::string reference;          ///< what the error is measured against
  double value = 0.0;             ///< the measured quantity, where it has one (else NaN)
  double events_per_second = 0.0; ///< edmd events per wall second (else NaN)
  std::string panel;              ///< the figure's panel ("": one panel for every row)
};

/// How a section's figure is drawn.
struct WorkPrecisionFigure {
  std::string error_label;                      ///< the y axis
  std::string seconds_label = "wall seconds per run";  ///< the x axis (log)
  /// false: error_max against seconds, log-log; true: value ± error_median against
  /// seconds, linear y (statistical errors), one panel per WorkPrecisionRow::panel.
  bool error_bars = false;
};

/// The header every section's CSV starts with: the run's (when options.invocation is set)
/// and `section = <section>`.
Metadata section_metadata(const AccuracyOptions& options, const std::string& section);

/// Stage <section>_work_precision.csv (the header says what the error and its reference
/// are) and, when options.gnuplot is set, <section>_work_precision.png: one line per
/// method, points labelled with the setting, drawn as `figure` says.
void write_work_precision(OutputBatch& batch, const AccuracyOptions& options, const std::string& section,
                          Metadata metadata, const std::vector<WorkPrecisionRow>& rows,
                          const WorkPrecisionFigure& figure);

/// Wall seconds per call of `call`: it is called until a block of calls lasts at least
/// `min_block` seconds (steady_clock), and the block's time is divided by the calls.
double seconds_per_call(const std::function<void()>& call, double min_block = 0.01);

/// Blocks timed per setting by median_seconds_per_call: their median is the row's time.
constexpr int kTimingRepeats = 5;

/// The median of `repeats` calls of seconds_per_call(call): one slow block (another process
/// on the core) does not move it.
double median_seconds_per_call(const std::function<void()>& call, int repeats = kTimingRepeats);

/// Median of the values (NaN when empty); the mean of the two middle ones for an even count.
double median_of(std::vector<double> values);

/// The largest of the values (0 when empty).
double max_of(const std::vector<double>& values);

/// A row measured against a reference, with no quantity of its own (value and
/// events_per_second NaN) and the numeric setting as its label (format_number).
WorkPrecisionRow error_row(std::string method, double setting, std::int64_t repeats, double seconds,
                           double error_median, double error_max, std::string reference);

/// write_work_precision for a section timed by median_seconds_per_call: the CSV header holds
/// section_metadata, the error's description and the timing rule; the figure's axes are
/// `error_label` (the same description) and `seconds_label`.
void write_timed_work_precision(OutputBatch& batch, const AccuracyOptions& options, const std::string& section,
                                const std::vector<WorkPrecisionRow>& rows, const std::string& error_label,
                                const std::string& seconds_label);

/// Closes a section's summary: its wall time since `start`, and its --full form's estimate as
/// that time times `full_work_ratio` (the --full form's work over this run's; 1 under --full).
void finish_summary(SectionSummary& summary, const AccuracyOptions& options,
                    std::chrono::steady_clock::time_point start, double full_work_ratio);

/// The sections of `report accuracy`, in the report's order; the measurements behind them are
/// in accuracy_core.hpp, accuracy_ps.hpp, accuracy_attractor.hpp and accuracy_edmd.hpp.
SectionSummary run_core_contact(const AccuracyOptions& options, OutputBatch& batch);
SectionSummary run_core_engine(const AccuracyOptions& options, OutputBatch& batch);
SectionSummary run_ps_orbit(const AccuracyOptions& options, OutputBatch& batch);
SectionSummary run_ps_window(const AccuracyOptions& options, OutputBatch& batch);
SectionSummary run_ps_jacobian(const AccuracyOptions& options, OutputBatch& batch);
SectionSummary run_attractor(const AccuracyOptions& options, OutputBatch& batch);
SectionSummary run_edmd_energy(const AccuracyOptions& options, OutputBatch& batch);
SectionSummary run_edmd_one_bead(const AccuracyOptions& options, OutputBatch& batch);
SectionSummary run_statistics(const AccuracyOptions& options, OutputBatch& batch);

}  // namespace syncseg::tools
