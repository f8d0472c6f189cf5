// `auvplan`: the host command-line program. Subcommands live in their own
// files (commands.h); add one by adding a row to kCommands.
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "bench.h"
#include "commands.h"
#include "tool_commands.h"

namespace {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>& args);
};

const Command kCommands[] = {
    {"plan", "plan and execute a scenario file (auvplan plan --help)", auvplan::cli::plan_command},
    {"plot", "draw a scenario's map, current and paths (PNG/SVG)", auvplan::cli::plot_command},
    {"export", "write the grid and paths (VTK, JSON) or a mission (QGC, WPL, MOOS, GeoJSON)",
     auvplan::cli::export_command},
    {"current", "import an ocean-current field (current import --help)",
     auvplan::cli::current_command},
    {"bathy", "import a seabed elevation grid as obstacles (bathy import --help)",
     auvplan::cli::bathy_command},
    {"movingai", "check the planner on a Moving AI .map/.scen set", auvplan::cli::movingai_command},
    {"tune", "search the cost parameters c, k, a over scenarios", auvplan::cli::tune_command},
    {"bench", "planner benchmark: workloads, baseline, scaling", auvplan::bench::bench_command},
};

void usage(std::ostream& out) {
  out << "usage: auvplan COMMAND [ARGS...]\n\ncommands:\n";
  for (const Command& c : kCommands) {
    std::string name = c.name;
    name.resize(10, ' ');
    out << "  " << name << c.summary << "\n";
  }
  out << "\n  auvplan COMMAND --help   help for one command\n"
         "  auvplan --help           this text\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(std::cerr);
    return auvplan::cli::kExitUsage;
  }
  const std::string first = argv[1];
  if (first == "-h" || first == "--help" || first == "help") {
    usage(std::cout);
    return 0;
  }
  const std::vector<std::string> rest(argv + 2, argv + argc);
  for (const Command& c : kCommands) {
    if (first == c.name) return c.run(rest);
  }
  std::cerr << "auvplan: unknown command '" << first << "'\n";
  usage(std::cerr);
  return auvplan::cli::kExitUsage;
}
