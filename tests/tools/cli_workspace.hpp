#pragma once
// For the end-to-end tests: runs the built `syncseg` program in a private directory and
// captures its exit status, stdout and stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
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

// A hidden file left in an output directory: a temporary (the manifest of outputs is not one).
inline bool is_leftover_temporary(const fs::path& p) {
  const std::string name = p.filename().string();
  return !name.empty() && name[0] == '.' && name != syncseg::tools::OutputBatch::kManifestName;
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
