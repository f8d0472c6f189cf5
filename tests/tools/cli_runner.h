// Runs the auvplan binary for the tests: exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace auvplan::cli::test {

struct Outcome {
  int code = -1;
  std::string out;
  std::string err;
};

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Writes DIR/NAME.cdl and turns it into DIR/NAME.nc with ncgen (netcdf-bin);
/// the .nc path, or an empty path if ncgen failed.
inline std::filesystem::path ncgen(const std::filesystem::path& dir, const std::string& name,
                                   const std::string& cdl) {
  const std::filesystem::path c = dir / (name + ".cdl");
  const std::filesystem::path n = dir / (name + ".nc");
  write_text(c, cdl);
  const std::string cmd = "ncgen -o " + quote(n.string()) + " " + quote(c.string());
  return std::system(cmd.c_str()) == 0 ? n : std::filesystem::path();
}

/// A fresh scratch directory per test binary run, removed when the program
/// ends (kept with AUVPLAN_KEEP_SCRATCH=1 set, to look at a failure).
struct ScratchDir {
  std::filesystem::path path;
  bool made = false;
  ScratchDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "auvplan_cli_XXXXXX").string();
    made = mkdtemp(tmpl.data()) != nullptr;
    path = made ? std::filesystem::path(tmpl) : std::filesystem::temp_directory_path();
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    const char* keep = std::getenv("AUVPLAN_KEEP_SCRATCH");
    if (!made || (keep != nullptr && *keep != '\0')) return;
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};
inline std::filesystem::path scratch_dir() {
  static const ScratchDir dir;
  return dir.path;
}

/// The binary under test: $AUVPLAN_TEST_CLI if set (the TSan stage of
/// tools/run_tests.sh runs these tests against its instrumented build),
/// else the one this test was built with.
inline std::string cli_path() {
  const char* env = std::getenv("AUVPLAN_TEST_CLI");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(AUVPLAN_CLI);
}

/// Runs the CLI; with limit_kib > 0, under `ulimit -v limit_kib` (address
/// space, so an allocation beyond it fails). Under AddressSanitizer, which
/// reserves terabytes of address space, ASan's max_allocation_size_mb is
/// the limit instead (an allocation beyond it aborts the process).
inline Outcome run_cli(const std::vector<std::string>& args, long limit_kib = 0) {
  static int n = 0;
  const std::filesystem::path out = scratch_dir() / ("out" + std::to_string(n) + ".txt");
  const std::filesystem::path err = scratch_dir() / ("err" + std::to_string(n) + ".txt");
  ++n;
  std::string cmd;
  if (limit_kib > 0) {
#if defined(__SANITIZE_ADDRESS__)
    // appended to the stage's options (its report directory, abort_on_error)
    cmd = "ASAN_OPTIONS=\"${ASAN_OPTIONS:-}:max_allocation_size_mb=" +
          std::to_string(limit_kib / 1024) + ":allocator_may_return_null=0\" ";
#else
    cmd = "ulimit -v " + std::to_string(limit_kib) + " && exec ";
#endif
  }
  cmd += quote(cli_path());
  for (const std::string& a : args) cmd += " " + quote(a);
  cmd += " >" + quote(out.string()) + " 2>" + quote(err.string());
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.code =
      WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  o.out = read_text(out);
  o.err = read_text(err);
  return o;
}

}  // namespace auvplan::cli::test
