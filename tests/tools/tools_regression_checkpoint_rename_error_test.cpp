// Regression (issue 16, item 1): a checkpoint whose rename into place failed said
// "cannot move checkpoint into place at o/checkpoint.bin: Success": the error code was
// overwritten by the clean-up that removed the temporary. The cause is now kept. (Fails on
// the old code: the message ends in "Success".)

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/run/checkpoint.hpp"

namespace fs = std::filesystem;
using namespace syncseg::tools;
using Catch::Matchers::Contains;

TEST_CASE("regression: a checkpoint that cannot be moved into place says why", "[tools]") {
  const fs::path dir = fs::temp_directory_path() / ("syncseg_checkpoint_rename_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  // The checkpoint's place is taken by a folder that is not empty: rename(2) refuses.
  fs::create_directories(dir / "checkpoint.bin");
  std::ofstream(dir / "checkpoint.bin" / "inside") << "x";
  std::string message;
  try {
    write_checkpoint_file(dir / "checkpoint.bin", CheckpointKind::Simulate, "payload");
  } catch (const RunError& e) {
    message = e.what();
  }
  CHECK_THAT(message, Contains("cannot move checkpoint into place at " + (dir / "checkpoint.bin").string()));
  CHECK_THAT(message, !Contains("Success"));
  CHECK_THAT(message, Contains(std::make_error_code(std::errc::is_a_directory).message()));
  // The temporary is removed all the same.
  for (const auto& e : fs::directory_iterator(dir)) CHECK(e.path().filename() == "checkpoint.bin");
  fs::remove_all(dir);
}
