// io/file: checked writes keep the cause of a failure (errno), and png_defect tells a whole
// PNG from one cut anywhere or with a corrupted chunk length.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/io/file.hpp"

using namespace syncseg::tools;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// A whole 2 x 1 grey PNG (signature, IHDR, IDAT, IEND), made with Python's zlib.
const std::string kWholePng(
    "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x02\x00\x00\x00\x01\x08\x00\x00"
    "\x00\x00\xd1\x49\x20\x56\x00\x00\x00\x0b\x49\x44\x41\x54\x78\x9c\x63\x60\xf8\x0f\x00\x01\x02\x01\x00\x42\xbe"
    "\xbc\x68\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82",
    68);
constexpr std::size_t kIdatLengthAt = 33;  // the IDAT chunk's length field: after signature (8) and IHDR (25)

fs::path scratch_file(const std::string& name) {
  return fs::temp_directory_path() / ("syncseg_file_test_" + std::to_string(::getpid()) + "_" + name);
}

}  // namespace

TEST_CASE("png_defect: a whole PNG has none") { CHECK_FALSE(png_defect(kWholePng)); }

TEST_CASE("png_defect: a PNG cut at any byte is refused") {
  for (std::size_t size = 0; size < kWholePng.size(); ++size) {
    INFO("cut to " << size << " bytes");
    CHECK(png_defect(kWholePng.substr(0, size)));
  }
  CHECK_THAT(*png_defect(kWholePng.substr(0, 45)), Contains("cut inside chunk IDAT"));
}

TEST_CASE("png_defect: a corrupted chunk length, a bad CRC, bytes after IEND are refused") {
  for (const unsigned char length : {0x00, 0x0a, 0x0c, 0x20, 0xff}) {
    std::string png = kWholePng;
    png[kIdatLengthAt + 3] = char(length);
    INFO("IDAT length " << int(length));
    CHECK(png_defect(png));
  }
  std::string huge = kWholePng;
  huge[kIdatLengthAt] = char(0x80);
  CHECK_THAT(*png_defect(huge), Contains("beyond the PNG limit"));
  std::string flipped = kWholePng;
  flipped[kIdatLengthAt + 8] ^= 1;  // a byte of IDAT's data
  CHECK_THAT(*png_defect(flipped), Contains("CRC"));
  CHECK_THAT(*png_defect(kWholePng + "x"), Contains("after the IEND chunk"));
  CHECK_THAT(*png_defect("GIF89a" + kWholePng.substr(6)), Contains("no PNG signature"));
}

TEST_CASE("figure_defect reads the file and checks it by its first bytes") {
  // Told by content, not name (a batch temporary ends in .tmp-<pid>).
  const fs::path png = scratch_file("figure.png.tmp-1"), svg = scratch_file("figure.svg.tmp-1");
  write_file(png, kWholePng.substr(0, 60));
  CHECK(figure_defect(png));
  write_file(png, kWholePng);
  CHECK_FALSE(figure_defect(png));
  write_file(svg, "<svg>\n<g/>\n");
  CHECK(figure_defect(svg));
  write_file(svg, "<svg>\n<g/>\n</svg>\n");
  CHECK_FALSE(figure_defect(svg));
  fs::remove(png);
  fs::remove(svg);
}

TEST_CASE("write_file writes the bytes, and names the path and errno's cause when it cannot") {
  const fs::path file = scratch_file("text");
  write_file(file, "two\nlines\n");
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  CHECK(text.str() == "two\nlines\n");
  fs::remove(file);
  // /dev/full refuses every write with ENOSPC, as a full disk does.
  CHECK_THROWS_WITH(write_file("/dev/full", "x"), "cannot write /dev/full: No space left on device");
  CHECK_THROWS_AS(write_file(scratch_file("missing") / "x", "x"), RunError);
}
