// All-or-nothing outputs: a batch renames its files into place only on commit(); a batch
// abandoned by an exception leaves no file and no directory it created; a killed run's
// temporaries go with the next batch in that directory.

#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "syncseg/tools/cli/progress.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/output.hpp"

using namespace syncseg::tools;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("syncseg_output_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("commit moves every staged file into place and leaves no temporaries") {
  const fs::path root = fresh_dir("commit");
  const fs::path dir = root / "nested" / "out";
  {
    OutputBatch batch(dir);
    {
      CsvWriter a(batch.stage("a.csv"), {}, {"x"});
      a.row(1.0);
      a.close();
    }
    std::ofstream(batch.stage("b.txt")) << "b";
    std::ofstream(batch.scratch("script.gp")) << "scratch";
    CHECK_FALSE(fs::exists(dir / "a.csv"));  // not before commit
    const auto written = batch.commit();
    REQUIRE(written.size() == 2);
    CHECK(written[0] == dir / "a.csv");
  }
  CHECK(fs::exists(dir / "a.csv"));
  CHECK(fs::exists(dir / "b.txt"));
  CHECK(files_in(dir) == 2);
  fs::remove_all(root);
}

TEST_CASE("a run that fails before commit leaves nothing behind, not even the directories it made") {
  const fs::path root = fresh_dir("fail");
  const fs::path dir = root / "a" / "b";
  try {
    OutputBatch batch(dir);
    CsvWriter csv(batch.stage("altitude.csv"), {{"seed", "1", ""}}, {"t", "z"});
    csv.row(0.0, 0.25);
    CHECK(fs::exists(dir));
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  CHECK_FALSE(fs::exists(root));
}

TEST_CASE("a failed run in an existing directory keeps what was there") {
  const fs::path dir = fresh_dir("existing");
  fs::create_directories(dir);
  std::ofstream(dir / "altitude.csv") << "old";
  {
    OutputBatch batch(dir);
    std::ofstream(batch.stage("altitude.csv")) << "new, half-written";
    // destroyed without commit()
  }
  std::ifstream in(dir / "altitude.csv");
  std::string content;
  std::getline(in, content);
  CHECK(content == "old");
  CHECK(files_in(dir) == 1);
  fs::remove_all(dir);
}

TEST_CASE("temporaries a killed run left are removed by the next batch, a live one's are kept") {
  const fs::path dir = fresh_dir("orphans");
  fs::create_directories(dir);
  // A pid that is not running: a child that has exited and been reaped.
  const pid_t gone = ::fork();
  if (gone == 0) ::_exit(0);
  REQUIRE(gone > 0);
  REQUIRE(::waitpid(gone, nullptr, 0) == gone);
  const fs::path orphan = dir / (".altitude.csv.tmp-" + std::to_string(gone));
  const fs::path live = dir / (".altitude.csv.tmp-" + std::to_string(::getppid()));  // our parent runs
  const fs::path user = dir / ".notes.tmp-draft";                                     // not ours at all
  for (const auto& p : {orphan, live, user}) std::ofstream(p) << "x";
  {
    OutputBatch batch(dir);
    std::ofstream(batch.stage("a.csv")) << "a";
    batch.commit();
  }
  CHECK_FALSE(fs::exists(orphan));
  CHECK(fs::exists(live));
  CHECK(fs::exists(user));
  CHECK(fs::exists(dir / "a.csv"));
  fs::remove_all(dir);
}

TEST_CASE("a tracked run removes what the same producer wrote there before and did not write again, nothing else") {
  const fs::path dir = fresh_dir("manifest");
  const auto run = [&](const std::string& producer, std::vector<std::string> names) {
    OutputBatch batch(dir);
    batch.track_as(producer);
    for (const auto& n : names) std::ofstream(batch.stage(n)) << producer;
    batch.commit();
    std::vector<std::string> removed;
    for (const auto& p : batch.removed()) removed.push_back(p.filename().string());
    return removed;
  };
  CHECK(run("simulate fig5", {"events.csv", "segregation.png", "final.xyz"}).empty());
  fs::create_directories(dir);
  std::ofstream(dir / "notes.txt") << "the user's own file";
  CHECK(run("simulate other", {"other.csv"}).empty());
  // The same scene again, now without its figure: the old figure goes, the rest stays.
  CHECK(run("simulate fig5", {"events.csv", "final.xyz"}) == std::vector<std::string>{"segregation.png"});
  CHECK_FALSE(fs::exists(dir / "segregation.png"));
  CHECK(fs::exists(dir / "notes.txt"));
  CHECK(fs::exists(dir / "other.csv"));
  // A file another producer rewrote belongs to it now: the first producer no longer removes it.
  CHECK(run("simulate other", {"other.csv", "final.xyz"}).empty());
  CHECK(run("simulate fig5", {"events.csv"}).empty());
  CHECK(fs::exists(dir / "final.xyz"));
  // Without track_as nothing is removed (e.g. the benchmarks, which write into ".").
  {
    OutputBatch untracked(dir);
    std::ofstream(untracked.stage("bench.csv")) << "x";
    untracked.commit();
    CHECK(untracked.removed().empty());
  }
  CHECK(run("simulate other", {"other.csv"}) == std::vector<std::string>{"final.xyz"});
  CHECK(fs::exists(dir / "bench.csv"));
  CHECK(fs::exists(dir / "events.csv"));
  fs::remove_all(dir);
}

TEST_CASE("a progress line says how far, how long and how much longer") {
  CHECK(format_progress("bounce fig1", 250, 1000, "bead-periods", 3.0) ==
        "bounce fig1: 25.0% (250/1000 bead-periods), 3 s elapsed, ETA 9 s");
  CHECK(format_progress("x", 0, 10, "steps", 0.5) == "x: 0.0% (0/10 steps), 500 ms elapsed, ETA ?");
}

TEST_CASE("a quiet progress prints nothing") {
  std::FILE* sink = std::tmpfile();
  {
    Progress p("x", 10, "steps", ProgressOptions{.quiet = true, .delay_seconds = 0.0}, sink);
    for (int i = 0; i <= 10; ++i) p.update(i);
  }
  CHECK(std::ftell(sink) == 0);
  std::fclose(sink);
}

TEST_CASE("a plain (non-terminal) progress prints whole lines") {
  std::FILE* sink = std::tmpfile();
  {
    Progress p("x", 10, "steps", ProgressOptions{.delay_seconds = 0.0, .plain_step = 0.5}, sink);
    for (int i = 0; i <= 10; ++i) p.update(i);
  }
  std::rewind(sink);
  char buffer[512] = {};
  const std::size_t n = std::fread(buffer, 1, sizeof buffer - 1, sink);
  const std::string text(buffer, n);
  CHECK(text.find('\r') == std::string::npos);
  CHECK(text.find("x: 100.0% (10/10 steps)") != std::string::npos);
  CHECK(text.back() == '\n');
  std::fclose(sink);
}
