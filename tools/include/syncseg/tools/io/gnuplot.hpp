#pragma once
// Running gnuplot (pngcairo) on a script that carries its data inline, and quoting text
// for its scripts.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "syncseg/tools/io/output.hpp"

namespace syncseg::tools {

/// A gnuplot single-quoted string: no escapes except '' for a quote; line breaks dropped.
std::string gnuplot_string(std::string_view text);

/// A log axis's range around data in [lo, hi] (0 < lo <= hi), widened by `factor` (> 1) each
/// way, and doubled where that rounds to an empty range: near the smallest doubles lo / factor
/// and hi * factor round back to the data (one sample at t = 5e-324 gave [5e-324:5e-324], which gnuplot refuses as an
/// empty x range).
std::pair<double, double> log_axis_range(double lo, double hi, double factor);

/// An executable named `program` on PATH, if any.
std::optional<std::filesystem::path> find_on_path(const std::string& program);

/// Run `gnuplot` on `script`, writing `output`; its messages go to `log`. Throws RunError
/// (with gnuplot's first error line) when gnuplot fails, and "cannot write <output>: <cause>"
/// when the image it wrote is not whole (figure_defect), which gnuplot's exit status does
/// not tell (it exits 0 on a full disk).
void run_gnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& script,
                 const std::filesystem::path& output, const std::filesystem::path& log);

/// Write `script` (it draws to the gnuplot variable `outfile`) and run gnuplot on it:
/// stages <base>.png, and <base>.gp when `keep_script`.
void render_figure(OutputBatch& batch, const std::filesystem::path& gnuplot, const std::string& base,
                   const std::string& script, bool keep_script);

}  // namespace syncseg::tools
