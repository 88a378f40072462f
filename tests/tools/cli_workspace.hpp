#pragma once
// For the end-to-end tests: runs the built `syncseg` program in a private directory and
// captures its exit status, stdout and stderr.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "syncseg/tools/io/output.hpp"
#include "syncseg_program.hpp"

namespace syncseg_test {

namespace fs = std::filesystem;

inline std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

// A file's lines but the header lines that differ between two runs of one scene (the date
// and the command line).
inline std::string without_run_lines(const std::string& text) {
  std::string out;
  for (const auto& line : lines_of(text))
    if (line.rfind("# date = ", 0) != 0 && line.rfind("# command = ", 0) != 0) out += line + "\n";
  return out;
}

// The data rows (and the column row) of a CSV, without its "# key = value" header.
inline std::vector<std::string> data_rows(const std::string& csv) {
  std::vector<std::string> out;
  for (const auto& line : lines_of(csv))
    if (!line.empty() && line[0] != '#') out.push_back(line);
  return out;
}

// A hidden file left in an output directory: a temporary (the manifest of outputs is not one).
inline bool is_leftover_temporary(const fs::path& p) {
  const std::string name = p.filename().string();
  return !name.empty() && name[0] == '.' && name != syncseg::tools::OutputBatch::kManifestName;
}

inline bool have_gnuplot() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

// The exit status ctest reads as "skipped" (SKIP_RETURN_CODE of the executables that use it,
// tests/tools/CMakeLists.txt).
inline constexpr int kSkippedStatus = 77;

// First thing in a test case that needs gnuplot: without it, says so on stderr and exits
// with kSkippedStatus, so that ctest shows the case as skipped rather than passed (ctest
// runs one test case per process). CI has gnuplot: there the case runs.
inline void skip_without_gnuplot(const char* what) {
  if (have_gnuplot()) return;
  std::fprintf(stderr, "SKIPPED: %s needs gnuplot, which is not on PATH\n", what);
  std::exit(kSkippedStatus);
}

// Every subcommand that writes files, with the flags that make it quick and make it write
// (for the checks of where outputs go, which come before any work).
inline const char* const kWritingCommands[] = {"bounce --periods 1", "window --csv", "windows-map", "fig3",
                                               "simulate --t-end 0.01",
                                               "phase-diagram --frequencies 50 --amplitudes 0.1"};

struct Result {
  int status = -1;
  std::string out, err;
};

// `syncseg <args...>` started in `dir` without waiting for it (stdout and stderr to
// <name>.out, <name>.err there), to be signalled or waited for. Killed at destruction if
// still running.
class Spawned {
 public:
  Spawned(const fs::path& dir, const std::string& name, const std::vector<std::string>& args)
      : out_(dir / (name + ".out")), err_(dir / (name + ".err")) {
    std::vector<std::string> all = {SYNCSEG_PROGRAM};
    all.insert(all.end(), args.begin(), args.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      std::vector<char*> argv;
      for (auto& a : all) argv.push_back(a.data());
      argv.push_back(nullptr);
      if (::chdir(dir.c_str()) != 0 || !std::freopen(out_.c_str(), "w", stdout) ||
          !std::freopen(err_.c_str(), "w", stderr))
        ::_exit(127);
      ::execv(SYNCSEG_PROGRAM, argv.data());
      ::_exit(127);
    }
  }
  ~Spawned() {
    if (pid_ > 0 && !waited_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }
  Spawned(const Spawned&) = delete;
  Spawned& operator=(const Spawned&) = delete;

  pid_t pid() const { return pid_; }
  bool started() const { return pid_ > 0; }
  void signal(int sig) const { ::kill(pid_, sig); }
  std::string err() const { return read_all(err_); }
  /// Polls `ready` every millisecond until it holds or `timeout` passes (generous: a loaded
  /// CI machine is slow); false on timeout or when the process ended first.
  bool wait_until(const std::function<bool()>& ready, std::chrono::seconds timeout) const {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < timeout) {
      if (ready()) return true;
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        ended_early_ = status;
        return ready();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }
  /// The raw wait status (WIFEXITED, WIFSIGNALED ...), once the process has ended.
  int wait() {
    if (waited_) return status_;
    waited_ = true;
    if (ended_early_) return status_ = *ended_early_;
    ::waitpid(pid_, &status_, 0);
    return status_;
  }
  /// Exit status, -1 when ended by a signal.
  int exit_status() {
    const int raw = wait();
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }

 private:
  fs::path out_, err_;
  pid_t pid_ = -1;
  mutable std::optional<int> ended_early_;
  bool waited_ = false;
  int status_ = 0;
};

// A private directory per test case (ctest runs them as separate, possibly parallel, processes).
class Workspace {
 public:
  explicit Workspace(const std::string& name)
      : dir_(fs::temp_directory_path() / ("syncseg_cli_test_" + std::to_string(::getpid()) + "_" + name)) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~Workspace() { fs::remove_all(dir_); }
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
  const fs::path& dir() const { return dir_; }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  // Runs `syncseg <args>` in the workspace; `env` is prepended (e.g. "PATH=/x:$PATH").
  Result run(const std::string& args, const std::string& env = "") const {
    const std::string command = "cd '" + dir_.string() + "' && " + env + (env.empty() ? "" : " ") + "'" +
                                SYNCSEG_PROGRAM + "' " + args + " > stdout.txt 2> stderr.txt";
    const int raw = std::system(command.c_str());
    Result r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = read_all(dir_ / "stdout.txt");
    r.err = read_all(dir_ / "stderr.txt");
    return r;
  }

 private:
  fs::path dir_;
};

}  // namespace syncseg_test
