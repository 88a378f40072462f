#include "syncseg/tools/scene/scene_document.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"

namespace syncseg::tools {
namespace {

std::string node_kind(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

// The value as written in TOML, for messages ("-50", "\"fifty\"", "true").
std::string node_text(const toml::node& node) {
  if (const auto* s = node.as_string()) return "\"" + s->get() + "\"";
  if (const auto* i = node.as_integer()) return std::to_string(i->get());
  if (const auto* f = node.as_floating_point()) return format_number(f->get());
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  if (node.is_table()) return "{...}";
  if (node.is_array()) return "[...]";
  std::ostringstream out;
  node.visit([&](const auto& n) { out << n; });
  return out.str();
}

bool valid_entry_name(std::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

std::string join_path(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

// A problem found by check(), kept until all are known so the first in the file wins.
struct Problem {
  std::uint32_t line;  // 0 for values set by flags: reported after the file's
  std::string message;
};

struct ProblemFound {
  Problem problem;
};

// toml++ reads a float that underflows ("1e-999") as 0: find such values from their text.
void refuse_underflows(const toml::table& table, std::string_view text, const std::string& source_name,
                       const std::string& prefix) {
  const auto token_at = [&](const toml::source_position& where) -> std::string {
    std::size_t pos = 0;
    for (std::uint32_t line = 1; line < where.line && pos != std::string_view::npos; ++line) {
      pos = text.find('\n', pos);
      if (pos != std::string_view::npos) ++pos;
    }
    if (pos == std::string_view::npos || where.column == 0) return {};
    pos += where.column - 1;
    if (pos >= text.size()) return {};
    const std::size_t end = text.find_first_of(" \t\r\n,]}#", pos);
    return std::string(text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos));
  };
  const auto check = [&](const toml::node& node, const std::string& path, const auto& self) -> void {
    if (const auto* t = node.as_table()) {
      for (auto&& [key, child] : *t) self(child, join_path(path, key.str()), self);
    } else if (const auto* a = node.as_array()) {
      for (std::size_t i = 0; i < a->size(); ++i) self(*a->get(i), fmt::format("{}[{}]", path, i), self);
    } else if (const auto* f = node.as_floating_point(); f && f->get() == 0.0) {
      const std::string token = token_at(node.source().begin);
      if (underflows_to_zero(token)) {
        // A list element is named as fail_out_of_range names it: "key 'list' element i+1".
        std::string what = fmt::format("key '{}'", path);
        if (const std::size_t open = path.rfind('['); !path.empty() && path.back() == ']' && open != std::string::npos)
          what = fmt::format("key '{}' element {}", path.substr(0, open),
                             std::stoull(path.substr(open + 1, path.size() - open - 2)) + 1);
        throw InputError(fmt::format("{}:{}: {} = {} underflows to 0 in double precision (allowed: 0, or a "
                                     "magnitude of at least 4.9e-324)",
                                     source_name, node.source().begin.line, what, token));
      }
    }
  };
  for (auto&& [key, child] : table) check(child, join_path(prefix, key.str()), check);
}

}  // namespace

std::string read_scene_text(const std::filesystem::path& file) {
  // A directory opens as an empty stream: it would run the defaults under its name.
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw InputError(fmt::format("{}: is a directory, not a scene file", file.string()));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open scene file: {}", file.string(), std::strerror(errno)));
  // Read in pieces up to one byte past the cap: a device never ends, so its size says nothing.
  std::string text;
  char piece[1 << 16];
  while (text.size() <= kMaxSceneBytes && in.read(piece, sizeof piece).gcount() > 0)
    text.append(piece, std::size_t(in.gcount()));
  if (text.size() > kMaxSceneBytes)
    throw InputError(fmt::format("{}: larger than a scene file may be (allowed at most {} MiB): is it the right file?",
                                 file.string(), kMaxSceneBytes >> 20));
  return text;
}

SceneDocument SceneDocument::from_file(const std::filesystem::path& file) {
  SceneDocument doc;
  doc.file_ = file;
  doc.source_name_ = file.string();
  const std::string text = read_scene_text(file);
  try {
    doc.root_ = toml::parse(text, doc.source_name_);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: TOML syntax error: {} (column {})", doc.source_name_,
                                 e.source().begin.line, one_line(e.description()), e.source().begin.column));
  }
  refuse_underflows(doc.root_, text, doc.source_name_, "");
  // An empty file (or one of comments only) is most likely the wrong file or a truncated one:
  // running the defaults under its name would hide that.
  if (doc.root_.empty())
    throw InputError(fmt::format("{}: the scene file holds no keys; give the scene's keys, or leave the scene out "
                                 "to run the defaults",
                                 doc.source_name_));
  return doc;
}

SceneDocument SceneDocument::from_string(std::string_view text, std::string source_name) {
  SceneDocument doc;
  doc.source_name_ = std::move(source_name);
  try {
    doc.root_ = toml::parse(text, doc.source_name_);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: TOML syntax error: {} (column {})", doc.source_name_,
                                 e.source().begin.line, one_line(e.description()), e.source().begin.column));
  }
  refuse_underflows(doc.root_, text, doc.source_name_, "");
  return doc;
}

