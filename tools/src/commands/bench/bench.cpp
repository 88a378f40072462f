// `syncseg bench`: the group of benchmarks; each lives in its own file (bench_core.cpp, bench_ps.cpp, bench_edmd.cpp, python.cpp).

#include "syncseg/tools/commands/commands.hpp"

namespace syncseg::tools {

void register_bench(CLI::App& app, const Invocation& invocation) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks: speed together with the accuracy achieved.");
  bench->require_subcommand(1);
  register_bench_core(*bench, invocation);
  register_bench_ps(*bench, invocation);
  register_bench_edmd(*bench, invocation);
  register_bench_python(*bench, invocation);
  register_bench_sweep(*bench, invocation);
}

}  // namespace syncseg::tools
