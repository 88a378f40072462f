#pragma once
// The two ways a run can fail, and the exit codes the program maps them to.

#include <stdexcept>

namespace syncseg::tools {

enum class ExitCode : int {
  Ok = 0,
  RunFailed = 1,  ///< the input was fine but the run could not complete (I/O, engine failure)
  BadInput = 2    ///< a scene, a flag or the environment was wrong: nothing was run or written
};

/// Bad input: the message is one complete line, starting with where the input came from
/// ("scene.toml:7: ..." or "--gamma: ..."), so it is printed as is.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run that started and could not finish (an output could not be written, the engine
/// reported a failure, gnuplot failed). Outputs of a failed run are never left behind.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace syncseg::tools
