// rmpbench planners: every planner type with its declared parameters.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "rmpbench/planners/planner.h"
#include "rmpbench/sim/sim_settings.h"

namespace rmpbench::cli {

void addPlannersCommand(CLI::App& sub, Action& action) {
  auto json = std::make_shared<bool>(false);
  sub.add_flag("--json", *json, "print the declarations as JSON");
  action = [json]() {
    nlohmann::json all = nlohmann::json::array();
    for (const auto& t : PlannerRegistry::instance().types())
      all.push_back({{"type", t.type}, {"doc", t.doc}, {"params", t.schema.describe()}});
    ParamSchema sim;
    declareSimParams(sim);
    if (*json) {
      std::printf("%s\n",
                  nlohmann::json{{"planners", all}, {"sim", sim.describe()}}.dump(2).c_str());
      return 0;
    }
    auto print = [](const nlohmann::json& params) {
      for (const auto& p : params)
        std::printf("    %-20s %-7s default %-14s %s\n", p["name"].get<std::string>().c_str(),
                    p["type"].get<std::string>().c_str(),
                    p["default"].is_null() ? "(preset)" : p["default"].dump().c_str(),
                    p["doc"].get<std::string>().c_str());
    };
    for (const auto& t : all) {
      std::printf("%s: %s\n", t["type"].get<std::string>().c_str(),
                  t["doc"].get<std::string>().c_str());
      print(t["params"]);
    }
    std::printf("sim (experiment \"sim\" block):\n");
    print(sim.describe());
    return 0;
  };
}

}  // namespace rmpbench::cli
