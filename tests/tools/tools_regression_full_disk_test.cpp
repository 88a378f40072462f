// Regression (issue 16, item 2): on a nearly full disk `bounce`, `windows-map` and
// `phase-diagram` said "wrote ….png" and exited 0, leaving a PNG cut inside its IDAT chunk
// (gnuplot exits 0 when its image cannot be written). Now the image is checked whole, and a
// cut one fails the run: exit 1, "No space left on device", no output left behind.
//
// The full disk is a small tmpfs mounted in a mount namespace of the run's own (unshare), so
// that nothing outlives the test; where the machine allows no such mount, the cases are
// skipped (ctest shows them skipped, exit code kSkipped), never passed.

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>

#include "cli_workspace.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using syncseg_test::Result;
using syncseg_test::Workspace;

namespace {

constexpr int kSkipped = 77;  // the tests' SKIP_RETURN_CODE (tests/tools/CMakeLists.txt)
constexpr std::uintmax_t kPage = 4096;  // tmpfs allocates whole pages

std::uintmax_t pages(std::uintmax_t bytes) { return (bytes + kPage - 1) / kPage * kPage; }

bool have_gnuplot() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

// The prefix that runs the program with `disk` (in the workspace) a tmpfs of `bytes`; what
// the run leaves on it is listed in <disk>.left (the tmpfs goes with the namespace).
std::string on_tmpfs(const std::string& disk, std::uintmax_t bytes) {
  return "unshare --map-root-user --mount sh -c 'mount -t tmpfs -o size=" + std::to_string(bytes) + " tmpfs " + disk +
         " || exit 99; \"$0\" \"$@\"; status=$?; find " + disk + " -mindepth 1 > " + disk + ".left; exit $status'";
}

void skip_unless_tmpfs_can_be_mounted(const Workspace& ws) {
  fs::create_directories(ws.dir() / "probe_disk");
  const std::string probe =
      "cd '" + ws.dir().string() + "' && " + on_tmpfs("probe_disk", 64 * 1024) + " true 2>/dev/null";
  if (have_gnuplot() && std::system(probe.c_str()) == 0) return;
  const char* why = have_gnuplot() ? "cannot mount a tmpfs in a mount namespace (unshare --map-root-user --mount)"
                                    : "no gnuplot on PATH";
  std::cerr << "SKIPPED: " << why << ": the full disk cannot be set up here\n";
  fs::remove_all(ws.dir());  // std::exit skips the workspace's destructor
  std::exit(kSkipped);
}

// Runs `command --out <folder>` once on the workspace's disk to measure what it writes, then
// on a tmpfs whose room `room_for` (the measured files: name, size) makes.
template <class RoomFor>
Result run_out_of_room(const Workspace& ws, const std::string& command, RoomFor room_for) {
  const Result measured = ws.run(command + " --out measured");
  INFO(measured.err);
  REQUIRE(measured.status == 0);
  std::uintmax_t room = 0;
  for (const auto& e : fs::directory_iterator(ws.dir() / "measured")) room += room_for(e.path(), e.file_size());
  fs::create_directories(ws.dir() / "disk");
  return ws.run(command + " --out disk/out", on_tmpfs("disk", room));
}

// The same with room for all it writes but half of the PNG.
Result run_with_the_png_out_of_room(const Workspace& ws, const std::string& command) {
  bool png = false;
  // Room for every file but half of the PNG, and for gnuplot's log and a checkpoint's temporary.
  const Result r = run_out_of_room(ws, command, [&](const fs::path& file, std::uintmax_t size) {
    if (file.extension() != ".png") return pages(size) + (file.extension() == ".gp" ? 2 * kPage : 0);
    png = true;
    return pages(size / 2);
  });
  CHECK(png);
  return r;
}

// Exit 1 naming the cause, and no output left (but for phase-diagram's checkpoint, kept by design).
void check_failed_whole(const Workspace& ws, const Result& r) {
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Contains("No space left on device"));
  CHECK_THAT(r.err, Contains(".png"));
  CHECK_THAT(r.out, !Contains("wrote"));
  for (const auto& left : syncseg_test::lines_of(syncseg_test::read_all(ws.dir() / "disk.left"))) {
    INFO("left on the disk: " << left);
    CHECK((left == "disk/out" || left == "disk/out/checkpoint.bin"));
  }
}

const char* kBounceScene = R"(name = "b"
[species.A]
restitution = 0.5
beads = 3
[run]
transient = 0
periods = 3
[observe.figure]
keep_script = true
)";

const char* kWindowsMapScene = R"(name = "wm"
[species.A]
restitution = 0.5
[axis]
name = "f"
spacing = "log"
from = 20.0
to = 100.0
count = 4
[window]
gamma_low = 1e-4
gamma_high = 1.0
[observe.figure]
keep_script = true
)";

const char* kPhaseDiagramScene = R"(name = "pd"
[system]
beads = 36
box = 6
[run]
t_end = 0.2
[observe.figure]
keep_script = true
)";

}  // namespace

TEST_CASE("bounce: a PNG the disk has no room for fails the run, leaving nothing") {
  const Workspace ws("full_disk_bounce");
  skip_unless_tmpfs_can_be_mounted(ws);
  ws.write("b.toml", kBounceScene);
  check_failed_whole(ws, run_with_the_png_out_of_room(ws, "bounce b.toml -q"));
}

TEST_CASE("windows-map and phase-diagram: a PNG the disk has no room for fails the run") {
  const std::pair<const char*, std::string> runs[] = {
      {kWindowsMapScene, "windows-map scene.toml -q"},
      {kPhaseDiagramScene, "phase-diagram scene.toml -q --frequencies 50 --amplitudes 0.1"}};
  for (const auto& [scene, command] : runs) {
    INFO(command);
    const Workspace ws("full_disk_map");
    skip_unless_tmpfs_can_be_mounted(ws);
    ws.write("scene.toml", scene);
    check_failed_whole(ws, run_with_the_png_out_of_room(ws, command));
  }
}

TEST_CASE("bounce: a gnuplot script the disk has no room for names the cause") {
  const Workspace ws("full_disk_script");
  skip_unless_tmpfs_can_be_mounted(ws);
  ws.write("b.toml", kBounceScene);
  // Room for half of the script (inline data, tens of kilobytes) and nothing else.
  const Result r = run_out_of_room(ws, "bounce b.toml -q", [](const fs::path& file, std::uintmax_t size) {
    return file.extension() == ".gp" ? pages(size / 2) : std::uintmax_t(0);
  });
  INFO(r.out << r.err);
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Contains(".gp"));
  CHECK_THAT(r.err, Contains(": No space left on device"));
}
