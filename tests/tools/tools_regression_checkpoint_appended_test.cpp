// Regression: a checkpoint with bytes appended was refused as "truncated"; it says now
// that it is longer than it was written, and a truncated one how much is missing.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/run/checkpoint.hpp"

using namespace syncseg::tools;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

std::string refusal(const fs::path& path) {
  try {
    read_checkpoint_file(path, CheckpointKind::Simulate);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a checkpoint longer or shorter than written is refused, saying which") {
  const fs::path dir = fs::temp_directory_path() / "syncseg_regression_checkpoint_appended";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path path = dir / "checkpoint.bin";
  write_checkpoint_file(path, CheckpointKind::Simulate, std::string(100, 'p'));
  REQUIRE(read_checkpoint_file(path, CheckpointKind::Simulate) == std::string(100, 'p'));
  const auto size = fs::file_size(path);

  std::ofstream(path, std::ios::binary | std::ios::app) << "x";
  CHECK_THAT(refusal(path), Contains("1 byte more than it was written with"));
  CHECK_THAT(refusal(path), !Contains("truncated"));

  fs::resize_file(path, size - 3);
  CHECK_THAT(refusal(path), Contains("truncated: 3 bytes short"));
  fs::remove_all(dir);
}
