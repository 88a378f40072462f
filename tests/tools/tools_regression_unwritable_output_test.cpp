// Regression (issue 16, item 5): an output folder that cannot be written was exit 1 at the
// end of the run in `window`, `bounce`, `windows-map` and `fig3` (exit 2 up front only in
// `simulate` and `phase-diagram`, through their checkpoint's check). Now every subcommand
// checks it before any work, with the same check: exit 2, one line naming output.dir.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "cli_workspace.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using syncseg_test::Result;
using syncseg_test::Workspace;

namespace {

void check_refused(const Result& r, const std::string& why) {
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_THAT(r.err, StartsWith("--out: key 'output.dir'"));
  CHECK_THAT(r.err, Contains(why));
}

}  // namespace

TEST_CASE("an output folder under a file is refused before any work") {
  const Workspace ws("out_under_file");
  ws.write("plain", "not a folder\n");
  for (const std::string command : syncseg_test::kWritingCommands) {
    INFO(command);
    check_refused(ws.run(command + " -q --out plain/sub"), "is not a folder");
  }
}

TEST_CASE("an output folder we may not write in is refused before any work") {
  const Workspace ws("out_read_only");
  if (::geteuid() == 0) {
    // root writes in any folder of a writable file system; a read-only one refuses even root.
    if (::access("/proc/sys", W_OK) == 0) {
      WARN("run as root on a writable /proc/sys: no folder here refuses root; the case above checks the fault");
      return;
    }
    WARN("run as root: this case checks /proc/sys (read-only for root too) instead of a mode-0555 folder");
    for (const std::string command : syncseg_test::kWritingCommands) {
      INFO(command);
      check_refused(ws.run(command + " -q --out /proc/sys/syncseg"), "/proc/sys");
    }
    return;
  }
  fs::create_directories(ws.dir() / "locked");
  fs::permissions(ws.dir() / "locked", fs::perms::owner_read | fs::perms::owner_exec);
  for (const std::string command : syncseg_test::kWritingCommands) {
    INFO(command);
    check_refused(ws.run(command + " -q --out locked/sub"), "Permission denied");
  }
  fs::permissions(ws.dir() / "locked", fs::perms::owner_all);
}
