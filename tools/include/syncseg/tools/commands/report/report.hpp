#pragma once
// `syncseg report <what>`: the project's reports on itself, one file each under
// tools/src/commands/report/. They share the flags below, given after the report's name
// (`syncseg report stability --out dir`).

#include <filesystem>
#include <memory>

#include <CLI/CLI.hpp>

#include "syncseg/tools/io/run_info.hpp"

namespace syncseg::tools {

struct ReportFlags {
  std::filesystem::path out = "out/report";  ///< where the report's files go
  bool full = false;   ///< add the expensive cases (minutes to an hour)
  bool quick = false;  ///< leave out the slowest default cases (seconds)
  bool quiet = false;  ///< no progress on stderr
};

/// `syncseg report stability`: the stiff and extreme cases (tools/report/stability_cases.hpp).
void register_report_stability(CLI::App& report, const Invocation& invocation, std::shared_ptr<const ReportFlags> flags);

/// `syncseg report accuracy`: work-precision diagrams, error against run time, per section
/// (commands/report/accuracy*.cpp); --out, --full and -q from `flags`, its own --section,
/// --jobs, --no-figures and --keep-script.
void register_report_accuracy(CLI::App& report, const Invocation& invocation, std::shared_ptr<const ReportFlags> flags);

}  // namespace syncseg::tools