SceneDocument SceneDocument::empty() { return SceneDocument{}; }

void SceneDocument::set(std::string_view path, ScalarValue value, std::string origin) {
  const auto parts = split(path, '.');
  toml::table* table = &root_;
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked = join_path(walked, parts[i]);
    toml::node* next = table->get(parts[i]);
    if (!next) next = &table->insert_or_assign(parts[i], toml::table{}).first->second;
    if (!next->is_table())
      throw InputError(fmt::format("{}: cannot set '{}': {} is {}, not a table", origin, std::string(path),
                                   location(next->source()) + " key '" + walked + "'", node_kind(*next)));
    table = next->as_table();
  }
  std::visit(
      [&](const auto& v) {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::vector<double>>) {
          toml::array list;
          for (const double x : v) list.push_back(x);
          table->insert_or_assign(parts.back(), std::move(list));
        } else {
          table->insert_or_assign(parts.back(), v);
        }
      },
      value);
  set_by_[std::string(path)] = std::move(origin);
}

void SceneDocument::ensure_table(std::string_view path, std::string origin) {
  const auto parts = split(path, '.');
  toml::table* table = &root_;
  std::string walked;
  for (const auto& part : parts) {
    walked = join_path(walked, part);
    toml::node* next = table->get(part);
    if (!next) {
      next = &table->insert_or_assign(part, toml::table{}).first->second;
      set_by_[walked] = origin;
    }
    if (!next->is_table())
      throw InputError(fmt::format("{}: cannot add [{}]: {} key '{}' is {}, not a table", origin, std::string(path),
                                   location(next->source()), walked, node_kind(*next)));
    table = next->as_table();
  }
}

std::string SceneDocument::location(const toml::source_region& where) const {
  if (source_name_.empty()) return "defaults";
  if (where.begin.line == 0) return source_name_;
  return fmt::format("{}:{}", source_name_, where.begin.line);
}

const toml::node* SceneDocument::find(std::string_view path) const {
  const toml::node* node = &root_;
  for (const auto& part : split(path, '.')) {
    const auto* table = node->as_table();
    if (!table) return nullptr;
    node = table->get(part);
    if (!node) return nullptr;
  }
  return node;
}

std::string SceneDocument::origin(std::string_view path) const {
  // The most specific thing known: the flag that set the key, the key's line, or the
  // line of the nearest enclosing table that is in the file. A list element ("axis.values[1]")
  // is found by its list.
  std::string prefix(path.substr(0, path.find('[')));
  while (true) {
    if (const auto it = set_by_.find(prefix); it != set_by_.end()) return it->second;
    if (const toml::node* node = find(prefix); node && node->source().begin.line > 0) return location(node->source());
    const auto dot = prefix.rfind('.');
    if (dot == std::string::npos) break;
    prefix.resize(dot);
  }
  return source_name_.empty() ? "defaults" : source_name_;
}

