// Regression: a scene file was read whole before any check, so `syncseg window /dev/zero`
// read until memory ran out. A scene file is now read up to kMaxSceneBytes and refused
// beyond, naming the file.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/scene/scene_document.hpp"
#include "syncseg/tools/scene/simulate_scene.hpp"

using namespace syncseg::tools;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

TEST_CASE("a device that never ends is refused as a scene file, and read no further than the cap") {
  REQUIRE(fs::exists("/dev/zero"));
  CHECK_THROWS_WITH(SceneDocument::from_file("/dev/zero"),
                    StartsWith("/dev/zero: larger than a scene file may be (allowed at most 4 MiB)"));
  // The species lookup before the schema is built reads through the same cap (and leaves
  // the refusal to from_file).
  CHECK(scene_species("/dev/zero") == std::vector<std::string>{"A", "B"});
}

TEST_CASE("a scene file just under the cap is read, one just over is refused") {
  const fs::path dir = fs::temp_directory_path() / "syncseg_regression_scene_size";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string key = "name = \"big\"\n";
  {
    std::ofstream out(dir / "under.toml", std::ios::binary);
    out << key << std::string(kMaxSceneBytes - key.size(), '\n');
  }
  CHECK(fs::file_size(dir / "under.toml") == kMaxSceneBytes);
  CHECK(read_scene_text(dir / "under.toml").size() == kMaxSceneBytes);
  {
    std::ofstream out(dir / "over.toml", std::ios::binary);
    out << key << std::string(kMaxSceneBytes + 1 - key.size(), '\n');
  }
  CHECK_THROWS_WITH(read_scene_text(dir / "over.toml"), Contains("over.toml: larger than a scene file may be"));
  fs::remove_all(dir);
}
