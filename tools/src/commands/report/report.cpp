// `syncseg report`: the group of reports; each sub-subcommand lives in its own file here.

#include "syncseg/tools/commands/commands.hpp"

namespace syncseg::tools {

void register_report(CLI::App& app, const Invocation& invocation) {
  CLI::App* report = app.add_subcommand("report", "Reports: how accurate and how stable the results are.");
  report->require_subcommand(1);
  register_report_accuracy(*report, invocation);
}

}  // namespace syncseg::tools