void SceneDocument::fail(std::string_view path, const std::string& message) const {
  throw InputError(origin(path) + ": " + message);
}

void SceneDocument::fail_out_of_range(std::string_view path, const std::string& value,
                                      const std::string& allowed) const {
  // "axis.values[1]" (0-based) is reported as the schema's list checks word it: "element 2".
  if (const auto open = path.find('['); open != std::string_view::npos && path.back() == ']') {
    const std::string index(path.substr(open + 1, path.size() - open - 2));
    fail(path, fmt::format("key '{}' element {} = {} is out of range: allowed {}", std::string(path.substr(0, open)),
                           std::stoul(index) + 1, value, allowed));
  }
  fail(path, fmt::format("key '{}' = {} is out of range: allowed {}", std::string(path), value, allowed));
}

void SceneDocument::validate_with(const std::function<void()>& validate,
                                  const std::map<std::string, std::string>& key_for) const {
  try {
    validate();
  } catch (const core::ParameterError& e) {
    const auto it = key_for.find(e.name());
    const std::string path = it != key_for.end() ? it->second : e.name();
    fail_out_of_range(path, format_number(e.value()), e.allowed());
  }
}

void SceneDocument::check_value(const toml::node& node, const KeySpec& spec, const std::string& path) const {
  auto problem = [&](const std::string& message) {
    const auto it = set_by_.find(path);
    const std::string where = it != set_by_.end() ? it->second : location(node.source());
    throw ProblemFound{{it != set_by_.end() ? 0u : node.source().begin.line, where + ": " + message}};
  };
  auto wrong_type = [&] {
    problem(fmt::format("key '{}' has the wrong type: expected {}, got {} ({})", path, describe(spec.kind),
                        node_kind(node), node_text(node)));
  };
  auto out_of_range = [&] {
    problem(fmt::format("key '{}' = {} is out of range: allowed {}", path, node_text(node),
                        spec.range.describe(spec.kind)));
  };
  switch (spec.kind) {
    case ValueKind::Number: {
      double value = 0.0;
      if (const auto* f = node.as_floating_point())
        value = f->get();
      else if (const auto* i = node.as_integer())
        value = double(i->get());
      else
        return wrong_type();
      if (!spec.checked_by_core && !spec.range.contains(value)) out_of_range();
      break;
    }
    case ValueKind::Integer: {
      const auto* i = node.as_integer();
      if (!i) return wrong_type();
      if (!spec.checked_by_core && !spec.range.contains_integer(i->get())) out_of_range();
      break;
    }
    case ValueKind::Boolean:
      if (!node.is_boolean()) return wrong_type();
      break;
    case ValueKind::NumberList: {
      const auto* list = node.as_array();
      if (!list) return wrong_type();
      for (std::size_t i = 0; i < list->size(); ++i) {
        const toml::node& item = *list->get(i);
        double value = 0.0;
        if (const auto* f = item.as_floating_point())
          value = f->get();
        else if (const auto* n = item.as_integer())
          value = double(n->get());
        else
          problem(fmt::format("key '{}' element {} has the wrong type: expected a number, got {} ({})", path, i + 1,
                              node_kind(item), node_text(item)));
        if (!spec.checked_by_core && !spec.range.contains(value))
          problem(fmt::format("key '{}' element {} = {} is out of range: allowed {}", path, i + 1,
                              node_text(item), spec.range.describe(spec.kind)));
      }
      break;
    }
    case ValueKind::String: {
      const auto* s = node.as_string();
      if (!s) return wrong_type();
      if (!spec.range.contains(s->get())) {
        const std::string guess = closest_match(s->get(), spec.range.choices());
        problem(fmt::format("key '{}' = {} is out of range: allowed {}{}", path, node_text(node),
                            spec.range.describe(spec.kind), guess.empty() ? "" : "; did you mean \"" + guess + "\"?"));
      }
      break;
    }
  }
}

