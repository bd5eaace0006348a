// rmpbench planners: every planner type, the simulation settings and the map block, with each
// parameter's resolved default, unit, range and doc, and a table of every preset's values.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "rmpbench/core/error.h"
#include "rmpbench/core/param_archive.h"
#include "rmpbench/core/params.h"
#include "rmpbench/map/voxel_map.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/sim/sim_settings.h"
#include "text_table.h"

namespace rmpbench::cli {

namespace {

/// A described value as printed: strings bare, numbers as JSON.
std::string show(const nlohmann::json& v) {
  return v.is_string() ? v.get<std::string>() : v.dump();
}

/// A parameter's cells in the table: name, type, default with its unit, range or choices, doc.
std::vector<std::string> paramCells(const nlohmann::json& p) {
  std::string value = show(p["default"]);
  if (p.contains("unit")) value += " " + p["unit"].get<std::string>();
  std::string domain;
  if (p.contains("range")) domain = p["range"].get<std::string>();
  if (p.contains("choices"))
    for (const auto& c : p["choices"]) domain += (domain.empty() ? "" : "|") + show(c);
  return {p["name"].get<std::string>(), p["type"].get<std::string>(), value, domain,
          p["doc"].get<std::string>()};
}

const std::vector<std::string> kParamHeader = {"parameter", "type", "default", "range", "doc"};

/// The column widths of one table over every parameter list in `lists` (and the header): the
/// widest cell of each column by display width (tableRow), a range or choice list over 22
/// columns running over onto a line of its own, so that a long list (a preset's) does not push
/// every doc to the right.
std::vector<size_t> paramWidths(const std::vector<const nlohmann::json*>& lists) {
  std::vector<std::vector<std::string>> rows = {kParamHeader};
  for (const nlohmann::json* params : lists)
    for (const auto& p : *params) rows.push_back(paramCells(p));
  return columnWidths(rows, {SIZE_MAX, SIZE_MAX, SIZE_MAX, 22});
}

void printParams(const nlohmann::json& params, const std::vector<size_t>& widths) {
  for (const auto& p : params) std::printf("%s\n", tableRow(paramCells(p), widths, 4).c_str());
  for (const auto& p : params) {
    if (!p.contains("presets")) continue;
    const auto& presets = p["presets"];
    std::printf("    values of each %s:\n", p["name"].get<std::string>().c_str());
    std::vector<std::vector<std::string>> rows(1, std::vector<std::string>{""});
    for (const auto& name : p["choices"]) rows[0].push_back(name.get<std::string>());
    for (auto field = presets.begin()->begin(); field != presets.begin()->end(); ++field) {
      rows.push_back({field.key()});
      for (const auto& name : p["choices"])
        rows.back().push_back(show(presets[name.get<std::string>()][field.key()]));
    }
    const std::vector<size_t> w = columnWidths(rows);
    for (const auto& row : rows) std::printf("%s\n", tableRow(row, w, 6).c_str());
  }
}

/// The parameters as a Markdown table (for docs), then the preset table if any.
void printMarkdown(const std::string& title, const nlohmann::json& params) {
  std::printf(
      "\n### %s\n\n| parameter | type | default | unit | range | doc |\n"
      "|---|---|---|---|---|---|\n",
      title.c_str());
  for (const auto& p : params) {
    std::string domain = p.value("range", "");
    if (p.contains("choices"))
      for (const auto& c : p["choices"]) domain += (domain.empty() ? "" : " \\| ") + show(c);
    std::printf("| `%s` | %s | %s | %s | %s | %s |\n", p["name"].get<std::string>().c_str(),
                p["type"].get<std::string>().c_str(), show(p["default"]).c_str(),
                p.value("unit", "").c_str(), domain.c_str(), p["doc"].get<std::string>().c_str());
  }
  for (const auto& p : params) {
    if (!p.contains("presets")) continue;
    const auto& presets = p["presets"];
    std::printf("\n| %s |", p["name"].get<std::string>().c_str());
    for (const auto& name : p["choices"]) std::printf(" `%s` |", name.get<std::string>().c_str());
    std::printf("\n|---|");
    for (size_t i = 0; i < p["choices"].size(); ++i) std::printf("---|");
    std::printf("\n");
    for (auto field = presets.begin()->begin(); field != presets.begin()->end(); ++field) {
      std::printf("| `%s` |", field.key().c_str());
      for (const auto& name : p["choices"])
        std::printf(" %s |", show(presets[name.get<std::string>()][field.key()]).c_str());
      std::printf("\n");
    }
  }
}

}  // namespace

void addPlannersCommand(CLI::App& sub, Action& action) {
  auto json = std::make_shared<bool>(false);
  auto param = std::make_shared<std::string>();
  auto markdown = std::make_shared<bool>(false);
  auto sweepable = std::make_shared<bool>(false);
  auto* json_flag = sub.add_flag("--json", *json, "print the declarations as JSON");
  sub.add_flag("--markdown", *markdown, "print the declarations as Markdown tables (docs)")
      ->excludes(json_flag);  // once --json won silently
  sub.add_option(
      "--param", *param,
      "print one declaration by dotted name (rmp-ray.eta_rep, sim.dt_s, map.voxel_size)");
  sub.add_flag("--sweepable", *sweepable,
               "list every dotted name an experiment's \"sweep\" may set (with --json: as JSON)");
  action = [json, param, markdown, sweepable]() {
    nlohmann::json all = nlohmann::json::array();
    for (const auto& t : PlannerRegistry::instance().types())
      all.push_back({{"type", t.type}, {"doc", t.doc}, {"params", t.schema.describe()}});
    ParamSchema sim;
    declareSimParams(sim);
    const ParamSchema map_schema = schemaOf(MapOptions{});
    const nlohmann::json map = map_schema.describe();
    if (*sweepable) {
      // A planner's keys use its name in the experiment ("<name>.<param>"), which is its type
      // unless the experiment names it; listed here under the type.
      nlohmann::json list = nlohmann::json::array();
      auto add = [&](const std::string& section, const nlohmann::json& params) {
        for (const auto& p : params) {
          nlohmann::json e = {{"name", section + "." + p["name"].get<std::string>()},
                              {"type", p["type"]},
                              {"default", p["default"]}};
          if (p.contains("range")) e["range"] = p["range"];
          if (p.contains("choices")) e["choices"] = p["choices"];
          list.push_back(e);
        }
      };
      for (const auto& t : all) add(t["type"].get<std::string>(), t["params"]);
      add("map", map);
      add("sim", sim.describe());
      if (*json) {
        std::printf("%s\n", list.dump(2).c_str());
        return 0;
      }
      std::printf("# sweep keys (a planner's keys start with its name in the experiment)\n");
      std::vector<std::vector<std::string>> rows;
      for (const auto& e : list) {
        std::string domain = e.value("range", "");
        if (e.contains("choices"))
          for (const auto& c : e["choices"]) domain += (domain.empty() ? "" : "|") + show(c);
        rows.push_back({e["name"].get<std::string>(), e["type"].get<std::string>(), domain});
      }
      const std::vector<size_t> w = columnWidths(rows);
      for (const auto& row : rows) std::printf("%s\n", tableRow(row, w, 0).c_str());
      return 0;
    }
    if (!param->empty()) {
      std::vector<ParamSection> sections;
      for (const auto& t : PlannerRegistry::instance().types())
        sections.push_back({t.type, &t.schema});
      sections.push_back({"sim", &sim});
      sections.push_back({"map", &map_schema});
      // In the option's name, a command-line error: "--param nope.x: unknown section 'nope'
      // (known: ...)", not "nope.x: ..." alone.
      const ParamRef ref = [&] {
        try {
          return findParam(sections, *param);
        } catch (const InputError& e) {
          throw UsageError("--param " + std::string(e.what()));
        }
      }();
      ParamSchema one;
      one.add(*ref.decl);
      const nlohmann::json described = one.describe();
      if (*json)
        std::printf("%s\n", described.at(0).dump(2).c_str());
      else
        printParams(described, paramWidths({&described}));
      return 0;
    }
    if (*json) {
      std::printf(
          "%s\n",
          nlohmann::json{{"planners", all}, {"sim", sim.describe()}, {"map", map}}.dump(2).c_str());
      return 0;
    }
    if (*markdown) {
      for (const auto& t : all)
        printMarkdown("`" + t["type"].get<std::string>() + "`: " + t["doc"].get<std::string>(),
                      t["params"]);
      printMarkdown("`sim` (experiment \"sim\" block)", sim.describe());
      printMarkdown("`map` (experiment \"map\" block)", map);
      return 0;
    }
    // One table: every section's rows in the same columns as the header.
    const nlohmann::json sim_params = sim.describe();
    std::vector<const nlohmann::json*> lists = {&sim_params, &map};
    for (const auto& t : all) lists.push_back(&t["params"]);
    const std::vector<size_t> widths = paramWidths(lists);
    std::printf("%s\n", tableRow(kParamHeader, widths, 4).c_str());
    for (const auto& t : all) {
      std::printf("%s: %s\n", t["type"].get<std::string>().c_str(),
                  t["doc"].get<std::string>().c_str());
      printParams(t["params"], widths);
    }
    std::printf("sim (experiment \"sim\" block):\n");
    printParams(sim_params, widths);
    std::printf("map (experiment \"map\" block):\n");
    printParams(map, widths);
    return 0;
  };
}

}  // namespace rmpbench::cli
