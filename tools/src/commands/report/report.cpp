// `syncseg report`: the group of reports, with their shared flags; each report is its own file.

#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/commands/report/report.hpp"

namespace syncseg::tools {

void register_report(CLI::App& app, const Invocation& invocation) {
  auto flags = std::make_shared<ReportFlags>();
  CLI::App* report =
      app.add_subcommand("report", "Reports on the toolkit itself: how accurate and how stable its results are.");
  report->require_subcommand(1);
  report->add_option("--out", flags->out, "folder for the report's files")->capture_default_str();
  CLI::Option* full = report->add_flag("--full", flags->full, "add the expensive cases");
  report->add_flag("--quick", flags->quick, "leave out the slowest default cases")->excludes(full);
  report->add_flag("-q,--quiet", flags->quiet, "no progress on stderr");
  register_report_stability(*report, invocation, flags);
  register_report_accuracy(*report, invocation, flags);
}

}  // namespace syncseg::tools
