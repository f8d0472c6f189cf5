#include <exception>
#include <iostream>
#include <new>

#include "commands.h"
#include "output.h"
#include "run.h"
#include "scenario.h"

namespace auvplan::cli {

const char* const kPlanHelp =
    "usage: auvplan plan SCENARIO [--json [--repair-stats]]\n"
    "\n"
    "Plans the scenario (YAML or JSON; schema in docs/scenarios.md), then\n"
    "executes it: the vehicle follows the path one move at a time, events\n"
    "change the map after their number of moves, and the planner replans\n"
    "incrementally from where the vehicle is.\n"
    "\n"
    "  --json      print one JSON object (status, initial, executed, replans)\n"
    "              instead of the readable summary\n"
    "  --repair-stats  with --json: also \"initial_expansions\", and per replan\n"
    "              \"rederived\" (planner states re-derived) and \"field_changed\"\n"
    "              (cells whose obstacle distance changed)\n"
    "  -h, --help  this text\n"
    "\n"
    "exit status: 0 path found, 2 no path, 3 invalid input,\n"
    "             4 capacity exceeded, 1 bad command line\n"
    "errors go to stderr as FILE: FIELD: REASON\n";

int plan_command(const std::vector<std::string>& args) {
  bool as_json = false;
  bool repair_stats = false;
  std::string file;
  for (const std::string& a : args) {
    if (a == "-h" || a == "--help") {
      std::cout << kPlanHelp;
      return 0;
    }
    if (a == "--json") {
      as_json = true;
    } else if (a == "--repair-stats") {
      repair_stats = true;
    } else if (!a.empty() && a[0] == '-' && a != "-") {
      std::cerr << "auvplan plan: unknown option " << a << "\n" << kPlanHelp;
      return kExitUsage;
    } else if (file.empty()) {
      file = a;
    } else {
      std::cerr << "auvplan plan: one scenario only (got " << file << " and " << a << ")\n";
      return kExitUsage;
    }
  }
  if (file.empty()) {
    std::cerr << "auvplan plan: missing SCENARIO\n" << kPlanHelp;
    return kExitUsage;
  }

  Scenario scenario;
  try {
    scenario = load_scenario(file);
  } catch (const ScenarioError& e) {
    std::cerr << e.what() << "\n";
    if (as_json) std::cout << json_text(error_json("invalid_input", e.what())) << "\n";
    return exit_code(RunStatus::kInvalidInput);
  }

  RunResult result;
  try {
    result = run_scenario(scenario);
  } catch (const std::bad_alloc&) {
    const std::string msg = file + ": out of memory for the planner";
    std::cerr << msg << "\n";
    if (as_json) std::cout << json_text(error_json("capacity_exceeded", msg)) << "\n";
    return exit_code(RunStatus::kCapacityExceeded);
  }
  if (result.status != RunStatus::kOk) std::cerr << result.error << "\n";
  if (as_json) {
    std::cout << json_text(run_json(result, repair_stats)) << "\n";
  } else {
    std::cout << run_summary(scenario, result);
  }
  return exit_code(result.status);
}

}  // namespace auvplan::cli
