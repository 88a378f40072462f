#include "syncseg/tools/cli/cli.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"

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

// Every comma-separated piece of `text` is a number ("50", "1e3,2", "-5").
bool all_numbers(const std::string& text) {
  for (const std::string& piece : split(text, ',')) {
    if (piece.empty()) return false;
    char* end = nullptr;
    (void)std::strtod(piece.c_str(), &end);
    if (end != piece.c_str() + piece.size()) return false;
  }
  return true;
}

// A number flag's value read as a scene file reads it, by TOML's rules and parser ("50",
// "-0.5", "1e3", "1_000", "0x10", "inf"; not "016", ".5", "16." or "0x1p4", which CLI11 alone
// would take), and written back in the decimal form CLI11 reads as the same number.
std::string as_scene_number(const CLI::Option& option, const std::string& piece, bool integer) {
  const std::string flag = "--" + option.get_lnames().back();
  std::optional<toml::table> parsed;
  try {
    parsed = toml::parse("v = " + piece);
  } catch (const toml::parse_error&) {
  }
  const toml::node* value = parsed && parsed->size() == 1 ? parsed->get("v") : nullptr;
  if (value && value->is_integer()) return std::to_string(value->as_integer()->get());
  if (value && value->is_floating_point() && !integer) return fmt::format("{}", value->as_floating_point()->get());
  throw not_a_scene_number(flag, piece, integer);
}

// What CLI11 lets through or words badly: an empty value ("--gamma ''" or "--gamma=") would
// convert to 0, an unknown subcommand is reported as a missing one, and a comma-separated
// list drops its empty items ("--amplitudes 0.1,,0.2" read as two) and concatenates a
// repeated flag ("--sizes 1e3 --sizes 1e4" read as one list of two). Returns the arguments
// with every number flag's value as as_scene_number reads it.
std::vector<std::string> check_arguments(const CLI::App& app, int argc, const char* const* argv) {
  std::vector<std::string> args(argv, argv + argc);
  const CLI::App* current = &app;  // the subcommand whose flags follow
  std::vector<const CLI::Option*> lists_seen;
  int list_value_at = -1;  // the argument that was a list flag's value
  std::string list_flag, list_value;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg.empty())
      throw InputError(fmt::format("{}: empty value{} (give a value, or leave the flag out)", app.get_name(),
                                   k > 1 && argv[k - 1][0] == '-' ? fmt::format(" for {}", argv[k - 1]) : ""));
    if (arg.rfind("--", 0) == 0 && arg.back() == '=')
      throw InputError(fmt::format("{}: empty value for {} (give a value, or leave the flag out)", app.get_name(),
                                   arg.substr(0, arg.size() - 1)));
    if (arg[0] != '-') {
      const auto named = current->get_subcommands([&](const CLI::App* sub) { return sub->get_name() == arg; });
      if (!named.empty()) {
        current = named.front();
        continue;
      }
    }
    const std::size_t eq = arg.rfind("--", 0) == 0 ? arg.find('=') : std::string::npos;
    const std::string value = eq == std::string::npos ? arg : arg.substr(eq + 1);
    const std::string flag = eq != std::string::npos ? arg.substr(0, eq)
                             : k > 1 && argv[k - 1][0] == '-' ? std::string(argv[k - 1])
                                                              : std::string();
    const CLI::Option* option = flag.empty() ? nullptr : current->get_option_no_throw(flag);
    const std::string type = option ? option->get_type_name() : std::string();
    const bool is_value = eq != std::string::npos || arg[0] != '-' ||
                          (arg.size() > 1 && (std::isdigit(static_cast<unsigned char>(arg[1])) || arg[1] == '.'));
    // "--values 20 50": a list takes one token, and a number after it is not a scene file.
    if (list_value_at == k - 1 && eq == std::string::npos && is_value && all_numbers(arg))
      throw InputError(fmt::format("{}: {} takes one comma-separated list: {} follows its value {} (allowed: {} {},{})",
                                   app.get_name(), list_flag, arg, list_value, list_flag, list_value, arg));
    if (option && option->get_delimiter() == ',' && is_value) {
      if (std::find(lists_seen.begin(), lists_seen.end(), option) != lists_seen.end())
        throw InputError(fmt::format("{}: {} is given more than once (again as {}; allowed: one comma-separated list)",
                                     app.get_name(), flag, value));
      lists_seen.push_back(option);
      list_value_at = k;
      list_flag = flag;
      list_value = value;
      const auto items = split(value, ',');
      for (std::size_t i = 0; i < items.size(); ++i)
        if (items[i].empty())
          throw InputError(fmt::format("{}: {} = {}: item {} is empty (allowed: a comma-separated list with no empty item)",
                                       app.get_name(), flag, value, i + 1));
    }
    const bool integer = type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0;
    const bool number = integer || type.rfind("FLOAT", 0) == 0;
    std::vector<std::string> read_as;
    for (const std::string& piece : split(value, ',')) {  // lists are comma-separated
      if (underflows_to_zero(piece))
        throw InputError(fmt::format("{}: {} = {} underflows to 0 in double precision (allowed: 0, or a magnitude "
                                     "of at least 4.9e-324)",
                                     app.get_name(), flag.empty() ? "a value" : flag, piece));
      // CLI11 clamps an integer beyond 64 bits to the largest one, and the range check would then
      // quote that instead of what was typed.
      if (integer && !piece.empty() && piece.find_first_not_of("+-0123456789") == std::string::npos) {
        errno = 0;
        if (type[0] == 'U')
          (void)std::strtoull(piece.c_str(), nullptr, 10);
        else
          (void)std::strtoll(piece.c_str(), nullptr, 10);
        if (errno == ERANGE)
          throw InputError(fmt::format("{}: {} = {} does not fit a 64-bit integer (see --scene-keys for the allowed "
                                       "range)",
                                       app.get_name(), flag, piece));
      }
      if (number && is_value) read_as.push_back(as_scene_number(*option, piece, integer));
    }
    if (number && is_value) args[std::size_t(k)] = (eq == std::string::npos ? "" : flag + "=") + join(read_as, ",");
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
  return args;
}

// A comma-separated list takes its one token: CLI11 would also take the space-separated
// tokens after it ("--values 20 50,,60"), which check_arguments does not see as the flag's.
void one_token_per_list(CLI::App& app) {
  for (CLI::Option* option : app.get_options())
    if (option->get_delimiter() == ',') option->allow_extra_args(false);
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) one_token_per_list(*sub);
}

}  // namespace

int run_app(CLI::App& app, int argc, const char* const* argv) {
  try {
    one_token_per_list(app);
    const std::vector<std::string> args = check_arguments(app, argc, argv);
    std::vector<const char*> read_as;
    for (const auto& a : args) read_as.push_back(a.c_str());
    app.parse(argc, read_as.data());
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
  } catch (const InterruptedError& e) {
    std::cout.flush();
    std::cerr << command_path(app) << ": " << one_line(e.what()) << std::endl;
    return int(ExitCode::Interrupted);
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

InputError not_a_scene_number(const std::string& origin, const std::string& text, bool integer) {
  // Worded as a scene's value is ("<origin>: ..."), the flag (or keyword) being the origin.
  return InputError(fmt::format("{}: {} is not {} as a scene file writes one (TOML's syntax, e.g. {})", origin, text,
                                integer ? "an integer" : "a number",
                                integer ? "100, -3, 1_000, 0x10" : "50, -0.5, 1e3, 1_000, inf"));
}

}  // namespace syncseg::tools
