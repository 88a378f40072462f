#include "syncseg/cli.hpp"

#include <cstdio>
#include <iostream>
#include <string>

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

}  // namespace

int run_app(CLI::App& app, int argc, const char* const* argv) {
  try {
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