void SceneDocument::check_table(const toml::table& table, const TableSpec& spec, const std::string& path) const {
  std::vector<Problem> problems;
  for (auto&& [key, node] : table) {
    const std::string key_path = join_path(path, key.str());
    try {
      if (spec.entry) {
        if (!valid_entry_name(key.str()))
          throw ProblemFound{{key.source().begin.line,
                              fmt::format("{}: '{}' is not a valid name for [{}.<name>]: use letters, digits, '_' and '-'",
                                          origin(key_path), std::string(key.str()), path)}};
        if (!node.is_table())
          throw ProblemFound{{key.source().begin.line,
                              fmt::format("{}: key '{}' has the wrong type: expected a table ([{}]), got {}",
                                          origin(key_path), key_path, key_path, node_kind(node))}};
        check_table(*node.as_table(), *spec.entry, key_path);
      } else if (const KeySpec* k = spec.key(key.str())) {
        check_value(node, *k, key_path);
      } else if (const TableSpec* t = spec.table(key.str())) {
        if (!node.is_table())
          throw ProblemFound{{key.source().begin.line,
                              fmt::format("{}: key '{}' has the wrong type: expected a table ([{}]), got {}",
                                          origin(key_path), key_path, key_path, node_kind(node))}};
        check_table(*node.as_table(), *t, key_path);
      } else {
        const auto allowed = spec.allowed_names();
        const std::string guess = closest_match(key.str(), allowed);
        const std::string where = key.source().begin.line > 0 ? location(key.source()) : origin(key_path);
        throw ProblemFound{{key.source().begin.line,
                            fmt::format("{}: unknown key '{}'{}; allowed keys {}: {}", where, key_path,
                                        guess.empty() ? "" : fmt::format(" (did you mean '{}'?)", join_path(path, guess)),
                                        path.empty() ? "at the top level" : "in [" + path + "]",
                                        allowed.empty() ? "none" : join(allowed))}};
      }
    } catch (const ProblemFound& found) {
      problems.push_back(found.problem);
    }
  }
  if (problems.empty()) return;
  // toml++ iterates keys in sorted order; report the first problem as it appears in the file.
  auto line_order = [](const Problem& p) {
    return p.line == 0 ? std::numeric_limits<std::uint32_t>::max() : p.line;
  };
  const auto first = std::min_element(problems.begin(), problems.end(), [&](const Problem& a, const Problem& b) {
    return line_order(a) < line_order(b);
  });
  throw ProblemFound{*first};
}

void SceneDocument::check(const TableSpec& schema) {
  schema_ = &schema;
  try {
    check_table(root_, schema, "");
  } catch (const ProblemFound& found) {
    throw InputError(found.problem.message);
  }
}

const KeySpec& SceneDocument::declared(std::string_view path) const {
  if (!schema_) throw std::logic_error("SceneDocument read before check()");
  const TableSpec* table = schema_;
  const auto parts = split(path, '.');
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    table = table->entry ? table->entry.get() : table->table(parts[i]);
    if (!table) break;
  }
  const KeySpec* key = table ? table->key(parts.back()) : nullptr;
  if (!key) throw std::logic_error("scene key '" + std::string(path) + "' is read but not declared in the schema");
  return *key;
}

bool SceneDocument::has(std::string_view path) const { return find(path) != nullptr; }

double SceneDocument::number(std::string_view path) const {
  const KeySpec& spec = declared(path);
  if (spec.kind != ValueKind::Number) throw std::logic_error("scene key '" + std::string(path) + "' is not a number");
  if (const toml::node* node = find(path)) {
    if (const auto* f = node->as_floating_point()) return f->get();
    if (const auto* i = node->as_integer()) return double(i->get());
  }
  return std::get<double>(spec.fallback);
}

