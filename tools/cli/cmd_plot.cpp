// `auvplan plot SCENARIO -o OUT.png|OUT.svg`: plans and executes the
// scenario, writes the map, current and paths as JSON (the same as
// `export --json-map`) to a temporary file, and runs tools/plot/auvplan_plot.py
// (matplotlib, Agg backend) on it. Figure contents: docs/tools.md.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "map_data.h"
#include "output.h"
#include "output_file.h"
#include "tool_commands.h"

#ifndef AUVPLAN_PLOT_SCRIPT_DEFAULT
#define AUVPLAN_PLOT_SCRIPT_DEFAULT ""
#endif

namespace auvplan::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

/// tools/plot/auvplan_plot.py exits with this when it cannot import
/// matplotlib or numpy (1: it could not draw or write; its message says why).
constexpr int kPlotScriptNoModules = 4;

const char* const kPlotHelp =
    "usage: auvplan plot SCENARIO -o OUT.png|OUT.svg [--size WxH] [--dpi N] [--title T]\n"
    "       auvplan plot SCENARIO --animate OUT.gif | --frames DIR [--every N] [--fps F]\n"
    "\n"
    "Plans and executes SCENARIO and draws it: 2D maps with obstacles, the\n"
    "r_max danger band, current arrows, the executed path wide and grey under\n"
    "the initial (dashed) and replanned (solid) paths, obstacles of events\n"
    "that fired in red (events the run never reached: red x marks),\n"
    "start/goal and the metrics; 3D as a voxel perspective plus xy, xz and yz\n"
    "projections.\n"
    "\n"
    "  -o FILE      output, .png or .svg\n"
    "  --animate F  the mission move by move as a GIF: the map as the planner\n"
    "               knows it against the true map, cells the sonar has not\n"
    "               seen, its footprint, each replan, the path flown so far\n"
    "               (3D from above)\n"
    "  --frames DIR the same frames as DIR/frame_00000.png ... (for video tools)\n"
    "  --every N    one frame every N moves (default: at most 120 frames)\n"
    "  --fps F      GIF frames per second (default 8)\n"
    "  --size WxH   figure size in pixels at --dpi (default 1000x800)\n"
    "  --dpi N      default 100 (SVG: W/dpi x H/dpi inches, written in pt)\n"
    "  --title T    title (default: the scenario's name or file)\n"
    "  -h, --help   this text\n"
    "\n"
    "Needs python3 with matplotlib (Debian: python3-matplotlib). The script is\n"
    "$AUVPLAN_PLOT_SCRIPT, else <prefix>/share/auvplan/auvplan_plot.py, else\n"
    "the source tree's tools/plot/auvplan_plot.py (animations: auvplan_animate.py\n"
    "in the same directory); the interpreter is\n"
    "$AUVPLAN_PYTHON, else /usr/bin/python3, else python3 on PATH.\n"
    "\n"
    "exit status: 0 drawn, 2 drawn but no path to the goal, 3 invalid input\n"
    "             or the plot failed, 4 capacity exceeded, 1 bad command line\n";

std::string find_script() {
  if (const char* env = std::getenv("AUVPLAN_PLOT_SCRIPT"); env != nullptr && *env != '\0')
    return env;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed =
        self.parent_path().parent_path() / "share" / "auvplan" / "auvplan_plot.py";
    if (fs::exists(installed, ec)) return installed.string();
  }
  return AUVPLAN_PLOT_SCRIPT_DEFAULT;
}

