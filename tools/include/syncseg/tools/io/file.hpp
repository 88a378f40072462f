#pragma once
// Checked file writes, and checks that a file another program wrote is whole.
//
// Every byte syncseg writes goes through a write whose every call (write, flush, close) is
// checked, so that a full disk fails the run with its cause ("cannot write out/x.csv: No
// space left on device") instead of leaving a file cut short behind a success.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace syncseg::tools {

/// Create (truncate) `path` and write `bytes` to it; throws RunError "cannot write <path>:
/// <strerror>" when opening, any write, or closing fails.
void write_file(const std::filesystem::path& path, std::string_view bytes);

/// What is wrong with `bytes` as a PNG file ("cut inside chunk IDAT at byte 28672 of a
/// 1200000-byte chunk", ...), or nothing when it is whole: the signature, then chunks whose
/// lengths stay within the file and whose CRCs match, ending at IEND with nothing after it.
std::optional<std::string> png_defect(std::string_view bytes);

/// The same for a figure file on disk, told by its first bytes: a PDF must end with %%EOF, an
/// SVG its root element; anything else must be a whole PNG.
std::optional<std::string> figure_defect(const std::filesystem::path& path);

/// The cause a failed write most likely had in `directory`: "No space left on device" when
/// its file system has (almost) no room left, "File too large" at the file-size limit (for
/// a file of `size` bytes), nothing otherwise.
std::optional<std::string> write_failure_cause(const std::filesystem::path& directory, std::uintmax_t size);

}  // namespace syncseg::tools
