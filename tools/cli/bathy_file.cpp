#include "bathy_file.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace auvplan::cli {
namespace bathy_file {
namespace {

constexpr long kMaxSide = 1L << 16;

std::string line_error(std::size_t line, const std::string& why) {
  return "line " + std::to_string(line) + ": " + why;
}

// One whitespace-separated word from p (advanced past it); "" at the end.
std::string word(const char*& p, const char* end) {
  while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
  const char* b = p;
  while (p < end && *p != ' ' && *p != '\t' && *p != '\r') ++p;
  return std::string(b, p);
}

bool to_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  if (s == "nan") {
    v = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  char* e = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &e);
  return errno == 0 && e == s.c_str() + s.size() && std::isfinite(v);
}

bool to_long(const std::string& s, long& v) {
  if (s.empty() || s.size() > 12) return false;
  char* e = nullptr;
  errno = 0;
  v = std::strtol(s.c_str(), &e, 10);
  return errno == 0 && e == s.c_str() + s.size();
}

}  // namespace
}  // namespace bathy_file

bool read_bathy_file(const std::string& path, BathyGrid& out, std::string& error) {
  using bathy_file::line_error;
  using bathy_file::word;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = std::string("cannot open (") + std::strerror(errno) + ")";
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    error = "read error";
    return false;
  }
  const std::string text = ss.str();
  const char* p = text.data();
  const char* const end = p + text.size();
  BathyGrid g;
  std::size_t line = 0;
  enum { kMagic, kDims, kBody } state = kMagic;
  std::size_t columns = 0;
  while (p < end) {
    const char* nl =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* le = nl != nullptr ? nl : end;
    ++line;
    const char* q = p;
    p = nl != nullptr ? nl + 1 : end;
    const std::string first = word(q, le);
    if (first.empty() || first[0] == '#') continue;
    if (state == kMagic) {
      const std::string v = word(q, le);
      if (first != "auvplan-bathymetry" || v != "1" || !word(q, le).empty()) {
        error = line_error(line, "expected 'auvplan-bathymetry 1'");
        return false;
      }
      state = kDims;
      continue;
    }
    if (state == kDims) {
      long d[3] = {0, 0, 0};
      bool ok = first == "dims";
      for (long& x : d)
        ok = ok && bathy_file::to_long(word(q, le), x) && x >= 1 && x <= bathy_file::kMaxSide;
      ok = ok && word(q, le).empty();
      if (!ok) {
        error = line_error(line, "expected 'dims W H D' with 1 <= W, H, D <= 65536");
        return false;
      }
      columns = static_cast<std::size_t>(d[0]) * static_cast<std::size_t>(d[1]);
      if (columns > text.size() / 4) {  // every column line takes at least 4 bytes
        error = line_error(line, "dims " + std::to_string(d[0]) + " x " + std::to_string(d[1]) +
                                     " need more column lines than the file can hold");
        return false;
      }
      g.dims = Dims{static_cast<std::int32_t>(d[0]), static_cast<std::int32_t>(d[1]),
                    static_cast<std::int32_t>(d[2])};
      g.seabed.reserve(columns);
      g.from.reserve(columns);
      state = kBody;
      continue;
    }
    if (first == "frame" && g.seabed.empty() && !g.has_frame) {
      bool ok = bathy_file::to_double(word(q, le), g.lat0) &&
                bathy_file::to_double(word(q, le), g.lon0) &&
                bathy_file::to_double(word(q, le), g.cell_size) && word(q, le).empty();
      ok = ok && std::fabs(g.lat0) <= 90.0 && std::fabs(g.lon0) <= 180.0 && g.cell_size > 0.0;
      if (!ok) {
        error = line_error(line, "expected 'frame LAT LON CELL_SIZE'");
        return false;
      }
      g.has_frame = true;
      continue;
    }
    double seabed = 0.0;
    long from = 0;
    const std::string second = word(q, le);
    if (!bathy_file::to_double(first, seabed) || !bathy_file::to_long(second, from) ||
        !word(q, le).empty()) {
      error = line_error(line, "expected 'SEABED FROM' (metres or nan, a layer index)");
      return false;
    }
    if (from < 0 || from > g.dims.depth) {
      error = line_error(
          line, "FROM " + std::to_string(from) + " is outside 0.." + std::to_string(g.dims.depth));
      return false;
    }
    if (g.seabed.size() == columns) {
      error = line_error(line, "more than " + std::to_string(columns) + " column lines");
      return false;
    }
    g.seabed.push_back(static_cast<float>(seabed));
    g.from.push_back(static_cast<std::int32_t>(from));
  }
  if (state != kBody) {
    error = state == kMagic ? "empty file, expected 'auvplan-bathymetry 1'"
                            : "missing 'dims W H D' line";
    return false;
  }
  if (g.seabed.size() != columns) {
    error = "has " + std::to_string(g.seabed.size()) + " column lines, dims need " +
            std::to_string(columns);
    return false;
  }
  out = std::move(g);
  return true;
}

bool write_bathy_file(const std::string& path, const BathyGrid& g,
                      const std::vector<std::string>& comments) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  bool ok = std::fprintf(f, "auvplan-bathymetry 1\n") > 0;
  for (const std::string& c : comments) ok = ok && std::fprintf(f, "# %s\n", c.c_str()) > 0;
  ok = ok && std::fprintf(f, "dims %d %d %d\n", static_cast<int>(g.dims.width),
                          static_cast<int>(g.dims.height), static_cast<int>(g.dims.depth)) > 0;
  if (g.has_frame)
    ok = ok && std::fprintf(f, "frame %.12f %.12f %.17g\n", g.lat0, g.lon0, g.cell_size) > 0;
  for (std::size_t i = 0; ok && i < g.seabed.size(); ++i) {
    const float s = g.seabed[i];
    ok = std::isnan(s) ? std::fprintf(f, "nan %d\n", static_cast<int>(g.from[i])) > 0
                       : std::fprintf(f, "%.3f %d\n", static_cast<double>(s),
                                      static_cast<int>(g.from[i])) > 0;
  }
  ok = std::fclose(f) == 0 && ok;
  return ok;
}

}  // namespace auvplan::cli
