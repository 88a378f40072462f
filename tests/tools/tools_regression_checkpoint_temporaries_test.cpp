// Regression (issue 16, item 1): a run's clean-up removed every checkpoint temporary in its
// folder, also the one a run still going there was writing, whose rename then failed.
// remove_checkpoint_temporaries now removes only this process's own and those of processes
// that no longer exist. (Fails on the old code: the live process's temporary is removed.)

#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "syncseg/tools/run/checkpoint.hpp"

namespace fs = std::filesystem;
using namespace syncseg::tools;

TEST_CASE("regression: checkpoint clean-up leaves a live process's temporary alone", "[tools]") {
  const fs::path dir = fs::temp_directory_path() / ("syncseg_checkpoint_temporaries_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A process that has ended: its pid names no process now (a new one reusing it within
  // this test is all but impossible).
  const pid_t gone = ::fork();
  REQUIRE(gone >= 0);
  if (gone == 0) ::_exit(0);
  int status = 0;
  REQUIRE(::waitpid(gone, &status, 0) == gone);
  const auto temporary = [&](pid_t pid) { return dir / (".checkpoint.bin.tmp-" + std::to_string(pid)); };
  const fs::path live = temporary(::getppid());  // the process that started this test: running
  const fs::path own = temporary(::getpid());
  const fs::path dead = temporary(gone);
  const fs::path other_file = dir / ".other.bin.tmp-1";  // not this checkpoint's
  for (const auto& p : {live, own, dead, other_file}) std::ofstream(p) << "x";

  remove_checkpoint_temporaries(dir / "checkpoint.bin");
  CHECK(fs::exists(live));
  CHECK_FALSE(fs::exists(own));
  CHECK_FALSE(fs::exists(dead));
  CHECK(fs::exists(other_file));
  fs::remove_all(dir);
}
