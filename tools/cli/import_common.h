// What the importers of untrusted files (`auvplan current import`,
// `auvplan bathy import`) share: their error types, the option parsers, the
// georeference taken from the grid scenario, and crash isolation (the
// parse runs in a forked child under RLIMIT_AS / RLIMIT_CPU, its output goes
// to a temporary that is renamed over the target only on success). Policy:
// docs/reliability.md and docs/geo.md. Host-only (POSIX).
#pragma once

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "geo.h"
#include "scenario.h"

namespace auvplan::cli {

/// Invalid input: what() is "FILE: FIELD: REASON" (or "FILE: REASON").
struct ImportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The parse needed more memory than the limit (std::bad_alloc, NC_ENOMEM).
struct MemoryLimitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// True when environment variable `name` is set to exactly `value`. O(1).
bool env_is(const char* name, const char* value);

/// A whole-string finite double. O(length).
bool parse_number(const std::string& s, double& v);
/// "A<sep>B", both finite doubles. O(length).
bool parse_pair(const std::string& s, char sep, double& a, double& b);
/// A decimal integer in [lo, hi] (at most 9 digits). O(length).
bool parse_limit(const std::string& v, unsigned long lo, unsigned long hi, unsigned long& out);

/// Linear interpolation weights along one coordinate axis.
struct Bracket {
  std::size_t i0 = 0, i1 = 0;
  double w1 = 0.0;  ///< weight of i1 (1 - w1 for i0)
};

/// The two coordinates around `t` in strictly monotonic `c` (not empty);
/// false if t is outside them by more than `edge_slack` times the spacing
/// at the nearer end (then t takes the edge value). O(c.size()).
bool bracket(const std::vector<double>& c, double t, Bracket& b, double edge_slack = 0.0);

/// The georeference of an import: the grid scenario's geo:, or --origin and
/// --cell-size (then checked against the kMaxGeoExtent reach of the grid);
/// both given must agree. Throws ImportError naming `s.file` and geo: (or
/// the option). O(1).
GeoRef import_georef(const Scenario& s, bool have_origin, double lat0, double lon0,
                     double cell_size);

struct ImportArgs;

/// The grid scenario of an import (`--grid`) with its georeference
/// (import_georef over the --origin / --cell-size in `a`). Throws
/// ImportError with the scenario's "FILE: FIELD: REASON". O(scenario).
Scenario import_grid(const ImportArgs& a, GeoRef& geo);

/// Limits of the parsing process.
struct ParseLimits {
  unsigned long max_memory_mb = 1024;
  unsigned long max_cpu_s = 60;
};

/// What a parse produced: exit 0 (its text is the JSON summary) or 3 (its
/// text is the message).
struct ImportResult {
  int code = 3;
  std::string text;
};

/// Runs `work` (which writes its output to a temporary and returns the
/// JSON summary text, throwing ImportError / MemoryLimitError /
/// std::bad_alloc on bad input) in a child process under `limits` with no
/// core dump, and turns every way the child can end into an ImportResult
/// whose message names `input` and `parser` (e.g. "NetCDF", "GDAL"):
/// crash (the signal), CPU time-out, memory limit, wall time-out. Under a
/// sanitizer `work` runs in this process instead (RLIMIT_AS would break
/// ASan; libFuzzer needs the coverage). The test-only fault switch
/// AUVPLAN_TEST_IMPORT_FAULT (spin, abort, alloc) acts before `work`.
/// Bounded by the limits: the child is killed after 2 * max_cpu_s + 10 s of
/// wall time.
ImportResult run_import_isolated(const std::string& input, const std::string& parser,
                                 ParseLimits limits, const std::function<std::string()>& work);

/// Where an importer writes before the rename: ".NAME.tmp-PID" next to
/// `out`. O(length).
std::string temp_output_path(const std::string& out);

/// The options both importers take: FILE, --grid, -o, --origin,
/// --cell-size, --max-memory, --max-cpu, --json.
struct ImportArgs {
  std::string in, grid, out;
  bool have_origin = false;
  double lat0 = 0.0, lon0 = 0.0, cell = 0.0;
  ParseLimits limits;
  bool as_json = false;
};

/// One importer's own value option: returns 0 if taken, else the exit code
/// for a bad value (kExitUsage, or 3 when the value is bad input).
using ImportOption = std::function<int(const std::string& name, const std::string& value)>;

/// Parses `args` after "import" for `command` (e.g. "auvplan bathy
/// import"): the common options into `o`, the names in `own` (each takes a
/// value) through `take`. Returns -1 to go on, or the exit code after
/// printing the message (0 for --help, which prints `help`). O(args).
int parse_import_args(const std::vector<std::string>& args, const std::string& command,
                      const char* help, const std::vector<std::string>& own,
                      const ImportOption& take, ImportArgs& o);

/// Prints a finished import: the error (and with --json its JSON) on
/// failure, exit 3; else the JSON summary with --json or `line(summary)`,
/// exit 0. O(summary size).
int report_import(const ImportResult& r, bool as_json,
                  const std::function<std::string(const nlohmann::ordered_json&)>& line);

/// After run_import_isolated: on success renames `tmp` over `out` (a rename
/// failure becomes code 3 with the reason); on failure removes `tmp`. The
/// output is never left half written.
ImportResult commit_output(ImportResult r, const std::string& tmp, const std::string& out);

}  // namespace auvplan::cli
