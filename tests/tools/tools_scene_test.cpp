// The schema-checked scene reader: every bad input is one line naming file:line (or the
// flag) and the key, and nothing reaches a run with a value the schema or core rejects.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/scene/bounce_scene.hpp"
#include "syncseg/tools/scene/scene_document.hpp"

using namespace syncseg::tools;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// The InputError message of reading `text` as a bounce scene ("" when it reads fine).
std::string error_of(const std::string& text) {
  try {
    SceneDocument doc = SceneDocument::from_string(text, "scene.toml");
    doc.check(bounce_scene_schema());
    (void)read_bounce_scene(doc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

BounceScene read(SceneDocument& doc) {
  doc.check(bounce_scene_schema());
  return read_bounce_scene(doc);
}

}  // namespace

TEST_CASE("an unknown key reports its line, the table's allowed keys and the closest one") {
  const std::string e = error_of("name = \"x\"\n[drive]\namplitude = 0.1\nfrequncy = 50\n");
  CHECK_THAT(e, StartsWith("scene.toml:4: unknown key 'drive.frequncy'"));
  CHECK_THAT(e, Contains("did you mean 'drive.frequency'?"));
  CHECK_THAT(e, Contains("allowed keys in [drive]: amplitude, frequency"));
  CHECK(e.find('\n') == std::string::npos);
}

TEST_CASE("an unknown top-level key or table is caught too, with a suggestion only when plausible") {
  CHECK_THAT(error_of("gravty = 980\n"), StartsWith("scene.toml:1: unknown key 'gravty' (did you mean 'gravity'?)"));
  CHECK_THAT(error_of("\n[drve]\namplitude = 0.1\n"), StartsWith("scene.toml:2: unknown key 'drve' (did you mean 'drive'?)"));
  const std::string far = error_of("completely_unrelated = 1\n");
  CHECK_THAT(far, StartsWith("scene.toml:1: unknown key 'completely_unrelated'; allowed keys at the top level:"));
}

TEST_CASE("a wrong type names the expected and the found type") {
  CHECK(error_of("[drive]\nfrequency = \"fifty\"\n") ==
        "scene.toml:2: key 'drive.frequency' has the wrong type: expected a number, got a string (\"fifty\")");
  CHECK(error_of("[run]\nperiods = 2.5\n") ==
        "scene.toml:2: key 'run.periods' has the wrong type: expected an integer, got a floating-point number (2.5)");
  CHECK_THAT(error_of("drive = 3\n"), StartsWith("scene.toml:1: key 'drive' has the wrong type: expected a table"));
  // An integer is a fine number.
  CHECK(error_of("[drive]\nfrequency = 60\n").empty());
}

TEST_CASE("out-of-range values name the key, the value and the allowed range") {
  SECTION("a range the schema enforces") {
    CHECK(error_of("[species.A]\nbeads = 0\n") ==
          "scene.toml:2: key 'species.A.beads' = 0 is out of range: allowed [1, 100000]");
  }
  SECTION("a physics range core's validate() enforces, at the line of the key") {
    CHECK_THAT(error_of("[drive]\namplitude = 0.1\nfrequency = -50\n"),
               StartsWith("scene.toml:3: key 'drive.frequency' = -50 is out of range: allowed > 0"));
    CHECK_THAT(error_of("[gap]\nH = 0\n"), StartsWith("scene.toml:2: key 'gap.H' = 0 is out of range: allowed > 0"));
  }
  SECTION("core's per-species restitution error is mapped to that species' key") {
    CHECK_THAT(error_of("[species.A]\nrestitution = 0.5\n[species.B]\nrestitution = 1.2\n"),
               StartsWith("scene.toml:4: key 'species.B.restitution' = 1.2 is out of range: allowed [0, 1]"));
  }
  SECTION("a string outside its choices gets a suggestion") {
    CHECK(error_of("[observe.figure]\nstyle = \"specie\"\n") ==
          "scene.toml:2: key 'observe.figure.style' = \"specie\" is out of range: allowed one of \"beads\", "
          "\"species\"; did you mean \"species\"?");
  }
  SECTION("a number written non-zero that underflows to 0 is rejected, not read as 0") {
    CHECK(error_of("[drive]\namplitude = 1e-999 # tiny\n") ==
          "scene.toml:2: key 'drive.amplitude' = 1e-999 underflows to 0 in double precision (allowed: 0, or a "
          "magnitude of at least 4.9e-324)");
    CHECK_THAT(error_of("[observe.snapshots]\ntimes = [0.0, -3e-400]\n"),
               StartsWith("scene.toml:2: key 'observe.snapshots.times' element 2 = -3e-400 underflows to 0"));
    CHECK(error_of("[drive]\namplitude = 0.0e-999\n").empty());  // zero written as zero
  }
  SECTION("non-finite numbers are rejected") {
    CHECK_THAT(error_of("[initial]\nspeed = inf\n"), StartsWith("scene.toml:2: key 'initial.speed' = inf is out of range"));
  }
}

TEST_CASE("of several problems the first in the file is reported, whatever the key order") {
  // toml++ iterates keys sorted; 'zzz' (line 1) sorts after 'amplitude' (line 3).
  const std::string e = error_of("zzz = 1\n[drive]\namplitude = \"big\"\n");
  CHECK_THAT(e, StartsWith("scene.toml:1: unknown key 'zzz'"));
}

TEST_CASE("a TOML syntax error gives file:line") {
  const std::string e = error_of("[drive]\namplitude = 0.1\nfrequency = = 50\n");
  CHECK_THAT(e, StartsWith("scene.toml:3: TOML syntax error:"));
  CHECK(e.find('\n') == std::string::npos);
}

TEST_CASE("a missing scene file is reported with its name") {
  CHECK_THROWS_WITH(SceneDocument::from_file("/nonexistent/scene.toml"),
                    StartsWith("/nonexistent/scene.toml: cannot open scene file"));
}

TEST_CASE("a directory given as the scene is refused, not run with the defaults") {
  const auto dir = std::filesystem::temp_directory_path();
  CHECK_THROWS_WITH(SceneDocument::from_file(dir), dir.string() + ": is a directory, not a scene file");
}

TEST_CASE("an empty scene file, or one of comments only, is refused, not run with the defaults") {
  const auto dir = std::filesystem::temp_directory_path() / "syncseg_empty_scene_test";
  std::filesystem::create_directories(dir);
  for (const std::string text : {"", "# a comment only\n\n"}) {
    const auto file = dir / "scene.toml";
    std::ofstream(file) << text;
    CHECK_THROWS_WITH(SceneDocument::from_file(file),
                      file.string() + ": the scene file holds no keys; give the scene's keys, or leave the scene "
                                      "out to run the defaults");
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("flags override scene values and own the messages about them") {
  SceneDocument doc = SceneDocument::from_string("[drive]\namplitude = 0.1\nfrequency = 50\n", "scene.toml");
  doc.check(bounce_scene_schema());
  SECTION("an override replaces the value") {
    doc.set("drive.amplitude", 0.12, "--gamma");
    doc.set("run.periods", std::int64_t{100}, "--periods");
    const BounceScene scene = read(doc);
    CHECK(scene.ensemble.plates.drive.amplitude == 0.12);
    CHECK(scene.ensemble.plates.drive.frequency == 50.0);
    CHECK(scene.ensemble.recorded_periods == 100);
    CHECK(doc.origin("drive.amplitude") == "--gamma");
    CHECK(doc.origin("drive.frequency") == "scene.toml:3");
  }
  SECTION("an out-of-range flag value is reported against the flag") {
    doc.set("drive.amplitude", -1.0, "--gamma");
    CHECK_THROWS_WITH(read(doc), StartsWith("--gamma: key 'drive.amplitude' = -1 is out of range: allowed >= 0"));
  }
  SECTION("a flag of the wrong type is reported against the flag") {
    doc.set("species.A.beads", 2.5, "--beads");
    CHECK_THROWS_WITH(read(doc), StartsWith("--beads: key 'species.A.beads' has the wrong type"));
  }
}

TEST_CASE("without a scene every value is core's default or the schema's") {
  SceneDocument doc = SceneDocument::empty();
  const BounceScene scene = read(doc);
  const syncseg::core::BeadPlateParams core_defaults;
  CHECK(scene.ensemble.plates.drive.amplitude == core_defaults.drive.amplitude);
  CHECK(scene.ensemble.plates.drive.frequency == core_defaults.drive.frequency);
  CHECK(scene.ensemble.plates.room == core_defaults.room);
  CHECK(scene.ensemble.plates.gravity == core_defaults.gravity);
  REQUIRE(scene.ensemble.species.size() == 1);
  CHECK(scene.ensemble.species[0].name == "A");
  CHECK(scene.ensemble.species[0].restitution == core_defaults.restitution);
  CHECK(scene.name == "bounce");
  CHECK(scene.output_dir == "out/bounce");
  CHECK_FALSE(scene.writes_anything());
  CHECK(doc.origin("drive.amplitude") == "defaults");
}

TEST_CASE("observables are on exactly when their table is present") {
  SceneDocument doc = SceneDocument::from_string("name = \"t\"\n[observe.impacts]\n[observe.altitude]\n"
                                                 "samples_per_period = 7\n", "s.toml");
  doc.ensure_table("observe.figure", "--observe");
  const BounceScene scene = read(doc);
  REQUIRE(scene.altitude);
  CHECK(scene.altitude->samples_per_period == 7);
  CHECK(scene.impacts);
  CHECK_FALSE(scene.phase_spread);
  REQUIRE(scene.figure);
  CHECK(scene.figure->style == FigureStyle::Beads);
  CHECK(scene.output_dir == "out/t");
}

TEST_CASE("species are read from named tables, bad names are rejected") {
  SceneDocument doc = SceneDocument::from_string(
      "[species.B]\nrestitution = 0.8\nbeads = 3\n[species.A]\nrestitution = 0.5\nbeads = 2\n", "s.toml");
  const BounceScene scene = read(doc);
  REQUIRE(scene.ensemble.species.size() == 2);
  CHECK(scene.ensemble.species[0].name == "A");
  CHECK(scene.ensemble.species[1].beads == 3);
  CHECK(scene.ensemble.bead_count() == 5);
  CHECK_THAT(error_of("[species.\"a b\"]\nbeads = 1\n"), StartsWith("scene.toml:1: 'a b' is not a valid name"));
}

TEST_CASE("effective values list every parameter with its unit, defaults included") {
  SceneDocument doc = SceneDocument::from_string("[drive]\namplitude = 0.12\n", "s.toml");
  const BounceScene scene = read(doc);
  const Metadata m = bounce_scene_metadata(doc, scene);
  auto find = [&](const std::string& key) {
    for (const auto& e : m)
      if (e.key == key) return e;
    FAIL("no metadata key " << key);
    return MetadataEntry{};
  };
  CHECK(find("drive.amplitude").value == "0.12");
  CHECK(find("drive.amplitude").unit == "bead diameters");
  CHECK(find("drive.frequency").value == "50");
  CHECK(find("species.A.restitution").value == "0.5");
  CHECK(find("name").value == "bounce");  // from_string has no file name to default to
  CHECK(find("output.dir").value == "out/bounce");
  for (const auto& e : m) CHECK(e.key.rfind("observe.", 0) != 0);  // no observable asked for
}

TEST_CASE("the printed schema lists every key with its default and range") {
  const std::string s = format_schema(bounce_scene_schema());
  CHECK_THAT(s, Contains("drive.frequency"));
  CHECK_THAT(s, Contains("species.<name>.restitution"));
  CHECK_THAT(s, Contains("observe.figure.style"));
  CHECK_THAT(s, Contains("allowed [1, 100000]"));
}

TEST_CASE("closest_match suggests typos and nothing else") {
  const std::vector<std::string> keys = {"amplitude", "frequency"};
  CHECK(closest_match("frequncy", keys) == "frequency");
  CHECK(closest_match("Amplitude", keys) == "amplitude");
  CHECK(closest_match("gravity", keys).empty());
}
