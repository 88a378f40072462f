#pragma once
// Running gnuplot (pngcairo) on a script that carries its data inline, and quoting text
// for its scripts.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace syncseg::tools {

/// A gnuplot single-quoted string: no escapes except '' for a quote; line breaks dropped.
std::string gnuplot_string(std::string_view text);

/// An executable named `program` on PATH, if any.
std::optional<std::filesystem::path> find_on_path(const std::string& program);

/// Run `gnuplot` on `script`, writing `output`; its messages go to `log`. Throws RunError
/// (with gnuplot's first error line) when gnuplot fails or writes nothing.
void run_gnuplot(const std::filesystem::path& gnuplot, const std::filesystem::path& script,
                 const std::filesystem::path& output, const std::filesystem::path& log);

}  // namespace syncseg::tools