std::string find_python() {
  if (const char* env = std::getenv("AUVPLAN_PYTHON"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  if (fs::exists("/usr/bin/python3", ec)) return "/usr/bin/python3";
  return "python3";
}

int run_process(const std::vector<std::string>& argv) {
  std::vector<char*> raw;
  for (const std::string& a : argv) raw.push_back(const_cast<char*>(a.c_str()));
  raw.push_back(nullptr);
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    execvp(raw[0], raw.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string animate_script(const std::string& plot_script) {
  return (fs::path(plot_script).parent_path() / "auvplan_animate.py").string();
}

// --fps: a plain decimal number in (0, 100].
bool frame_rate(const std::string& v) {
  if (v.empty() || v.find_first_not_of("0123456789.") != std::string::npos) return false;
  char* end = nullptr;
  const double f = std::strtod(v.c_str(), &end);
  return end == v.c_str() + v.size() && f > 0.0 && f <= 100.0;
}

json timeline_json(const Scenario& s, const Timeline& t) {
  auto changes = [](const std::vector<Timeline::Change>& list) {
    json a = json::array();
    for (const Timeline::Change& c : list)
      a.push_back(json::array({c.move, c.cell, c.blocked ? 1 : 0}));
    return a;
  };
  json o = json{{"truth", changes(t.truth)}, {"known", changes(t.known)}};
  o["seen_at"] = t.seen_at.empty() ? json(nullptr) : json(t.seen_at);
  o["sensor"] =
      s.sensor.enabled ? json{{"range", s.sensor.range}, {"fov", s.sensor.fov}} : json(nullptr);
  return o;
}

int report_script_failure(const std::string& python, const std::string& script, int rc) {
  // The script prints its own one-line reason; exit 4 from it means the
  // Python modules are missing, 127 that the interpreter did not start.
  std::cerr << "auvplan plot: " << python << " " << script << " failed (exit " << rc << ")";
  if (rc == kPlotScriptNoModules)
    std::cerr << "; install python3-matplotlib, python3-numpy and python3-pil";
  if (rc == 127) std::cerr << "; cannot run " << python << " (set AUVPLAN_PYTHON)";
  std::cerr << "\n";
  return 3;
}

}  // namespace

int plot_command(const std::vector<std::string>& args) {
  std::string file;
  std::string out;
  std::string gif;
  std::string frames;
  std::string every = "0";
  std::string fps = "8";
  std::string size;
  std::string dpi = "100";
  std::string title;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      std::cout << kPlotHelp;
      return 0;
    }
    if (a == "-o" || a == "--size" || a == "--dpi" || a == "--title" || a == "--animate" ||
        a == "--frames" || a == "--every" || a == "--fps") {
      if (i + 1 >= args.size()) {
        std::cerr << "auvplan plot: " << a << " needs a value\n";
        return kExitUsage;
      }
      const std::string& v = args[++i];
      (a == "-o"          ? out
       : a == "--size"    ? size
       : a == "--dpi"     ? dpi
       : a == "--title"   ? title
       : a == "--animate" ? gif
       : a == "--frames"  ? frames
       : a == "--every"   ? every
                          : fps) = v;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "auvplan plot: unknown option " << a << "\n" << kPlotHelp;
      return kExitUsage;
    } else if (file.empty()) {
      file = a;
    } else {
      std::cerr << "auvplan plot: one scenario only\n";
      return kExitUsage;
    }
  }
  const bool animating = !gif.empty() || !frames.empty();
  if (file.empty() || (out.empty() && !animating)) {
    const bool no_out = out.empty() && !animating;
    std::cerr << "auvplan plot: need " << (file.empty() ? "SCENARIO" : "")
              << (file.empty() && no_out ? " and " : "")
              << (no_out ? "-o OUT.png, -o OUT.svg, --animate OUT.gif or --frames DIR" : "") << "\n"
              << kPlotHelp;
    return kExitUsage;
  }
  // A wrong extension is a command-line error (1), an unwritable place is
  // an output error (3, as for export); both before the run.
  if (!out.empty()) {
    if (const std::string why = output_file_problem(out, {".png", ".svg"}); !why.empty()) {
      std::cerr << "auvplan plot: -o " << out << ": " << why << "\n";
      return output_file_problem(out).empty() ? kExitUsage : 3;
    }
  }
  if (!gif.empty()) {
    if (const std::string why = output_file_problem(gif, {".gif"}); !why.empty()) {
      std::cerr << "auvplan plot: --animate " << gif << ": " << why << "\n";
      return output_file_problem(gif).empty() ? kExitUsage : 3;
    }
  }
  if (!frames.empty()) {
    std::error_code fec;
    if (fs::exists(frames, fec) && !fs::is_directory(frames, fec)) {
      std::cerr << "auvplan plot: --frames " << frames << ": exists and is not a directory\n";
      return 3;
    }
  }
  if (every.empty() || every.size() > 9 ||
      every.find_first_not_of("0123456789") != std::string::npos) {
    std::cerr << "auvplan plot: --every N takes a non-negative integer (0: automatic)\n";
    return kExitUsage;
  }
  if (!frame_rate(fps)) {
    std::cerr << "auvplan plot: --fps F takes a number above 0, at most 100\n";
    return kExitUsage;
  }
  if (size.empty()) size = animating && out.empty() ? "900x800" : "1000x800";
  const std::size_t x = size.find('x');
  if (x == std::string::npos || size.find_first_not_of("0123456789x") != std::string::npos ||
      x == 0 || x + 1 == size.size() || dpi.find_first_not_of("0123456789") != std::string::npos ||
      dpi.empty()) {
    std::cerr << "auvplan plot: --size WxH and --dpi N take positive integers\n";
    return kExitUsage;
  }
  Scenario s;
  RunResult r;
  Timeline timeline;
  int code = 0;
  if (!load_and_run(file, s, r, code, animating ? &timeline : nullptr)) return code;

  const std::string script = find_script();
  std::error_code ec;
  if (script.empty() || !fs::exists(script, ec)) {
    std::cerr << "auvplan plot: plot script not found (set AUVPLAN_PLOT_SCRIPT)\n";
    return 3;
  }
  std::string tmpl = (fs::temp_directory_path() / "auvplan_plot_XXXXXX").string();
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) {
    std::cerr << "auvplan plot: cannot create a temporary file\n";
    return 3;
  }
  close(fd);
  {
    // The event layer shows only the events that fired; the others (the
    // goal or a failure came first) go to their own layer, drawn as "not
    // reached". after_moves 0 events are part of the initial map either way.
    std::vector<Event> all;
    all.swap(s.events);
    std::vector<bool> fired(all.size(), true);
    for (const std::size_t i : r.unapplied_events) fired[i] = false;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (fired[i] || all[i].after_moves == 0) s.events.push_back(all[i]);
    }
    json j = plot_json(s, map_data(s), r);
    s.events.clear();
    json not_reached = json::array();
    for (const std::size_t i : r.unapplied_events) {
      if (all[i].after_moves == 0) continue;
      s.events.push_back(all[i]);
      not_reached.push_back(json{{"field", all[i].field}, {"after_moves", all[i].after_moves}});
    }
    if (!s.events.empty()) {
      j["event_not_reached"] = map_data(s).event;
      j["events_not_reached"] = not_reached;
    }
    s.events = std::move(all);
    if (animating) j["timeline"] = timeline_json(s, timeline);
    std::ofstream tmp(tmpl);
    tmp << json_text(j);
  }
  const std::string python = find_python();
  if (!out.empty()) {
    std::vector<std::string> argv = {python, script, tmpl, "-o", out, "--size", size, "--dpi", dpi};
    if (!title.empty()) {
      argv.push_back("--title");
      argv.push_back(title);
    }
    const int rc = run_process(argv);
    if (rc != 0) {
      fs::remove(tmpl, ec);
      return report_script_failure(python, script, rc);
    }
  }
  if (animating) {
    const std::string anim = animate_script(script);
    std::vector<std::string> argv = {python, anim,      tmpl,  "--size", size, "--dpi",
                                     dpi,    "--every", every, "--fps",  fps};
    if (!gif.empty()) argv.insert(argv.end(), {"--gif", gif});
    if (!frames.empty()) argv.insert(argv.end(), {"--frames", frames});
    if (!title.empty()) argv.insert(argv.end(), {"--title", title});
    const int rc = run_process(argv);
    if (rc != 0) {
      fs::remove(tmpl, ec);
      return report_script_failure(python, anim, rc);
    }
  }
  fs::remove(tmpl, ec);
  return code;
}

}  // namespace auvplan::cli
