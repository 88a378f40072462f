#pragma once
// Small text helpers shared by the scene reader, the writers and the subcommands.

#include <string>
#include <string_view>
#include <vector>

namespace syncseg::tools {

/// "a, b, c"
std::string join(const std::vector<std::string>& items, std::string_view separator = ", ");

/// Split on a single character; empty pieces are kept.
std::vector<std::string> split(std::string_view text, char separator);

/// Shortest text that reads back to exactly the same double ("0.1", "1e-16", "50").
std::string format_number(double value);

/// The candidate closest to `word` (case-insensitive edit distance), or "" when none is
/// close enough to be a plausible typo.
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

/// `text` quoted for a POSIX shell when it needs it (for echoing command lines).
std::string shell_quote(std::string_view text);

/// `text` with line breaks replaced by "; " so that an error stays on one line.
std::string one_line(std::string_view text);

/// True for a number written as non-zero that reads as 0 in double precision ("1e-999"):
/// the parsers (CLI11, toml++) would take it as 0 without a word.
bool underflows_to_zero(std::string_view text);

/// A duration for humans: "850 ms", "12 s", "3 min 05 s", "2 h 10 min".
std::string format_duration(double seconds);

}  // namespace syncseg::tools
