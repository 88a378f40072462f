#pragma once
// The hidden temporaries syncseg writes before renaming a file into place carry their
// writer's process id: ".<name>.tmp-<pid>". Clean-up removes only those of this process and
// of processes that no longer exist, never those of a run still going.

#include <string_view>

namespace syncseg::tools {

enum class TemporaryOwner {
  NotATemporary,  ///< not named ".<name>.tmp-<pid>"
  ThisProcess,
  Running,        ///< another process that exists (or that we may not signal)
  Gone            ///< no such process: it was killed mid-write
};

/// Whose temporary the file named `file_name` (no folder) is.
TemporaryOwner temporary_owner(std::string_view file_name) noexcept;

}  // namespace syncseg::tools
