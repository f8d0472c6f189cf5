#include "import_common.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <new>
#include <vector>

#include "commands.h"
#include "output.h"

namespace auvplan::cli {
namespace import_common {
namespace {

const char* const kTestFaultEnv = "AUVPLAN_TEST_IMPORT_FAULT";

// Under a sanitizer the import runs in-process: ASan/TSan reserve terabytes
// of address space (RLIMIT_AS would fail every allocation) and libFuzzer
// needs the parser's coverage in its own process.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kIsolate = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kIsolate = false;
#else
constexpr bool kIsolate = true;
#endif
#else
constexpr bool kIsolate = true;
#endif

std::string memory_message(const std::string& input, unsigned long mb, const std::string& detail) {
  return input + ": parsing exceeded the " + std::to_string(mb) + " MB memory limit (" + detail +
         ")";
}

void inject_test_fault() {
  if (env_is(kTestFaultEnv, "spin")) {
    volatile unsigned long n = 0;
    for (;;) n = n + 1;  // until RLIMIT_CPU
  }
  if (env_is(kTestFaultEnv, "abort")) std::abort();
  if (env_is(kTestFaultEnv, "alloc")) {
    std::vector<std::vector<char>> hog;
    for (;;) hog.emplace_back(std::size_t{64} << 20, '\1');  // until std::bad_alloc
  }
}

ImportResult run_here(const std::string& input, unsigned long mb,
                      const std::function<std::string()>& work) {
  try {
    inject_test_fault();
    return ImportResult{0, work()};
  } catch (const ImportError& e) {
    return ImportResult{3, e.what()};
  } catch (const MemoryLimitError& e) {
    return ImportResult{3, memory_message(input, mb, e.what())};
  } catch (const std::bad_alloc&) {
    return ImportResult{3, memory_message(input, mb, "std::bad_alloc")};
  }
}

const char* signal_abbrev(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGABRT: return "SIGABRT";
    case SIGTRAP: return "SIGTRAP";
    case SIGSYS: return "SIGSYS";
    case SIGXCPU: return "SIGXCPU";
    case SIGXFSZ: return "SIGXFSZ";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    case SIGPIPE: return "SIGPIPE";
    default: return "signal";
  }
}

// A limit already set on this process (e.g. `ulimit -v`) stays if lower:
// a process cannot raise its hard limit.
rlimit lowered(int resource, rlim_t soft, rlim_t hard) {
  rlimit cur{};
  if (getrlimit(resource, &cur) == 0 && cur.rlim_max != RLIM_INFINITY) {
    hard = std::min(hard, cur.rlim_max);
    soft = std::min(soft, hard);
  }
  return rlimit{soft, hard};
}

[[noreturn]] void child_main(const std::string& input, const ParseLimits& lim, int out_fd,
                             const std::function<std::string()>& work) {
  const rlim_t mem = static_cast<rlim_t>(lim.max_memory_mb) << 20;
  const rlimit as = lowered(RLIMIT_AS, mem, mem);
  const rlimit cpu = lowered(RLIMIT_CPU, static_cast<rlim_t>(lim.max_cpu_s),
                             static_cast<rlim_t>(lim.max_cpu_s + 1));
  const rlimit core{0, 0};
  // No core file, also not through a core_pattern pipe (non-dumpable).
  if (setrlimit(RLIMIT_CORE, &core) != 0 || prctl(PR_SET_DUMPABLE, 0, 0, 0, 0) != 0 ||
      setrlimit(RLIMIT_AS, &as) != 0 || setrlimit(RLIMIT_CPU, &cpu) != 0) {
    _exit(125);
  }
  const ImportResult r = run_here(input, lim.max_memory_mb, work);
  // Status byte then the text; the parent reads until EOF.
  const std::string msg = std::string(1, static_cast<char>('0' + r.code)) + r.text;
  const char* p = msg.data();
  std::size_t left = msg.size();
  while (left > 0) {
    const ssize_t n = ::write(out_fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(126);
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  _exit(r.code);  // no atexit handlers, no second flush of the parent's buffers
}

}  // namespace
}  // namespace import_common

using import_common::lowered;

bool env_is(const char* name, const char* value) {
  const char* v = std::getenv(name);
  return v != nullptr && std::strcmp(v, value) == 0;
}

bool parse_number(const std::string& s, double& v) {
  std::size_t used = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == s.size() && std::isfinite(v);
}

bool parse_pair(const std::string& s, char sep, double& a, double& b) {
  const std::size_t p = s.find(sep);
  return p != std::string::npos && parse_number(s.substr(0, p), a) &&
         parse_number(s.substr(p + 1), b);
}

bool parse_limit(const std::string& v, unsigned long lo, unsigned long hi, unsigned long& out) {
  if (v.empty() || v.size() > 9 || v.find_first_not_of("0123456789") != std::string::npos)
    return false;
  out = std::stoul(v);
  return out >= lo && out <= hi;
}

// A cell centre on the data's edge row may miss it by the tangent plane's
// curvature (centimetres): `edge_slack` lets it take the edge value.
bool bracket(const std::vector<double>& c, double t, Bracket& b, double edge_slack) {
  const std::size_t n = c.size();
  if (n == 1) {
    b = Bracket{0, 0, 0.0};
    return std::fabs(t - c[0]) <= 1e-9 * std::max(1.0, std::fabs(t));
  }
  const bool up = c[n - 1] > c[0];
  const double lo = up ? c[0] : c[n - 1];
  const double hi = up ? c[n - 1] : c[0];
  const double spacing = t < 0.5 * (lo + hi) ? std::fabs(up ? c[1] - c[0] : c[n - 2] - c[n - 1])
                                             : std::fabs(up ? c[n - 1] - c[n - 2] : c[0] - c[1]);
  const double eps = 1e-9 * std::max(1.0, std::fabs(hi - lo));
  const double edge = std::max(eps, edge_slack * spacing);
  if (t < lo - edge || t > hi + edge) return false;
  t = std::clamp(t, lo, hi);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double a = c[i];
    const double z = c[i + 1];
    if ((t >= std::min(a, z) - eps) && (t <= std::max(a, z) + eps)) {
      b.i0 = i;
      b.i1 = i + 1;
      b.w1 = std::clamp((t - a) / (z - a), 0.0, 1.0);
      return true;
    }
  }
  return false;
}

GeoRef import_georef(const Scenario& s, bool have_origin, double lat0, double lon0,
                     double cell_size) {
  GeoRef geo;
  if (s.has_geo) {
    geo = s.geo;
    const bool same_origin = !have_origin || (std::fabs(lat0 - geo.lat0) <= 1e-12 &&
                                              std::fabs(lon0 - geo.lon0) <= 1e-12);
    const bool same_cell =
        cell_size <= 0.0 || std::fabs(cell_size - geo.cell_size) <= 1e-12 * cell_size;
    if (!same_origin || !same_cell) {
      throw ImportError(s.file +
                        ": geo: " + std::string(!same_origin ? "--origin" : "--cell-size") +
                        " differs from the scenario's georeference (drop the option or edit geo:)");
    }
    return geo;
  }
  if (!have_origin || cell_size <= 0.0)
    throw ImportError(s.file +
                      ": geo: missing: give --origin and --cell-size, or geo: in the "
                      "grid scenario");
  geo.lat0 = lat0;
  geo.lon0 = lon0;
  geo.cell_size = cell_size;
  const double reach = std::hypot((s.dims.width - 1) * cell_size, (s.dims.height - 1) * cell_size);
  if (reach > kMaxGeoExtent) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "--cell-size: the grid reaches %g km from the origin, beyond the %g km the "
                  "tangent plane is used for",
                  reach / 1000.0, kMaxGeoExtent / 1000.0);
    throw ImportError(s.file + ": " + buf);
  }
  return geo;
}

