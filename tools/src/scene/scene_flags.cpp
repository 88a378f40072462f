#include "syncseg/tools/scene/scene_flags.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"

namespace syncseg::tools {

std::string long_flag_name(const CLI::Option* opt) { return "--" + opt->get_lnames().back(); }

CLI::Option* SceneFlags::flag(CLI::App& sub, const std::string& names, const std::string& key,
                              const std::string& help) {
  auto given = std::make_shared<bool>(false);  // CLI11 needs somewhere to put it; count() says it was given
  CLI::Option* opt = sub.add_flag(names, *given, help_of(key, help));
  bind(opt, [key, given](SceneDocument& doc, const std::string& flag) { doc.set(key, true, flag); });
  return opt;
}

CLI::Option* SceneFlags::toggle(CLI::App& sub, const std::string& on, const std::string& off, const std::string& key,
                                const std::string& help) {
  auto held = std::make_shared<bool>(false);
  CLI::Option* opt = sub.add_flag(on + ",!" + off, *held, help_of(key, help));
  opt->multi_option_policy(CLI::MultiOptionPolicy::Throw);  // "--x --no-x": say which, do not guess
  bind(opt, [held, key, on, off](SceneDocument& doc, const std::string&) { doc.set(key, *held, *held ? on : off); });
  return opt;
}

void SceneFlags::bind(CLI::Option* opt, std::function<void(SceneDocument&, const std::string&)> set) {
  bindings_.push_back({opt, std::move(set)});
}

void SceneFlags::apply(SceneDocument& doc) const {
  for (const auto& b : bindings_)
    if (b.opt->count() > 0) b.set(doc, long_flag_name(b.opt));
}

void apply_observe(SceneDocument& doc, const std::vector<std::string>& what, const std::vector<std::string>& allowed) {
  for (const auto& w : what) {
    if (std::find(allowed.begin(), allowed.end(), w) == allowed.end()) {
      const std::string guess = closest_match(w, allowed);
      throw InputError(fmt::format("--observe: '{}' is not an observable{}; allowed: {}", w,
                                   guess.empty() ? "" : " (did you mean '" + guess + "'?)", join(allowed)));
    }
    doc.ensure_table("observe." + w, "--observe");
  }
}

SceneDocument load_scene(const std::string& file, const TableSpec& schema, const SceneFlags& flags,
                         const std::vector<std::string>& observe, const std::vector<std::string>& observables) {
  SceneDocument doc = file.empty() ? SceneDocument::empty() : SceneDocument::from_file(file);
  doc.check(schema);
  flags.apply(doc);
  apply_observe(doc, observe, observables);
  doc.check(schema);
  return doc;
}

}  // namespace syncseg::tools
