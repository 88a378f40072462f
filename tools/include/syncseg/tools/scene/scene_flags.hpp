#pragma once
// Command-line flags that set scene keys, each written once: where it is declared, with
// its key. The flag is added to the subcommand with the help "<key>: <help>"; apply() sets
// the key of every flag given, in the order declared, with the flag as the value's origin
// (so an error reads "--t-end: key 'run.t_end' = -1 is out of range: ...").
//
//   SceneFlags flags;
//   flags.value<double>(sub, "--t-end", "run.t_end", "simulated time of each run");
//   flags.flag(sub, "--keep-checkpoint", "run.keep_checkpoint", "keep the last checkpoint");
//   ...                                   // CLI11 parses
//   flags.apply(doc);                     // the scene as the flags amend it

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "syncseg/tools/scene/scene_document.hpp"

namespace syncseg::tools {

/// The option's canonical long name ("--frequency" for -f, --f and --frequency).
std::string long_flag_name(const CLI::Option* opt);

class SceneFlags {
 public:
  /// `names VALUE` sets `key`. T: double, std::int64_t, std::string or std::vector<double>
  /// (comma-separated).
  template <class T>
  CLI::Option* value(CLI::App& sub, const std::string& names, const std::string& key, const std::string& help) {
    auto held = std::make_shared<T>();
    CLI::Option* opt = sub.add_option(names, *held, help_of(key, help));
    if constexpr (std::is_same_v<T, std::vector<double>>) opt->delimiter(',');
    bind(opt, [held, key](SceneDocument& doc, const std::string& flag) { doc.set(key, *held, flag); });
    return opt;
  }
  /// `names` (no value) sets the boolean `key` to true.
  CLI::Option* flag(CLI::App& sub, const std::string& names, const std::string& key, const std::string& help);
  /// `--x,!--no-x` sets the boolean `key` to true or false; the origin is the flag given.
  CLI::Option* toggle(CLI::App& sub, const std::string& on, const std::string& off, const std::string& key,
                      const std::string& help);
  /// A flag whose value sets several keys, or needs the scene to say which: `set` runs in
  /// apply() when `opt` was given, with its long name.
  void bind(CLI::Option* opt, std::function<void(SceneDocument&, const std::string& flag)> set);

  /// Sets the key of every flag given.
  void apply(SceneDocument& doc) const;

 private:
  // "run.t_end: simulated time ..."; a help that qualifies the key ("(comma-separated)",
  // "= true ...") follows it with a space.
  static std::string help_of(const std::string& key, const std::string& help) {
    if (help.empty()) return key;
    return key + (help[0] == '(' || help[0] == '=' ? " " : ": ") + help;
  }
  struct Binding {
    CLI::Option* opt;
    std::function<void(SceneDocument&, const std::string&)> set;
  };
  std::vector<Binding> bindings_;
};

/// --observe a,b: add the tables observe.a, observe.b (each must be one of `allowed`).
void apply_observe(SceneDocument& doc, const std::vector<std::string>& what, const std::vector<std::string>& allowed);

/// The scene a subcommand runs: the file (none: every key at its default) checked against
/// `schema` (the file's own problems first, with its line numbers), then amended by the
/// flags given and by --observe `observe` (each one of `observables`), then checked again
/// (the flags' values).
SceneDocument load_scene(const std::string& file, const TableSpec& schema, const SceneFlags& flags,
                         const std::vector<std::string>& observe = {},
                         const std::vector<std::string>& observables = {});

}  // namespace syncseg::tools
