// What a user reads: each error names the real reason (not a usage line or
// a Python traceback), and the plain `plan` summary shows the path and
// explains its metrics. Also what `plot` hands its script: only the events
// that fired in the event layer, the others apart as "not reached".
#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace auvplan::cli::test {
namespace cli_messages_test {  // this file's helpers: one unit with the folder's other tests in
                               // unity builds
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const fs::path kScenarios = fs::path(AUVPLAN_SOURCE_DIR) / "tools" / "scenarios";

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A directory that certainly does not exist.
fs::path missing_dir() {
  fs::remove_all(scratch_dir() / "no");
  return scratch_dir() / "no" / "such" / "dir";
}

TEST(CliMessages, PlotUnsupportedExtension) {
  const fs::path sc = kScenarios / "example_2d.yaml";
  for (const std::string ext : {".jpg", ".pdf", ".PNG"}) {
    const Outcome o = run_cli({"plot", sc.string(), "-o", (scratch_dir() / ("x" + ext)).string()});
    EXPECT_EQ(o.code, 1) << ext;
    EXPECT_TRUE(has(o.err, "extension " + ext + " is not supported (use .png or .svg)")) << o.err;
    EXPECT_FALSE(has(o.err, "need SCENARIO")) << o.err;  // both were given
  }
  const Outcome none = run_cli({"plot", sc.string(), "-o", (scratch_dir() / "x").string()});
  EXPECT_EQ(none.code, 1);
  EXPECT_TRUE(has(none.err, "no extension (use .png or .svg)")) << none.err;
}

TEST(CliMessages, PlotWhatIsMissing) {
  const Outcome no_out = run_cli({"plot", (kScenarios / "example_2d.yaml").string()});
  EXPECT_EQ(no_out.code, 1);
  EXPECT_TRUE(has(no_out.err,
                  "auvplan plot: need -o OUT.png, -o OUT.svg, --animate OUT.gif or --frames DIR\n"))
      << no_out.err;
  const Outcome no_scenario = run_cli({"plot", "-o", "x.png"});
  EXPECT_EQ(no_scenario.code, 1);
  EXPECT_TRUE(has(no_scenario.err, "auvplan plot: need SCENARIO\n")) << no_scenario.err;
}

TEST(CliMessages, PlotMissingDirectory) {
  const fs::path out = missing_dir() / "x.png";
  const Outcome o =
      run_cli({"plot", (kScenarios / "example_2d.yaml").string(), "-o", out.string()});
  EXPECT_EQ(o.code, 3);
  EXPECT_TRUE(has(o.err, "directory " + out.parent_path().string() + " does not exist")) << o.err;
  EXPECT_FALSE(has(o.err, "Traceback")) << o.err;
  EXPECT_FALSE(has(o.err, "matplotlib")) << o.err;  // not a missing-package hint
}

TEST(CliMessages, PlotParentIsAFile) {
  const fs::path file = scratch_dir() / "plain_file";
  write_text(file, "x");
  const Outcome o =
      run_cli({"plot", (kScenarios / "example_2d.yaml").string(), "-o", (file / "x.svg").string()});
  EXPECT_EQ(o.code, 3);
  EXPECT_TRUE(has(o.err, file.string() + " is not a directory")) << o.err;
}

TEST(CliMessages, ExportMissingDirectory) {
  const fs::path sc = kScenarios / "example_2d.yaml";
  const fs::path dir = missing_dir();
  const Outcome vtk = run_cli({"export", sc.string(), "--vtk", (dir / "x.vtk").string()});
  EXPECT_EQ(vtk.code, 3);
  EXPECT_TRUE(has(vtk.err, "--vtk " + (dir / "x.vtk").string() + ": directory " + dir.string() +
                               " does not exist"))
      << vtk.err;
  EXPECT_FALSE(has(vtk.err, ": cannot write\n")) << vtk.err;  // never without the reason
  const Outcome js = run_cli({"export", sc.string(), "--json-map", (dir / "x.json").string()});
  EXPECT_EQ(js.code, 3);
  EXPECT_TRUE(has(js.err, "directory " + dir.string() + " does not exist")) << js.err;
  const Outcome is_dir = run_cli({"export", sc.string(), "--vtk", scratch_dir().string()});
  EXPECT_EQ(is_dir.code, 3);
  EXPECT_TRUE(has(is_dir.err, ": is a directory")) << is_dir.err;
}

// Every byte of the message a user sees is printable: the offending byte
// of a binary scenario is shown as \xNN.
void expect_printable(const std::string& s) {
  for (const char c : s) {
    const auto b = static_cast<unsigned char>(c);
    EXPECT_TRUE(b == '\n' || (b >= 0x20U && b < 0x7fU)) << "byte " << int{b} << " in: " << s;
  }
}

TEST(CliMessages, BinaryScenarioShowsTheByteEscaped) {
  // A backslash escape with a DEL byte inside a quoted string.
  const fs::path del = scratch_dir() / "del.yaml";
  write_text(del, std::string("grid: {size: [4, 4]}\nname: \"a\\\x7f\"\n"));
  const Outcome o = run_cli({"plan", del.string()});
  EXPECT_EQ(o.code, 3);
  EXPECT_TRUE(has(o.err, "unknown escape character: \\x7f")) << o.err;
  expect_printable(o.err);

  // An ELF-like binary: NUL bytes after a quote and a backslash.
  const fs::path elf = scratch_dir() / "prog.bin";
  static constexpr char kElf[] =
      "\x7f"
      "ELF\x02\x01\x01\"\\\x00\x00\x00\x03\x00";
  write_text(elf, std::string(kElf, sizeof kElf - 1));
  const Outcome b = run_cli({"plan", elf.string()});
  EXPECT_EQ(b.code, 3);
  EXPECT_TRUE(has(b.err, elf.string() + ": ")) << b.err;
  EXPECT_TRUE(has(b.err, "is it a binary file?")) << b.err;
  expect_printable(b.err);
  const Outcome bj = run_cli({"plan", elf.string(), "--json"});
  EXPECT_EQ(bj.code, 3);
  const json j = json::parse(bj.out);
  EXPECT_EQ(j["status"], "invalid_input");
  expect_printable(j["error"].get<std::string>());
}

// The summary's "path" line against the --json executed path.
std::string cell_text(const json& c) {
  std::string t = "[";
  for (std::size_t i = 0; i < c.size(); ++i) t += (i ? ", " : "") + std::to_string(c[i].get<int>());
  return t + "]";
}

std::string summary_line(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) return line;
  }
  return "";
}

