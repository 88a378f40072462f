// Regression (issue 16, item 5): a scene name or an --out folder name over 255 bytes (the
// file system's NAME_MAX) was exit 1, "internal error: … File name too long", after the run.
// Now every output path is checked before any work: exit 2 with one line naming the key, the
// value's length and the limit, and nothing written.

#include <catch2/catch.hpp>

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

void check_refused(const Result& r, const std::string& key, const std::string& length) {
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_THAT(r.err, Contains("key '" + key + "'"));
  CHECK_THAT(r.err, Contains(length + " bytes"));
  CHECK_THAT(r.err, !Contains("internal error"));
}

}  // namespace

TEST_CASE("a scene name too long for the files made from it is refused up front") {
  const Workspace ws("name_length");
  ws.write("long.toml", "name = \"" + std::string(300, 'n') + "\"\n");
  for (const std::string command : syncseg_test::kWritingCommands) {
    INFO(command);
    const Result r = ws.run(command + " long.toml -q");
    check_refused(r, "name", "(300");
    CHECK_THAT(r.err, Contains("NAME_MAX"));
  }
  CHECK_FALSE(fs::exists(ws.dir() / "out"));
}

TEST_CASE("an --out folder name over NAME_MAX is refused up front") {
  const Workspace ws("out_component_length");
  for (const std::string command : syncseg_test::kWritingCommands) {
    INFO(command);
    const Result r = ws.run(command + " -q --out x/" + std::string(256, 'd'));
    check_refused(r, "output.dir", "of 256");
    CHECK_THAT(r.err, StartsWith("--out: "));
    CHECK_THAT(r.err, Contains("allowed at most 255 bytes"));
  }
  CHECK_FALSE(fs::exists(ws.dir() / "x"));
}

TEST_CASE("an --out path over PATH_MAX is refused up front") {
  const Workspace ws("out_path_length");
  std::string deep;
  for (int k = 0; k < 20; ++k) deep += std::string(250, 'p') + "/";  // 5020 bytes, each component allowed
  for (const std::string command : syncseg_test::kWritingCommands) {
    INFO(command);
    const Result r = ws.run(command + " -q --out " + deep);
    check_refused(r, "output.dir", "(5020");
    CHECK_THAT(r.err, Contains("PATH_MAX"));
  }
  CHECK_FALSE(fs::exists(ws.dir() / std::string(250, 'p')));
}
