// FolderLock (run/folder_lock.hpp): one run per output folder. A second lock of a held
// folder is refused naming the folder, the holder's pid and command line, and what to do;
// the lock ends with its holder however it ends (a SIGKILL'ed holder leaves no stale lock);
// what the lock created is removed at release when still empty; lock_folders locks a
// folder named twice once.

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/run/folder_lock.hpp"

namespace fs = std::filesystem;
using namespace syncseg::tools;
using Catch::Matchers::Contains;

namespace {

// A folder of this test's own, removed at the end.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("syncseg_folder_lock_test_" + std::to_string(::getpid()));
  Scratch() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
};

std::string refusal(const fs::path& folder) {
  try {
    const FolderLock second(folder, "output.dir", "--out");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("folder lock: a held folder is refused, naming it, the holder and what to do", "[tools]") {
  const Scratch scratch;
  const fs::path folder = scratch.dir / "o";
  {
    const FolderLock lock(folder, "output.dir", "--out");
    CHECK(fs::is_directory(folder));
    CHECK(fs::exists(folder / FolderLock::kFileName));
    const std::string message = refusal(folder);  // another lock, even of this process, is refused
    CHECK_THAT(message, Contains("output.dir = " + folder.string() + ": the folder is in use by another syncseg run"));
    CHECK_THAT(message, Contains("pid " + std::to_string(::getpid()) + " ("));  // and its command line
    CHECK_THAT(message, Contains("tools_folder_lock_test"));
    CHECK_THAT(message, Contains("wait for that run to end, or give this run another output.dir (--out)"));
    CHECK(message.find('\n') == std::string::npos);
  }
  // Released: the lock file and the folder it created (empty) are gone, and it locks again.
  CHECK_FALSE(fs::exists(folder));
  const FolderLock again(folder, "output.dir");
  CHECK(refusal(folder) != "");
}

TEST_CASE("folder lock: a folder that existed, or holds files, is kept at release", "[tools]") {
  const Scratch scratch;
  const fs::path created = scratch.dir / "a" / "b";
  {
    const FolderLock lock(created, "output.dir");
    std::ofstream(created / "result.csv") << "x\n";
  }
  CHECK(fs::exists(created / "result.csv"));
  CHECK_FALSE(fs::exists(created / FolderLock::kFileName));
  { const FolderLock lock(scratch.dir, "output.dir"); }
  CHECK(fs::is_directory(scratch.dir));
}

TEST_CASE("folder lock: the lock of a process killed with SIGKILL is free at once", "[tools]") {
  const Scratch scratch;
  const fs::path folder = scratch.dir / "o";
  const fs::path ready = scratch.dir / "ready";
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    try {
      const FolderLock lock(folder, "output.dir");
      std::ofstream(ready) << "locked\n";
      while (true) ::pause();
    } catch (...) {
    }
    ::_exit(1);
  }
  // A generous wait: a loaded machine may be slow to schedule the child.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(ready) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  REQUIRE(fs::exists(ready));
  CHECK_THAT(refusal(folder), Contains("pid " + std::to_string(child)));
  REQUIRE(::kill(child, SIGKILL) == 0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  CHECK(fs::exists(folder / FolderLock::kFileName));  // left behind, but not locked
  CHECK_NOTHROW(FolderLock(folder, "output.dir"));
}

TEST_CASE("folder lock: lock_folders locks a folder named twice once, and lock_folder_of none for no file", "[tools]") {
  const Scratch scratch;
  const fs::path folder = scratch.dir / "o";
  const auto locks = lock_folders({{folder, "output.dir", "--out"}, {folder / ".", "run.checkpoint", ""}});
  CHECK(locks.size() == 1);
  CHECK(refusal(folder) != "");
  CHECK(lock_folder_of("", "--csv").empty());
  CHECK(lock_folder_of(scratch.dir / "other" / "bench.csv", "--csv").size() == 1);
}
