// The tool subcommands of `auvplan` (plots, VTK export, current import,
// Moving AI check, tuner). Same contract as commands.h: each takes the
// arguments after its name and returns the exit code (docs/scenarios.md:
// 0 ok, 2 no path / not all matched, 3 invalid input, 4 capacity exceeded;
// kExitUsage for a bad command line).
#pragma once

#include <string>
#include <vector>

namespace auvplan::cli {

/// `auvplan plot SCENARIO -o out.png|out.svg [--size WxH] [--dpi N]`.
int plot_command(const std::vector<std::string>& args);
/// `auvplan export SCENARIO (--vtk out.vtk | --json-map out.json | --mission FILE ...)`.
int export_command(const std::vector<std::string>& args);
/// `auvplan current import FILE.nc ... -o field.txt`.
int current_command(const std::vector<std::string>& args);
/// `auvplan bathy import FILE.nc|FILE.tif ... -o bathy.txt`.
int bathy_command(const std::vector<std::string>& args);
/// `auvplan movingai MAP SCEN [--json]`.
int movingai_command(const std::vector<std::string>& args);
/// `auvplan tune SCENARIO... --objective S1|S2|S3|S3_moves|energy|weighted [--json]`.
int tune_command(const std::vector<std::string>& args);

}  // namespace auvplan::cli
