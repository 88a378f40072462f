#pragma once
// The two ways a run can fail, and the exit codes the program maps them to.

#include <stdexcept>
#include <string>

namespace syncseg::tools {

enum class ExitCode : int {
  Ok = 0,
  RunFailed = 1,  ///< the input was fine but the run could not complete (I/O, engine failure)
  BadInput = 2,   ///< a scene, a flag or the environment was wrong: nothing was run or written
  /// Stopped by SIGTERM, SIGINT or SIGHUP with a checkpoint written (EX_TEMPFAIL, "try
  /// again"): a job script requeues with --resume.
  Interrupted = 75
};

/// Bad input: the message is one complete line, starting with where the input came from
/// ("scene.toml:7: ..." or "--gamma: ..."), so it is printed as is.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "<origin>: <text> is not a number as a scene file writes one (TOML's syntax, e.g. ...)":
/// a flag's value (or a Python keyword's) that is not of its scene key's type (`integer`: an
/// integer key). The one wording of it, for the CLI's flags and the Python module's keywords.
InputError not_a_scene_number(const std::string& origin, const std::string& text, bool integer);

/// A run that started and could not finish (an output could not be written, the engine
/// reported a failure, gnuplot failed). Outputs of a failed run are never left behind.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run stopped by a signal at a checkpoint (exit 75, ExitCode::Interrupted): the message
/// is one line ("interrupted by SIGTERM: checkpoint written to ...; resume with --resume").
/// No outputs are written.
class InterruptedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace syncseg::tools