std::int64_t SceneDocument::integer(std::string_view path) const {
  const KeySpec& spec = declared(path);
  if (spec.kind != ValueKind::Integer) throw std::logic_error("scene key '" + std::string(path) + "' is not an integer");
  if (const toml::node* node = find(path))
    if (const auto* i = node->as_integer()) return i->get();
  return std::get<std::int64_t>(spec.fallback);
}

bool SceneDocument::boolean(std::string_view path) const {
  const KeySpec& spec = declared(path);
  if (spec.kind != ValueKind::Boolean) throw std::logic_error("scene key '" + std::string(path) + "' is not a boolean");
  if (const toml::node* node = find(path))
    if (const auto* b = node->as_boolean()) return b->get();
  return std::get<bool>(spec.fallback);
}

std::vector<double> SceneDocument::numbers(std::string_view path) const {
  const KeySpec& spec = declared(path);
  if (spec.kind != ValueKind::NumberList)
    throw std::logic_error("scene key '" + std::string(path) + "' is not a list of numbers");
  if (const toml::node* node = find(path))
    if (const auto* list = node->as_array()) {
      std::vector<double> out;
      for (std::size_t i = 0; i < list->size(); ++i) {
        const toml::node& item = *list->get(i);
        if (const auto* f = item.as_floating_point()) out.push_back(f->get());
        else if (const auto* n = item.as_integer()) out.push_back(double(n->get()));
      }
      return out;
    }
  return std::get<std::vector<double>>(spec.fallback);
}

std::string SceneDocument::string(std::string_view path) const {
  const KeySpec& spec = declared(path);
  if (spec.kind != ValueKind::String) throw std::logic_error("scene key '" + std::string(path) + "' is not a string");
  if (const toml::node* node = find(path))
    if (const auto* s = node->as_string()) return s->get();
  return std::get<std::string>(spec.fallback);
}

std::vector<std::string> SceneDocument::entries(std::string_view path) const {
  if (!schema_) throw std::logic_error("SceneDocument read before check()");
  const TableSpec* table = schema_;
  for (const auto& part : split(path, '.')) {
    table = table ? table->table(part) : nullptr;
  }
  if (!table || !table->entry) throw std::logic_error("scene table '" + std::string(path) + "' has no named entries");
  std::vector<std::string> names;
  if (const toml::node* node = find(path))
    if (const auto* t = node->as_table())
      for (auto&& [key, value] : *t) names.emplace_back(key.str());
  return names.empty() ? table->default_entries : names;
}

namespace {

void collect_values(const SceneDocument& doc, const TableSpec& table, const std::string& prefix, Metadata& out);

void collect_keys(const SceneDocument& doc, const TableSpec& table, const std::string& prefix, Metadata& out) {
  for (const auto& k : table.keys) {
    const std::string path = join_path(prefix, k.name);
    std::string value;
    switch (k.kind) {
      case ValueKind::Number: value = format_number(doc.number(path)); break;
      case ValueKind::Integer: value = std::to_string(doc.integer(path)); break;
      case ValueKind::Boolean: value = doc.boolean(path) ? "true" : "false"; break;
      case ValueKind::String: value = doc.string(path); break;
      case ValueKind::NumberList: value = format_value(doc.numbers(path)); break;
    }
    out.push_back({path, value, k.unit});
  }
  collect_values(doc, table, prefix, out);
}

void collect_values(const SceneDocument& doc, const TableSpec& table, const std::string& prefix, Metadata& out) {
  for (const auto& t : table.tables) {
    const std::string path = join_path(prefix, t.name);
    if (t.optional) {
      if (!doc.has(path)) continue;
      out.push_back({path, "on", ""});
    }
    if (t.entry) {
      for (const auto& name : doc.entries(path)) collect_keys(doc, *t.entry, path + "." + name, out);
    } else {
      collect_keys(doc, t, path, out);
    }
  }
}

}  // namespace

Metadata SceneDocument::effective_values() const {
  if (!schema_) throw std::logic_error("SceneDocument read before check()");
  Metadata out;
  collect_keys(*this, *schema_, "", out);
  return out;
}

}  // namespace syncseg::tools
