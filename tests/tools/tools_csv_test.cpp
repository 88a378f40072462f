// CSV output: `# key = value [unit]` lines, one header row, then rows of shortest
// round-trip numbers; and the run metadata every header starts with.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/run_info.hpp"

using namespace syncseg::tools;
using Catch::Matchers::StartsWith;

namespace {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path scratch_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("syncseg_csv_test_" + std::to_string(::getpid()) + "_" + name);
}

}  // namespace

TEST_CASE("the CSV header is metadata lines, then the column row") {
  const Metadata m = {{"program", "syncseg 0.1.0", ""}, {"drive.amplitude", "0.1", "bead diameters"}};
  CHECK(csv_header(m, {"t", "z"}) == "# program = syncseg 0.1.0\n# drive.amplitude = 0.1 [bead diameters]\nt,z\n");
}

TEST_CASE("metadata values stay on one line") {
  const Metadata m = {{"description", "two\nlines", ""}};
  CHECK(csv_header(m, {"a"}) == "# description = two; lines\na\n");
}

TEST_CASE("fields: shortest round-trip numbers, quoted text only when needed") {
  CHECK(csv_field(0.1) == "0.1");
  CHECK(csv_field(50.0) == "50");
  CHECK(csv_field(1e-16) == "1e-16");
  CHECK(std::stod(csv_field(0.1 + 0.2)) == 0.1 + 0.2);
  CHECK(csv_field(std::nan("")) == "nan");
  CHECK(csv_field("A") == "A");
  CHECK(csv_field("a,b") == "\"a,b\"");
  CHECK(csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
}

TEST_CASE("CsvWriter writes the header and rows of mixed fields") {
  const auto path = scratch_file("rows.csv");
  {
    CsvWriter csv(path, {{"seed", "1", ""}}, {"t", "bead", "species", "z"});
    csv.row(0.02, 3, "A", 0.25);
    csv.row(0.04, std::int64_t{4}, std::string("B"), -0.1);
    CHECK(csv.rows() == 2);
    csv.close();
  }
  CHECK(read_all(path) == "# seed = 1\nt,bead,species,z\n0.02,3,A,0.25\n0.04,4,B,-0.1\n");
  std::filesystem::remove(path);
}

TEST_CASE("a row with the wrong number of fields is a programming error") {
  const auto path = scratch_file("bad.csv");
  CsvWriter csv(path, {}, {"a", "b"});
  CHECK_THROWS_AS(csv.row(1.0), std::logic_error);
  csv.close();
  std::filesystem::remove(path);
}

TEST_CASE("run metadata: program version, command line, scene, UTC date, units") {
  const Invocation inv = Invocation::from_argv(
      4, std::array<const char*, 4>{"/build/tools/syncseg", "bounce", "my scene.toml", "--gamma=0.12"}.data());
  CHECK(inv.command_line() == "syncseg bounce 'my scene.toml' --gamma=0.12");
  const Metadata m = run_metadata(inv, "my scene.toml");
  REQUIRE(m.size() >= 5);
  CHECK(m[0].key == "program");
  CHECK_THAT(m[0].value, StartsWith("syncseg " + program_version()));
  CHECK(m[1].key == "command");
  CHECK(m[2].value == "my scene.toml");
  CHECK(m[3].key == "date");
  // YYYY-MM-DDTHH:MM:SSZ
  const std::string& date = m[3].value;
  REQUIRE(date.size() == 20);
  for (std::size_t i = 0; i < date.size(); ++i) {
    const char expected = i == 4 || i == 7 ? '-' : i == 10 ? 'T' : i == 13 || i == 16 ? ':' : i == 19 ? 'Z' : '0';
    if (expected == '0')
      CHECK(std::isdigit(static_cast<unsigned char>(date[i])));
    else
      CHECK(date[i] == expected);
  }
  CHECK(m[4].key == "units");
}

TEST_CASE("format_number: the shortest round trip, and -0 reads as 0") {
  CHECK(format_number(0.1) == "0.1");
  CHECK(format_number(1e-300) == "1e-300");
  CHECK(std::stod(format_number(0.1 + 0.2)) == 0.1 + 0.2);
  CHECK(format_number(-0.0) == "0");
  CHECK(format_number(-2.5) == "-2.5");
}
