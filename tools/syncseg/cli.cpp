#include "syncseg/cli.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "syncseg/errors.hpp"
#include "syncseg/text.hpp"

namespace syncseg::tools {
namespace {

// "syncseg bench core": the subcommand path that was being parsed, for the help hint.
std::string command_path(const CLI::App& app) {
  std::string path = app.get_name();
  const CLI::App* current = &app;
  while (true) {
    const auto subs = current->get_subcommands();
    if (subs.empty()) break;
    current = subs.front();
    path += " " + current->get_name();
  }
  return path;
}

// What CLI11 lets through or words badly: an empty value ("--gamma ''" or "--gamma=") would
// convert to 0, and an unknown subcommand is reported as a missing one.
void check_arguments(const CLI::App& app, int argc, const char* const* argv) {
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg.empty())
      throw InputError(fmt::format("{}: empty value{} (give a value, or leave the flag out)", app.get_name(),
                                   k > 1 && argv[k - 1][0] == '-' ? fmt::format(" for {}", argv[k - 1]) : ""));
    if (arg.rfind("--", 0) == 0 && arg.back() == '=')
      throw InputError(fmt::format("{}: empty value for {} (give a value, or leave the flag out)", app.get_name(),
                                   arg.substr(0, arg.size() - 1)));
  }
  if (argc >= 2 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      const std::string guess = closest_match(argv[1], names);
      throw InputError(fmt::format("{}: unknown subcommand '{}'{}; the subcommands: {}", app.get_name(), argv[1],
                                   guess.empty() ? "" : " (did you mean '" + guess + "'?)", join(names)));
    }
  }
}

}  // namespace

int run_app(CLI::App& app, int argc, const char* const* argv) {
  try {
    check_arguments(app, argc, argv);
    app.parse(argc, argv);
    return int(ExitCode::Ok);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == int(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version
    std::cerr << command_path(app) << ": " << one_line(e.what()) << " (see '" << command_path(app)
              << " --help')" << std::endl;
    return int(ExitCode::BadInput);
  } catch (const InputError& e) {
    std::cout.flush();
    std::cerr << one_line(e.what()) << std::endl;
    return int(ExitCode::BadInput);
  } catch (const RunError& e) {
    std::cout.flush();
    std::cerr << command_path(app) << ": run failed: " << one_line(e.what()) << std::endl;
    return int(ExitCode::RunFailed);
  } catch (const std::exception& e) {
    std::cout.flush();
    std::cerr << command_path(app) << ": internal error: " << one_line(e.what()) << std::endl;
    return int(ExitCode::RunFailed);
  }
}

}  // namespace syncseg::tools
