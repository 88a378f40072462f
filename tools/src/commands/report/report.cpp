// `syncseg report`: the group of reports; each lives in its own file(s) of this folder.

#include "syncseg/tools/commands/commands.hpp"

namespace syncseg::tools {

void register_report(CLI::App& app, const Invocation& invocation) {
  CLI::App* report = app.add_subcommand("report", "Reports: how accurate and how stable the methods are.");
  report->require_subcommand(1);
  register_report_accuracy(*report, invocation);
}

}  // namespace syncseg::tools