Scenario import_grid(const ImportArgs& a, GeoRef& geo) {
  Scenario s;
  try {
    s = load_scenario(a.grid);
  } catch (const ScenarioError& e) {
    throw ImportError(e.what());
  }
  geo = import_georef(s, a.have_origin, a.lat0, a.lon0, a.cell);
  return s;
}

ImportResult run_import_isolated(const std::string& input, const std::string& parser,
                                 ParseLimits lim, const std::function<std::string()>& work) {
  // The memory limit the child will run under (lim's, or a lower one this
  // process already has), for the messages (the child sets it again).
  const rlim_t mem = static_cast<rlim_t>(lim.max_memory_mb) << 20;
  lim.max_memory_mb = static_cast<unsigned long>(lowered(RLIMIT_AS, mem, mem).rlim_max >> 20);
  if (!import_common::kIsolate) return import_common::run_here(input, lim.max_memory_mb, work);

  int fds[2] = {-1, -1};
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    return ImportResult{
        3, input + ": cannot start the parsing process (pipe: " + std::strerror(errno) + ")"};
  }
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return ImportResult{
        3, input + ": cannot start the parsing process (fork: " + std::strerror(err) + ")"};
  }
  if (pid == 0) {
    ::close(fds[0]);
    import_common::child_main(input, lim, fds[1], work);
  }
  ::close(fds[1]);

  constexpr std::size_t kMaxReply = 1U << 20;
  std::string reply;
  bool timed_out = false;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(2 * lim.max_cpu_s + 10);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      ::kill(pid, SIGKILL);
      break;
    }
    pollfd pfd{fds[0], POLLIN, 0};
    const int pr = ::poll(&pfd, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (pr < 0 && errno == EINTR) continue;
    if (pr <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child is gone (or closed its end)
    if (reply.size() < kMaxReply) reply.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  rusage ru{};
  while (::wait4(pid, &status, 0, &ru) < 0 && errno == EINTR) {
  }
  const double cpu_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                       1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);

  const std::string limits = " (limits: " + std::to_string(lim.max_memory_mb) + " MB, " +
                             std::to_string(lim.max_cpu_s) + " s CPU)";
  if (timed_out) {
    return ImportResult{3, input + ": parsing took over " + std::to_string(2 * lim.max_cpu_s + 10) +
                               " s of wall time; the parsing process was killed"};
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGXCPU || (sig == SIGKILL && cpu_s >= static_cast<double>(lim.max_cpu_s))) {
      return ImportResult{3, input + ": parsing took over " + std::to_string(lim.max_cpu_s) +
                                 " s of CPU time (" + import_common::signal_abbrev(sig) +
                                 "); the parsing process was stopped"};
    }
    return ImportResult{3, input + ": the " + parser + " parser crashed: signal " +
                               std::to_string(sig) + " (" + import_common::signal_abbrev(sig) +
                               ", " + strsignal(sig) + ")" + limits};
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if ((code == 0 || code == 3) && !reply.empty() && reply[0] == static_cast<char>('0' + code)) {
    return ImportResult{code, reply.substr(1)};
  }
  return ImportResult{3, input + ": the parsing process ended without a result (exit status " +
                             std::to_string(code) + ")" + limits};
}

