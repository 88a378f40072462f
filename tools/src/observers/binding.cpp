#include "syncseg/tools/observers/binding.hpp"

#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/io/file.hpp"
#include "syncseg/tools/io/gnuplot.hpp"
#include "syncseg/tools/scene/scene_keys.hpp"

namespace syncseg::tools {

Metadata OutputContext::with_columns(const std::string& columns) const {
  Metadata m = metadata;
  m.push_back({"columns", columns, ""});
  return m;
}

void OutputContext::write_text(const std::string& name, const std::string& text) const {
  write_file(batch.stage(name), text);
}

bool OutputContext::nothing_to_plot(const FigureRequestOptions& fig, const std::string& base, bool has_data,
                                    const std::string& why) const {
  if (!gnuplot || !fig.enabled || has_data) return false;
  std::cerr << fmt::format("note: {}.png not drawn: nothing to plot ({})\n", base, why);
  return true;
}

void OutputContext::render(const FigureRequestOptions& fig, const std::string& base, const std::string& script) const {
  if (!gnuplot || !fig.enabled) return;
  render_figure(batch, *gnuplot, base, script, fig.figure.keep_script);
}

std::string physics_title(const SimulateScene& scene) {
  const auto& p = scene.system;
  return fmt::format("{} beads, L = {}, H = {}, Γ = {}, f = {}", p.total(), format_number(p.box), format_number(p.room),
                     format_number(p.drive.amplitude), format_number(p.drive.frequency));
}

XyzCell xyz_cell(const SimulateScene& scene) {
  XyzCell cell;
  cell.box = scene.system.box;
  cell.height = scene.system.room + 1.0;
  cell.species = scene.system.restitution.species;
  return cell;
}

TableSpec observer_table(std::string name, std::string help, std::vector<KeySpec> keys, std::int64_t figure_width,
                         std::int64_t figure_height, const std::string& figure_what) {
  for (auto& k : figure_request_keys(figure_width, figure_height, figure_what)) keys.push_back(std::move(k));
  return table_spec(std::move(name), std::move(help), std::move(keys), true);
}

std::string observer_blob(const edmd::Observer* o) {
  if (!o) return {};
  std::ostringstream out(std::ios::binary);
  o->save(out);
  if (!out) throw RunError("checkpoint: an observer could not be saved");
  return out.str();
}

void load_observer_blob(edmd::Observer* o, const std::string& blob, const char* what) {
  if (!o) return;
  std::istringstream in(blob, std::ios::binary);
  try {
    o->load(in);
  } catch (const std::exception& e) {
    throw InputError(fmt::format("checkpoint: the {} data do not load: {}", what, e.what()));
  }
}

}  // namespace syncseg::tools
