// `syncseg bench python`: the cost of calling the library through the Python module
// (tools/python/) against the C++ call it wraps. A python3 child times syncseg.window(...,
// attractor=False) and syncseg.closed_forms(...) from Python, and the module's own C++
// timers (_bench_find_windows, _bench_closed_forms) the same calls inside C++; the medians
// and their ratio are reported. The interpreter and the module's folder default to the
// build's (configured by tools/python/CMakeLists.txt).

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <unistd.h>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/io/json.hpp"

#ifndef SYNCSEG_PYTHON_EXECUTABLE
#define SYNCSEG_PYTHON_EXECUTABLE ""
#endif
#ifndef SYNCSEG_PYTHON_MODULE_DIR
#define SYNCSEG_PYTHON_MODULE_DIR ""
#endif

namespace syncseg::tools {
namespace {

// The child's script: medians in seconds, as one JSON line on stdout.
constexpr const char* kScript = R"(import json, statistics, sys, time
import syncseg
from syncseg import _syncseg as native
repeats, batch = int(sys.argv[1]), int(sys.argv[2])
def timed(call):
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        call()
        out.append(time.perf_counter() - t0)
    return out
syncseg.window(eps=0.5, H=0.5, f=50.0, attractor=False)  # warm-up
def closed_batch():
    for _ in range(batch):
        syncseg.closed_forms(0.5, 0.5)
result = {
    "window_python": statistics.median(timed(lambda: syncseg.window(eps=0.5, H=0.5, f=50.0, attractor=False))),
    "window_cpp": statistics.median(native._bench_find_windows(repeats, 0.5, 0.5, 50.0)),
    "closed_python": statistics.median(timed(closed_batch)) / batch,
    "closed_cpp": statistics.median(native._bench_closed_forms(repeats, batch, 0.5, 0.5)),
}
print(json.dumps(result))
)";

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct BenchPythonFlags {
  std::string python = SYNCSEG_PYTHON_EXECUTABLE, module_dir = SYNCSEG_PYTHON_MODULE_DIR;
  int repeats = 21, batch = 20000;
};

void run_bench_python(const BenchPythonFlags& flags) {
  if (flags.module_dir.empty() || !std::filesystem::exists(std::filesystem::path(flags.module_dir) / "syncseg"))
    throw InputError(fmt::format("--module: '{}' holds no syncseg package (build the Python module, tools/python/, "
                                 "or give its folder)",
                                 flags.module_dir));
  if (flags.repeats < 1) throw InputError(fmt::format("--repeats: {} is out of range: allowed >= 1", flags.repeats));
  if (flags.batch < 1) throw InputError(fmt::format("--batch: {} is out of range: allowed >= 1", flags.batch));
  const std::filesystem::path script =
      std::filesystem::temp_directory_path() / fmt::format("syncseg-bench-python-{}.py", ::getpid());
  { std::ofstream(script) << kScript; }
  const std::string command = fmt::format("PYTHONPATH={} {} {} {} {}", shell_quoted(flags.module_dir),
                                          shell_quoted(flags.python.empty() ? "python3" : flags.python),
                                          shell_quoted(script.string()), flags.repeats, flags.batch);
  std::string output;
  int status = -1;
  if (FILE* child = ::popen(command.c_str(), "r")) {
    char buffer[4096];
    while (std::size_t n = std::fread(buffer, 1, sizeof buffer, child)) output.append(buffer, n);
    status = ::pclose(child);
  }
  std::error_code ec;
  std::filesystem::remove(script, ec);
  if (status != 0) throw RunError(fmt::format("bench python: the python3 child failed (status {})", status));
  Json r;
  try {
    r = parse_json(output);
  } catch (const std::exception& e) {
    throw RunError(fmt::format("bench python: unreadable child output ({}): {}", e.what(), output));
  }
  const double wp = r["window_python"], wc = r["window_cpp"], cp = r["closed_python"], cc = r["closed_cpp"];
  fmt::print("bench python: median of {} calls each; the Python call against the C++ call it wraps\n", flags.repeats);
  fmt::print("  window(eps=0.5, H=0.5, f=50, attractor=False): Python {:.4g} ms, ps::find_windows {:.4g} ms; "
             "ratio {:.3f}, overhead {:.3g} ms a call\n",
             wp * 1e3, wc * 1e3, wp / wc, (wp - wc) * 1e3);
  fmt::print("  closed_forms(0.5, 0.5) (a trivial call, mean of {} per sample): Python {:.4g} µs, "
             "ps::closed_form_window {:.4g} µs; overhead {:.3g} µs a call\n",
             flags.batch, cp * 1e6, cc * 1e6, (cp - cc) * 1e6);
}

}  // namespace

void register_bench_python(CLI::App& bench, const Invocation&) {
  auto flags = std::make_shared<BenchPythonFlags>();
  CLI::App* sub = bench.add_subcommand(
      "python", "The Python module's call overhead: syncseg.window and syncseg.closed_forms from Python against the "
                "C++ calls they wrap (medians, ratio).");
  sub->add_option("--python", flags->python, "the interpreter the module is built for")->capture_default_str();
  sub->add_option("--module", flags->module_dir, "the folder holding the syncseg package (PYTHONPATH)")
      ->capture_default_str();
  sub->add_option("--repeats", flags->repeats, "timed calls (median)")->capture_default_str();
  sub->add_option("--batch", flags->batch, "closed_forms calls per timed sample")->capture_default_str();
  sub->callback([flags] { run_bench_python(*flags); });
}

}  // namespace syncseg::tools