std::string temp_output_path(const std::string& out) {
  const std::size_t slash = out.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : out.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? out : out.substr(slash + 1);
  return dir + "." + base + ".tmp-" + std::to_string(::getpid());
}

int parse_import_args(const std::vector<std::string>& args, const std::string& command,
                      const char* help, const std::vector<std::string>& own,
                      const ImportOption& take, ImportArgs& o) {
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      std::cout << help;
      return 0;
    }
    if (a == "--json") {
      o.as_json = true;
      continue;
    }
    const bool mine = std::find(own.begin(), own.end(), a) != own.end();
    const bool takes = mine || a == "--grid" || a == "--origin" || a == "--cell-size" ||
                       a == "-o" || a == "--max-memory" || a == "--max-cpu";
    if (takes) {
      if (i + 1 >= args.size()) {
        std::cerr << command << ": " << a << " needs a value\n";
        return kExitUsage;
      }
      const std::string& v = args[++i];
      int code = 0;
      if (mine) {
        code = take(a, v);
      } else if (a == "--grid") {
        o.grid = v;
      } else if (a == "-o") {
        o.out = v;
      } else if (a == "--origin") {
        o.have_origin = parse_pair(v, ',', o.lat0, o.lon0) && std::fabs(o.lat0) <= 90.0 &&
                        std::fabs(o.lon0) <= 180.0;
        code = o.have_origin ? 0 : kExitUsage;
      } else if (a == "--cell-size") {
        code = parse_number(v, o.cell) && o.cell > 0.0 ? 0 : kExitUsage;
      } else if (a == "--max-memory") {
        code = parse_limit(v, 64, 1UL << 20, o.limits.max_memory_mb) ? 0 : kExitUsage;
      } else {
        code = parse_limit(v, 1, 86400, o.limits.max_cpu_s) ? 0 : kExitUsage;
      }
      if (code != 0) {
        std::cerr << command << ": bad value for " << a << ": '" << v << "'\n";
        return code;
      }
      continue;
    }
    if (!a.empty() && a[0] == '-') {
      std::cerr << command << ": unknown option " << a << "\n" << help;
      return kExitUsage;
    }
    if (!o.in.empty()) {
      std::cerr << command << ": one input file only\n";
      return kExitUsage;
    }
    o.in = a;
  }
  if (o.in.empty() || o.grid.empty() || o.out.empty()) {
    std::cerr << command << ": need FILE, --grid and -o\n" << help;
    return kExitUsage;
  }
  return -1;
}

int report_import(const ImportResult& r, bool as_json,
                  const std::function<std::string(const nlohmann::ordered_json&)>& line) {
  if (r.code != 0) {
    std::cerr << r.text << "\n";
    if (as_json) {
      const nlohmann::ordered_json j = {{"status", "invalid_input"}, {"error", r.text}};
      std::cout << json_text(j) << "\n";
    }
    return 3;
  }
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(r.text);
  if (as_json) {
    std::cout << json_text(j) << "\n";
  } else {
    std::cout << line(j) << "\n";
  }
  return 0;
}

ImportResult commit_output(ImportResult r, const std::string& tmp, const std::string& out) {
  if (r.code == 0 && std::rename(tmp.c_str(), out.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    (void)std::remove(tmp.c_str());
    return ImportResult{3, out + ": cannot write (rename: " + why + ")"};
  }
  if (r.code != 0) (void)std::remove(tmp.c_str());
  return r;
}

}  // namespace auvplan::cli