TEST(CliMessages, SummaryPrintsThePath) {
  for (const char* name : {"example_2d.yaml", "paper_3d_current.yaml", "vortex_2d.yaml"}) {
    const fs::path sc = kScenarios / name;
    const Outcome text = run_cli({"plan", sc.string()});
    const Outcome js = run_cli({"plan", sc.string(), "--json"});
    ASSERT_EQ(text.code, 0) << text.err;
    ASSERT_EQ(js.code, 0) << js.err;
    const json path = json::parse(js.out)["executed"]["path"];
    const std::string line = summary_line(text.out, "path      ");
    ASSERT_FALSE(line.empty()) << text.out;
    std::string want = "path      ";
    if (path.size() <= 20) {
      for (std::size_t i = 0; i < path.size(); ++i) want += (i ? " " : "") + cell_text(path[i]);
    } else {
      for (std::size_t i = 0; i < 6; ++i) want += (i ? " " : "") + cell_text(path[i]);
      want += " ... (" + std::to_string(path.size() - 12) + " more) ...";
      for (std::size_t i = path.size() - 6; i < path.size(); ++i) want += " " + cell_text(path[i]);
      want += "  (all cells: --json)";
    }
    EXPECT_EQ(line, want) << name;
  }
}

TEST(CliMessages, SummaryMetricsLegend) {
  const Outcome o = run_cli({"plan", (kScenarios / "example_2d.yaml").string()});
  ASSERT_EQ(o.code, 0) << o.err;
  std::istringstream in(o.out);
  std::string line;
  std::vector<std::string> columns;
  std::string after_table;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("metrics ", 0) == 0) {
      std::istringstream head(line);
      std::string c;
      head >> c;  // "metrics"
      while (head >> c) columns.push_back(c);
      in_table = true;
    } else if (in_table && line.rfind("initial", 0) != 0 && line.rfind("replan", 0) != 0 &&
               line.rfind("executed", 0) != 0) {
      after_table = line;  // the first line after the table's rows
      break;
    }
  }
  ASSERT_GE(columns.size(), 8U) << o.out;
  ASSERT_FALSE(after_table.empty()) << o.out;
  for (const std::string& c : columns) {
    EXPECT_TRUE(has(after_table, c + " ") || has(after_table, c + ",")) << c << ": " << after_table;
  }
  EXPECT_TRUE(has(after_table, "docs/metrics.md")) << after_table;
  EXPECT_TRUE(fs::exists(fs::path(AUVPLAN_SOURCE_DIR) / "docs" / "metrics.md"));
}

// `plot` with a stand-in script that keeps the JSON it is given.
TEST(CliMessages, PlotEventLayerOnlyEventsThatFired) {
  const fs::path keep = scratch_dir() / "plot_input.json";
  const fs::path script = scratch_dir() / "keep_input.py";
  write_text(script, "import shutil, sys\nshutil.copy(sys.argv[1], " + quote(keep.string()) +
                         ")\nopen(sys.argv[3], 'w').close()\n");
  // example_2d: events after 4 (adds [[7, 11], [9, 13]]), 6 (clears) and
  // 500 moves (adds [0, 0]); the goal is reached after 37 moves.
  const fs::path sc = kScenarios / "example_2d.yaml";
  const Outcome run = run_cli({"plan", sc.string(), "--json"});
  ASSERT_EQ(run.code, 0);
  ASSERT_LT(json::parse(run.out)["executed"]["path"].size(), 500U);
  setenv("AUVPLAN_PLOT_SCRIPT", script.string().c_str(), 1);
  const Outcome o = run_cli({"plot", sc.string(), "-o", (scratch_dir() / "ev.png").string()});
  unsetenv("AUVPLAN_PLOT_SCRIPT");
  ASSERT_EQ(o.code, 0) << o.err;
  const json j = json::parse(read_text(keep));
  const int w = j["size"][0].get<int>();
  auto at = [&](const char* layer, int x, int y) {
    return j[layer][static_cast<std::size_t>(x) +
                    static_cast<std::size_t>(w) * static_cast<std::size_t>(y)]
        .get<int>();
  };
  EXPECT_EQ(at("event", 0, 0), 0);  // never fired: not drawn as appearing
  ASSERT_TRUE(j.contains("event_not_reached"));
  EXPECT_EQ(at("event_not_reached", 0, 0), 1);
  EXPECT_EQ(at("event", 8, 12), 1);  // fired after 4 moves
  EXPECT_EQ(at("event_not_reached", 8, 12), 0);
  EXPECT_EQ(at("event", 12, 4), 2);  // cleared after 6 moves
  ASSERT_EQ(j["events_not_reached"].size(), 1U);
  EXPECT_EQ(j["events_not_reached"][0]["after_moves"], 500);
  EXPECT_EQ(j["events_not_reached"][0]["field"], "events[2]");
}

}  // namespace
}  // namespace cli_messages_test
}  // namespace auvplan::cli::test
