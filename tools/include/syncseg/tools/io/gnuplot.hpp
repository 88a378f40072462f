#pragma once
// Running gnuplot (pngcairo) on a script that carries its data inline, and quoting text
// for its scripts.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "syncseg/tools/io/output.hpp"

namespace syncseg::tools {

/// A gnuplot single-quoted string: no escapes except '' for a quote; line breaks dropped.
std::string gnuplot_string(std::string_view text);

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
