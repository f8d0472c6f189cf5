// tools/run_example.sh SCENARIO --json > f must leave valid JSON in f: the
// build's output goes to stderr, only the plan to stdout. The script runs
// for real (configure + build of `auvplan` in this build tree, a no-op when
// it is up to date), and its stdout must equal `auvplan plan --json`.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace auvplan::cli::test {
namespace run_example_test {  // this file's helpers: one unit with the folder's other tests in
                              // unity builds
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

void drop_micros(json& j) {
  if (j.is_object()) {
    j.erase("micros");
    for (auto& [key, value] : j.items()) drop_micros(value);
  } else if (j.is_array()) {
    for (json& v : j) drop_micros(v);
  }
}

TEST(RunExample, JsonAloneOnStdout) {
  const fs::path src(AUVPLAN_SOURCE_DIR);
  const fs::path out = scratch_dir() / "run_example.json";
  const fs::path err = scratch_dir() / "run_example.err";
  for (const char* name : {"example_2d.yaml", "paper_3d_current.yaml"}) {
    const std::string scenario = "tools/scenarios/" + std::string(name);
    const std::string cmd = "AUVPLAN_BUILD_PREFIX=" + quote(AUVPLAN_BUILD_DIR) + " " +
                            quote((src / "tools" / "run_example.sh").string()) + " " +
                            quote(scenario) + " --json >" + quote(out.string()) + " 2>" +
                            quote(err.string());
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd << "\n" << read_text(err);
    const std::string text = read_text(out);
    json got;
    ASSERT_NO_THROW(got = json::parse(text)) << "stdout is not one JSON value:\n" << text;
    ASSERT_TRUE(got.is_object());
    EXPECT_EQ(got["status"], "ok");
    // the build talked, on stderr
    EXPECT_NE(read_text(err).find("auvplan plan " + scenario), std::string::npos) << read_text(err);
    const Outcome direct = run_cli({"plan", (src / scenario).string(), "--json"});
    ASSERT_EQ(direct.code, 0) << direct.err;
    json want = json::parse(direct.out);
    drop_micros(got);
    drop_micros(want);
    EXPECT_EQ(got, want) << name;
  }
}

}  // namespace
}  // namespace run_example_test
}  // namespace auvplan::cli::test
