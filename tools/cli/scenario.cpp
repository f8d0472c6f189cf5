#include "scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

#include "auvplan/core/current_field.h"
#include "auvplan/core/distance_field.h"
#include "auvplan/core/grid.h"
#include "bathy_file.h"
#include "current_file.h"

namespace auvplan::cli {

ScenarioError::ScenarioError(const std::string& file, const std::string& field,
                             const std::string& reason)
    : std::runtime_error(file + ": " + field + ": " + reason),
      file_(file),
      field_(field),
      reason_(reason) {}

std::string format_cell(const Cell& c, int dim) {
  std::ostringstream s;
  s << '[' << c.x << ", " << c.y;
  if (dim == 3) s << ", " << c.z;
  s << ']';
  return s.str();
}

std::string format_dims(const Dims& d, int dim) {
  std::ostringstream s;
  s << d.width << " x " << d.height;
  if (dim == 3) s << " x " << d.depth;
  return s.str();
}

Vec3 CurrentSpec::at(const Cell& c) const noexcept {
  const Vec3 p(c.x, c.y, c.z);
  switch (kind) {
    case Kind::kUniform: return uniform;
    case Kind::kVortex: return fields::rankine_vortex(p, centre, radius, peak);
    case Kind::kDoubleGyre: return fields::double_gyre(p, length, amplitude);
    case Kind::kJet: return fields::jet(p, y0, width, peak);
    case Kind::kFile:
      return (*samples)[static_cast<std::size_t>(c.x) +
                        static_cast<std::size_t>(sample_dims.width) *
                            (static_cast<std::size_t>(c.y) +
                             static_cast<std::size_t>(sample_dims.height) *
                                 static_cast<std::size_t>(c.z))];
  }
  return uniform;
}

namespace {

// Shortest round-trip text of a number, for messages ("1.5", "-1", "16").
std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  std::string t = s.str();
  // prefer the shortest form that reads back the same, without an exponent
  // for ordinary magnitudes ("10", not "1e+01")
  for (int p = 1; p <= 17; ++p) {
    std::ostringstream q;
    q.precision(p);
    q << v;
    const bool exponent = q.str().find('e') != std::string::npos;
    if (std::stod(q.str()) == v && (!exponent || std::fabs(v) >= 1e15 || std::fabs(v) < 1e-4))
      return q.str();
  }
  return t;
}

// Offset of the first NUL byte or invalid UTF-8 sequence in `t`, npos if
// none (for the syntax error of a binary file). O(t.size()).
std::size_t first_non_utf8(const std::string& t) {
  std::size_t i = 0;
  while (i < t.size()) {
    const auto b = static_cast<unsigned char>(t[i]);
    if (b == 0U) return i;
    std::size_t n = 0;
    if (b < 0x80U) {
      n = 0;
    } else if (b >= 0xc2U && b <= 0xdfU) {
      n = 1;
    } else if (b >= 0xe0U && b <= 0xefU) {
      n = 2;
    } else if (b >= 0xf0U && b <= 0xf4U) {
      n = 3;
    } else {
      return i;
    }
    if (i + n >= t.size() && n > 0) return i;
    for (std::size_t k = 1; k <= n; ++k) {
      if ((static_cast<unsigned char>(t[i + k]) & 0xc0U) != 0x80U) return i;
    }
    i += n + 1;
  }
  return std::string::npos;
}

const char* kind_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return n.Tag() == "!" ? "a string" : "a scalar";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Undefined: return "nothing";
  }
  return "something else";
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar())
    return n.Tag() == "!" ? "the string \"" + n.Scalar() + "\"" : "\"" + n.Scalar() + "\"";
  return kind_name(n);
}

using Coord = std::int64_t;
constexpr double kMaxSensorRange = 64.0;  // scan cost per move is O(R^(dim + 1))
struct CellIn {
  Coord v[3] = {0, 0, 0};
};

class Loader {
 public:
  explicit Loader(std::string file, const std::string* text = nullptr)
      : file_(std::move(file)), text_(text) {}

  Scenario load() {
    const YAML::Node root = parse_file();
    Scenario s;
    s.file = file_;
    if (!root.IsMap()) fail("(top level)", "expected a mapping of sections, got " + describe(root));
    keys(root, "",
         {"name", "description", "grid", "start", "goal", "obstacles", "cost", "vehicle", "current",
          "events", "sensor", "waypoints", "geo"});
    if (root["name"]) s.name = string(root["name"], "name");
    if (root["description"]) (void)string(root["description"], "description");

    load_grid(required(root, "", "grid"), s);
    if (present(root["geo"])) load_geo(root["geo"], s);
    start_ = cell(required(root, "", "start"), "start");
    goal_ = cell(required(root, "", "goal"), "goal");
    in_grid(start_, "start");
    in_grid(goal_, "goal");
    s.start = to_cell(start_);
    s.goal = to_cell(goal_);

    if (present(root["obstacles"])) {
      const YAML::Node list = sequence(root["obstacles"], "obstacles");
      for (std::size_t i = 0; i < list.size(); ++i) {
        obstacle(list[i], "obstacles[" + std::to_string(i) + "]", true, s.obstacles);
      }
    }
    if (present(root["cost"])) load_cost(root["cost"], s);
    if (present(root["vehicle"])) {
      const YAML::Node v = mapping(root["vehicle"], "vehicle");
      keys(v, "vehicle", {"speed"});
      if (present(v["speed"])) {
        s.params.speed = number(v["speed"], "vehicle.speed");
        if (!(s.params.speed > 0.0))
          fail("vehicle.speed", num(s.params.speed) + " is not positive");
      }
    }
    if (present(root["current"])) load_current(root["current"], s);
    check_current(s);
    if (present(root["events"])) load_events(root["events"], s);
    if (present(root["sensor"])) load_sensor(root["sensor"], s);
    if (present(root["waypoints"])) {
      const YAML::Node w = mapping(root["waypoints"], "waypoints");
      keys(w, "waypoints", {"max_cost_increase"});
      if (present(w["max_cost_increase"])) {
        s.waypoints.max_cost_increase =
            non_negative(w["max_cost_increase"], "waypoints.max_cost_increase");
      }
    }

    // Backstop: the core must accept what we accept.
    if (const char* bad = invalid_cost_field(s.params)) {
      fail("cost", std::string("the core rejects parameter ") + bad);
    }
    check_endpoint(s, start_, "start");
    check_endpoint(s, goal_, "goal");
    s.seabed = seabed_;
    return s;
  }

 private:
  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw ScenarioError(file_, field, reason);
  }

  // An empty key is shown as "" (a fuzzed file had one: the error named no field).
  static std::string join(const std::string& parent, const std::string& key) {
    const std::string shown = key.empty() ? std::string("\"\"") : key;
    return parent.empty() ? shown : parent + "." + shown;
  }

  YAML::Node parse_file() {
    if (text_ != nullptr) return parse_text(*text_);
    std::ifstream in(file_, std::ios::binary);
    if (!in) fail("(file)", std::string("cannot open: ") + std::strerror(errno));
    if (std::filesystem::is_directory(file_)) fail("(file)", "is a directory");
    // a device or FIFO (/dev/zero, a pipe) would be read forever or block
    if (!std::filesystem::is_regular_file(file_)) fail("(file)", "not a regular file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) fail("(file)", "read error");
    return parse_text(text.str());
  }

  YAML::Node parse_text(const std::string& text) {
    try {
      const YAML::Node root = YAML::Load(text);
      if (!root || root.IsNull()) fail("(file)", "empty document, expected a scenario mapping");
      return root;
    } catch (const YAML::ParserException& e) {
      // yaml-cpp quotes the offending byte raw (a control byte would print
      // as nothing): show it escaped, and say when the file is not text.
      std::string msg;
      for (const char ch : e.msg) {
        const auto b = static_cast<unsigned char>(ch);
        if (b < 0x20U || b >= 0x7fU) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\x%02x", static_cast<unsigned>(b));
          msg += esc;
        } else {
          msg += ch;
        }
      }
      const std::size_t bad = first_non_utf8(text);
      if (bad != std::string::npos) {
        msg += "; not a UTF-8 text file (byte " + std::to_string(bad) + " is " +
               (text[bad] == '\0' ? std::string("a NUL") : std::string("not UTF-8")) +
               "): is it a binary file?";
      }
      fail("line " + std::to_string(e.mark.line + 1) + ", column " +
               std::to_string(e.mark.column + 1),
           "YAML syntax error: " + msg);
    }
  }

  static bool present(const YAML::Node& n) { return n && !n.IsNull(); }

  YAML::Node required(const YAML::Node& parent, const std::string& field, const char* key) const {
    const YAML::Node n = parent[key];
    if (!present(n)) fail(join(field, key), "missing (required)");
    return n;
  }

  // Every key known, none twice.
  void keys(const YAML::Node& map, const std::string& field,
            std::initializer_list<const char*> known) const {
    std::set<std::string> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(field.empty() ? "(top level)" : field, "keys must be names");
      const std::string& k = kv.first.Scalar();
      bool ok = false;
      for (const char* name : known) ok = ok || k == name;
      if (!ok) {
        std::string list;
        for (const char* name : known) list += (list.empty() ? "" : ", ") + std::string(name);
        fail(join(field, k), "unknown key (expected one of: " + list + ")");
      }
      if (!seen.insert(k).second) fail(join(field, k), "duplicate key");
    }
  }

  YAML::Node mapping(const YAML::Node& n, const std::string& field) const {
    if (!n.IsMap()) fail(field, "expected a mapping, got " + describe(n));
    return n;
  }
  YAML::Node sequence(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence()) fail(field, "expected a list, got " + describe(n));
    return n;
  }

  double number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(field, "expected a number, got " + describe(n));
    if (n.Tag() == "!") fail(field, "expected a number, got " + describe(n));
    double v = 0.0;
    if (!YAML::convert<double>::decode(n, v)) fail(field, "expected a number, got " + describe(n));
    if (!std::isfinite(v)) fail(field, n.Scalar() + " is not a finite number");
    return v;
  }

  Coord integer(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar() || n.Tag() == "!") fail(field, "expected an integer, got " + describe(n));
    long long i = 0;
    if (YAML::convert<long long>::decode(n, i)) return i;
    double v = 0.0;
    if (!YAML::convert<double>::decode(n, v))
      fail(field, "expected an integer, got " + describe(n));
    if (!std::isfinite(v)) fail(field, n.Scalar() + " is not a finite number");
    if (std::floor(v) != v || std::fabs(v) > 9.0e15) fail(field, n.Scalar() + " is not an integer");
    return static_cast<Coord>(v);
  }

  bool boolean(const YAML::Node& n, const std::string& field) const {
    bool b = false;
    if (!n.IsScalar() || n.Tag() == "!" || !YAML::convert<bool>::decode(n, b)) {
      fail(field, "expected true or false, got " + describe(n));
    }
    return b;
  }

  std::string string(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(field, "expected a string, got " + describe(n));
    return n.Scalar();
  }

  double non_negative(const YAML::Node& n, const std::string& field) const {
    const double v = number(n, field);
    if (v < 0.0) fail(field, num(v) + " is negative");
    return v;
  }
  double positive(const YAML::Node& n, const std::string& field) const {
    const double v = number(n, field);
    if (!(v > 0.0)) fail(field, num(v) + " is not positive");
    return v;
  }

  void load_grid(const YAML::Node& g, Scenario& s) {
    mapping(g, "grid");
    keys(g, "grid", {"size", "corner_cutting"});
    const YAML::Node size = sequence(required(g, "grid", "size"), "grid.size");
    if (size.size() != 2 && size.size() != 3) {
      fail("grid.size", "expected [width, height] (2D) or [width, height, depth] (3D), got " +
                            std::to_string(size.size()) + " entries");
    }
    dim_ = static_cast<int>(size.size());
    Coord v[3] = {1, 1, 1};
    static const char* const kAxis[3] = {"width", "height", "depth"};
    for (int i = 0; i < dim_; ++i) {
      const std::string f = "grid.size[" + std::to_string(i) + "]";
      v[i] = integer(size[static_cast<std::size_t>(i)], f);
      if (v[i] < 1)
        fail(f, std::string(kAxis[i]) + " " + std::to_string(v[i]) + " is not positive");
      if (v[i] > 0x7FFFFFF0) fail(f, std::to_string(v[i]) + " is too large");
    }
    dims_ = Dims{static_cast<std::int32_t>(v[0]), static_cast<std::int32_t>(v[1]),
                 static_cast<std::int32_t>(v[2])};
    const bool valid = dim_ == 2 ? Grid<2>::valid_dims(dims_) : Grid<3>::valid_dims(dims_);
    if (!valid) {
      fail("grid.size",
           format_dims(dims_, dim_) + " has too many cells for the core's 32-bit indices");
    }
    s.dim = dim_;
    s.dims = dims_;
    if (present(g["corner_cutting"]))
      s.corner_cutting = boolean(g["corner_cutting"], "grid.corner_cutting");
  }

  // `geo: {origin: [lat, lon], cell_size, depth_step, z0_depth}` (geo.h).
  void load_geo(const YAML::Node& n, Scenario& s) {
    const std::string f = "geo";
    mapping(n, f);
    keys(n, f, {"origin", "cell_size", "depth_step", "z0_depth"});
    GeoRef& g = s.geo;
    const YAML::Node o = sequence(required(n, f, "origin"), f + ".origin");
    if (o.size() != 2) {
      fail(f + ".origin", "expected [latitude, longitude] in degrees, got " +
                              std::to_string(o.size()) + " entries");
    }
    g.lat0 = number(o[0], f + ".origin[0]");
    g.lon0 = number(o[1], f + ".origin[1]");
    if (std::fabs(g.lat0) > 90.0)
      fail(f + ".origin[0]", "latitude " + num(g.lat0) + " is outside [-90, 90] degrees");
    if (std::fabs(g.lon0) > 180.0)
      fail(f + ".origin[1]", "longitude " + num(g.lon0) + " is outside [-180, 180] degrees");
    g.cell_size = positive(required(n, f, "cell_size"), f + ".cell_size");
    if (dim_ == 3) {
      g.depth_step = positive(required(n, f, "depth_step"), f + ".depth_step");
    } else if (present(n["depth_step"])) {
      g.depth_step = positive(n["depth_step"], f + ".depth_step");
    }
    if (present(n["z0_depth"])) g.z0_depth = non_negative(n["z0_depth"], f + ".z0_depth");
    // The farthest cell centre from the origin (cell (0, 0)) is a corner.
    const double reach = std::hypot((dims_.width - 1) * g.cell_size,  //
                                    (dims_.height - 1) * g.cell_size);
    if (reach > kMaxGeoExtent) {
      fail(f + ".cell_size", "the grid reaches " + num(std::round(reach / 100.0) / 10.0) +
                                 " km from the origin, beyond the " +
                                 std::to_string(static_cast<long>(kMaxGeoExtent / 1000.0)) +
                                 " km the tangent plane is used for (smaller cells or grid)");
    }
    s.has_geo = true;
    geo_ = &s.geo;
  }

  CellIn cell(const YAML::Node& n, const std::string& field) const {
    const char* want =
        dim_ == 2 ? "[x, y] (2 integers for a 2D grid)" : "[x, y, z] (3 integers for a 3D grid)";
    if (!n.IsSequence())
      fail(field, std::string("expected a cell ") + want + ", got " + describe(n));
    if (n.size() != static_cast<std::size_t>(dim_)) {
      fail(field, std::string("expected a cell ") + want + ", got " + std::to_string(n.size()) +
                      " entries");
    }
    CellIn c;
    for (int i = 0; i < dim_; ++i) {
      c.v[i] = integer(n[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]");
    }
    return c;
  }

  std::string text(const CellIn& c) const {
    std::string t = "[" + std::to_string(c.v[0]) + ", " + std::to_string(c.v[1]);
    if (dim_ == 3) t += ", " + std::to_string(c.v[2]);
    return t + "]";
  }

  bool inside(const CellIn& c) const {
    const Coord lim[3] = {dims_.width, dims_.height, dims_.depth};
    for (int i = 0; i < 3; ++i) {
      if (c.v[i] < 0 || c.v[i] >= lim[i]) return false;
    }
    return true;
  }

  void in_grid(const CellIn& c, const std::string& field) const {
    if (!inside(c)) fail(field, text(c) + " is outside the grid " + format_dims(dims_, dim_));
  }

  static Cell to_cell(const CellIn& c) {
    return Cell{static_cast<std::int32_t>(c.v[0]), static_cast<std::int32_t>(c.v[1]),
                static_cast<std::int32_t>(c.v[2])};
  }

  Box box(const YAML::Node& n, const std::string& field) const {
    const char* want = dim_ == 2 ? "[[min x, min y], [max x, max y]]"
                                 : "[[min x, min y, min z], [max x, max y, max z]]";
    if (!n.IsSequence() || n.size() != 2) {
      fail(field, std::string("expected a box ") + want + ", got " +
                      (n.IsSequence() ? std::to_string(n.size()) + " entries" : describe(n)));
    }
    const CellIn lo = cell(n[0], field + "[0]");
    const CellIn hi = cell(n[1], field + "[1]");
    static const char* const kAxis[3] = {"x", "y", "z"};
    for (int i = 0; i < dim_; ++i) {
      if (lo.v[i] > hi.v[i]) {
        fail(field, std::string("min ") + kAxis[i] + " " + std::to_string(lo.v[i]) + " > max " +
                        kAxis[i] + " " + std::to_string(hi.v[i]));
      }
    }
    const std::string t = "[" + text(lo) + ", " + text(hi) + "]";
    const bool lo_in = inside(lo);
    const bool hi_in = inside(hi);
    if (!lo_in || !hi_in) {
      const Coord lim[3] = {dims_.width, dims_.height, dims_.depth};
      bool overlaps = true;
      for (int i = 0; i < 3; ++i) overlaps = overlaps && hi.v[i] >= 0 && lo.v[i] < lim[i];
      fail(field, t + (overlaps ? " is partly outside the grid " : " is outside the grid ") +
                      format_dims(dims_, dim_));
    }
    return Box{to_cell(lo), to_cell(hi), field};
  }

  // One obstacle entry: {box: ...}, {cell: ...} or (static only) {movingai: ...}
  // or {rosmap: ...} or {bathymetry: ...}.
  void obstacle(const YAML::Node& n, const std::string& field, bool allow_map,
                std::vector<Box>& out) {
    mapping(n, field);
    if (allow_map) {
      keys(n, field, {"box", "cell", "movingai", "rosmap", "bathymetry"});
    } else {
      keys(n, field, {"box", "cell"});
    }
    if (n.size() != 1) {
      fail(field, allow_map ? "give exactly one of box, cell, movingai, rosmap, bathymetry"
                            : "give exactly one of box, cell");
    }
    if (n["box"]) {
      out.push_back(box(n["box"], field + ".box"));
    } else if (n["cell"]) {
      const std::string f = field + ".cell";
      const CellIn c = cell(n["cell"], f);
      in_grid(c, f);
      out.push_back(Box{to_cell(c), to_cell(c), f});
    } else if (n["movingai"]) {
      movingai(n["movingai"], field + ".movingai", out);
    } else if (n["rosmap"]) {
      rosmap(n["rosmap"], field + ".rosmap", out);
    } else {
      bathymetry(n["bathymetry"], field + ".bathymetry", out);
    }
  }

  // A bathymetry obstacle file (bathy_file.h, from `auvplan bathy import`):
  // dims equal to the grid, its frame equal to geo: when both are given.
  // Each row's runs of columns blocked from the same layer become one box.
  void bathymetry(const YAML::Node& n, const std::string& field, std::vector<Box>& out) {
    const std::string rel = string(n, field);
    std::filesystem::path p(rel);
    if (p.is_relative()) p = std::filesystem::path(file_).parent_path() / p;
    if (std::filesystem::is_directory(p)) fail(field, rel + ": is a directory");
    if (seabed_ != nullptr) fail(field, "a second bathymetry file (give one)");
    BathyGrid g;
    std::string error;
    if (!read_bathy_file(p.string(), g, error)) fail(field, rel + ": " + error);
    const std::int32_t depth = dim_ == 3 ? dims_.depth : 1;
    if (g.dims.width != dims_.width || g.dims.height != dims_.height || g.dims.depth != depth) {
      fail(field, rel + ": dims " + std::to_string(g.dims.width) + " x " +
                      std::to_string(g.dims.height) + " x " + std::to_string(g.dims.depth) +
                      " but grid.size is " + format_dims(dims_, dim_) +
                      (dim_ == 2 ? " (depth 1 for 2D)" : ""));
    }
    if (g.has_frame && geo_ != nullptr &&
        (std::fabs(g.lat0 - geo_->lat0) > 1e-9 || std::fabs(g.lon0 - geo_->lon0) > 1e-9 ||
         std::fabs(g.cell_size - geo_->cell_size) > 1e-9 * geo_->cell_size)) {
      fail(field, rel + ": frame " + num(g.lat0) + ", " + num(g.lon0) + ", " + num(g.cell_size) +
                      " m differs from geo: (origin, cell_size): imported for another grid");
    }
    for (std::int32_t y = 0; y < g.dims.height; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * static_cast<std::size_t>(g.dims.width);
      std::int32_t x = 0;
      while (x < g.dims.width) {
        const std::int32_t from = g.from[row + static_cast<std::size_t>(x)];
        std::int32_t x1 = x;
        while (x1 + 1 < g.dims.width && g.from[row + static_cast<std::size_t>(x1) + 1] == from)
          ++x1;
        if (from < depth) out.push_back(Box{Cell{x, y, from}, Cell{x1, y, depth - 1}, field});
        x = x1 + 1;
      }
    }
    seabed_ = std::make_shared<const std::vector<float>>(std::move(g.seabed));
  }

  // The ROS map_server format: a YAML file (image, resolution, origin,
  // occupied_thresh, free_thresh, negate, mode) and its PGM image. A pixel's
  // occupancy is p = (maxval - v) / maxval (v / maxval with negate: 1); p >
  // occupied_thresh is an obstacle, p < free_thresh free, else unknown
  // (an obstacle unless `unknown: free`). Image row 0 is the top: y = H - 1.
  void rosmap(const YAML::Node& n, const std::string& field, std::vector<Box>& out) const {
    if (dim_ != 2) fail(field, "ROS maps are 2D but the grid is 3D");
    std::string rel;
    bool unknown_blocked = true;
    if (n.IsMap()) {
      keys(n, field, {"file", "unknown"});
      rel = string(required(n, field, "file"), field + ".file");
      if (present(n["unknown"])) {
        const std::string u = string(n["unknown"], field + ".unknown");
        if (u != "obstacle" && u != "free")
          fail(field + ".unknown", "unknown policy \"" + u + "\" (expected obstacle or free)");
        unknown_blocked = u == "obstacle";
      }
    } else {
      rel = string(n, field);
    }
    std::filesystem::path p(rel);
    if (p.is_relative()) p = std::filesystem::path(file_).parent_path() / p;
    auto bad = [&](const std::string& key, const std::string& why) {
      fail(field, rel + ": " + key + ": " + why);
    };
    if (std::filesystem::is_directory(p)) bad("(file)", "is a directory");
    YAML::Node m;
    try {
      m = YAML::LoadFile(p.string());
    } catch (const YAML::BadFile&) {
      bad("(file)", std::string("cannot open (") + std::strerror(errno) + ")");
    } catch (const YAML::Exception& e) {
      bad("line " + std::to_string(e.mark.line + 1), "YAML syntax error: " + e.msg);
    }
    if (!m.IsMap()) bad("(top level)", "expected a mapping (image, resolution, origin, ...)");
    static const char* const kKeys[] = {"image",       "resolution", "origin", "occupied_thresh",
                                        "free_thresh", "negate",     "mode"};
    for (const auto& kv : m) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "";
      bool ok = false;
      for (const char* name : kKeys) ok = ok || k == name;
      if (!ok)
        bad(k.empty() ? "(top level)" : k,
            "unknown key (expected image, resolution, origin, "
            "occupied_thresh, free_thresh, negate, mode)");
    }
    auto num_key = [&](const char* key, double lo, double hi) {
      if (!present(m[key])) bad(key, "missing (required)");
      double v = 0.0;
      const YAML::Node k = m[key];
      if (!k.IsScalar() || k.Tag() == "!" || !YAML::convert<double>::decode(k, v) ||
          !std::isfinite(v))
        bad(key, "expected a number, got " + describe(k));
      if (v < lo || v > hi) bad(key, num(v) + " is outside [" + num(lo) + ", " + num(hi) + "]");
      return v;
    };
    if (!present(m["image"]) || !m["image"].IsScalar()) bad("image", "missing (required)");
    const double resolution = num_key("resolution", 0.0, 1e9);
    if (!(resolution > 0.0)) bad("resolution", "0 is not positive");
    const double occupied = num_key("occupied_thresh", 0.0, 1.0);
    const double free_t = num_key("free_thresh", 0.0, 1.0);
    if (free_t > occupied) bad("free_thresh", num(free_t) + " > occupied_thresh " + num(occupied));
    bool negate = false;
    if (present(m["negate"])) {
      const YAML::Node k = m["negate"];
      long long i = 0;
      if (YAML::convert<long long>::decode(k, i) && (i == 0 || i == 1)) {
        negate = i == 1;
      } else if (!YAML::convert<bool>::decode(k, negate)) {
        bad("negate", "expected 0 or 1, got " + describe(k));
      }
    }
    if (present(m["mode"])) {
      const std::string mode = m["mode"].IsScalar() ? m["mode"].Scalar() : "";
      if (mode != "trinary" && mode != "scale")
        bad("mode", "\"" + mode + "\" is not supported (trinary or scale: thresholds decide)");
    }
    if (present(m["origin"])) {
      const YAML::Node o = m["origin"];
      if (!o.IsSequence() || o.size() != 3) bad("origin", "expected [x, y, yaw]");
    }
    if (geo_ != nullptr && std::fabs(resolution - geo_->cell_size) > 1e-9 * geo_->cell_size) {
      bad("resolution", num(resolution) + " m differs from geo.cell_size " + num(geo_->cell_size) +
                            " m: the map's pixels must be the grid's cells");
    }
    std::filesystem::path img(m["image"].Scalar());
    if (img.is_relative()) img = p.parent_path() / img;
    std::vector<std::uint16_t> pix;
    long long w = 0;
    long long h = 0;
    long long maxval = 0;
    const std::string why = read_pgm(img, pix, w, h, maxval);
    if (!why.empty()) bad("image", m["image"].Scalar() + ": " + why);
    if (w != dims_.width || h != dims_.height) {
      bad("image", m["image"].Scalar() + " is " + std::to_string(w) + " x " + std::to_string(h) +
                       " pixels but grid.size is " + format_dims(dims_, dim_));
    }
    for (long long r = 0; r < h; ++r) {
      const auto y = static_cast<std::int32_t>(h - 1 - r);
      std::int32_t run = -1;
      for (std::int32_t x = 0; x <= static_cast<std::int32_t>(w); ++x) {
        bool blocked = false;
        if (x < w) {
          const double v = static_cast<double>(pix[static_cast<std::size_t>(r * w + x)]) /
                           static_cast<double>(maxval);
          const double occ = negate ? v : 1.0 - v;
          blocked = occ > occupied || (occ >= free_t && unknown_blocked);
        }
        if (blocked && run < 0) run = x;
        if (!blocked && run >= 0) {
          out.push_back(Box{Cell{run, y, 0}, Cell{x - 1, y, 0}, field});
          run = -1;
        }
      }
    }
  }

  // Netpbm PGM, P5 (binary, 1 or 2 bytes big-endian per sample) or P2
  // (ASCII); "" or why not. O(file size).
  static std::string read_pgm(const std::filesystem::path& p, std::vector<std::uint16_t>& pix,
                              long long& w, long long& h, long long& maxval) {
    if (std::filesystem::is_directory(p)) return "is a directory";
    std::ifstream in(p, std::ios::binary);
    if (!in) return std::string("cannot open (") + std::strerror(errno) + ")";
    std::ostringstream all;
    all << in.rdbuf();
    const std::string t = all.str();
    std::size_t i = 0;
    auto skip = [&] {
      while (i < t.size()) {
        if (t[i] == '#') {
          while (i < t.size() && t[i] != '\n') ++i;
        } else if (std::isspace(static_cast<unsigned char>(t[i])) != 0) {
          ++i;
        } else {
          break;
        }
      }
    };
    auto integer = [&](long long& v) {
      skip();
      const std::size_t s0 = i;
      v = 0;
      while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i])) != 0 && i - s0 < 9) {
        v = v * 10 + (t[i] - '0');
        ++i;
      }
      return i > s0 && (i >= t.size() || std::isdigit(static_cast<unsigned char>(t[i])) == 0);
    };
    if (t.size() < 2 || t[0] != 'P' || (t[1] != '5' && t[1] != '2'))
      return "not a PGM image (magic P5 or P2)";
    const bool binary = t[1] == '5';
    i = 2;
    if (!integer(w) || !integer(h) || !integer(maxval)) return "bad PGM header";
    if (w < 1 || h < 1 || w > 0x7FFFFFF0 / h) return "bad PGM size";
    if (maxval < 1 || maxval > 65535)
      return "maxval " + std::to_string(maxval) + " outside 1..65535";
    const auto count = static_cast<std::size_t>(w * h);
    pix.assign(count, 0);
    if (binary) {
      ++i;  // the single whitespace byte after maxval
      const std::size_t bytes = maxval > 255 ? 2 : 1;
      if (t.size() < i + count * bytes)
        return "truncated: " + std::to_string(count) + " pixels need " +
               std::to_string(count * bytes) + " bytes, " +
               std::to_string(t.size() - std::min(i, t.size())) + " present";
      for (std::size_t k = 0; k < count; ++k) {
        const auto b0 = static_cast<unsigned char>(t[i + k * bytes]);
        pix[k] = bytes == 1 ? static_cast<std::uint16_t>(b0)
                            : static_cast<std::uint16_t>(
                                  (b0 << 8U) | static_cast<unsigned char>(t[i + k * bytes + 1]));
      }
    } else {
      for (std::size_t k = 0; k < count; ++k) {
        long long v = 0;
        if (!integer(v)) return "pixel " + std::to_string(k) + ": not a number";
        pix[k] = static_cast<std::uint16_t>(std::min(v, 65535LL));
      }
    }
    for (const std::uint16_t v : pix) {
      if (v > maxval) return "a pixel exceeds maxval " + std::to_string(maxval);
    }
    return "";
  }

  // The Moving AI benchmark map format: "type octile", "height H",
  // "width W", "map", then H rows of W characters; row r is y = r.
  void movingai(const YAML::Node& n, const std::string& field, std::vector<Box>& out) const {
    const std::string rel = string(n, field);
    if (dim_ != 2) fail(field, "Moving AI maps are 2D but the grid is 3D");
    std::filesystem::path p(rel);
    if (p.is_relative()) p = std::filesystem::path(file_).parent_path() / p;
    std::ifstream in(p);
    if (!in || std::filesystem::is_directory(p)) {
      fail(field, rel + ": cannot open (" + std::strerror(errno) + ")");
    }
    if (!std::filesystem::is_regular_file(p)) fail(field, rel + ": not a regular file");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines.push_back(line);
    }
    auto bad = [&](std::size_t line, const std::string& why) {
      fail(field, rel + ": line " + std::to_string(line + 1) + ": " + why);
    };
    auto header = [&](std::size_t i, const std::string& key) -> std::string {
      if (i >= lines.size()) bad(i, "missing '" + key + "' header line");
      std::istringstream ls(lines[i]);
      std::string k;
      std::string v;
      std::string extra;
      ls >> k >> v;
      if (k != key || (key != "map" && v.empty()) || (ls >> extra) ||
          (key == "map" && !v.empty())) {
        bad(i, "expected '" + key + (key == "map" ? "" : " VALUE") + "', got '" + lines[i] + "'");
      }
      return v;
    };
    (void)header(0, "type");
    long long h = 0;
    long long w = 0;
    for (std::size_t i = 1; i <= 2; ++i) {
      std::istringstream ls(i < lines.size() ? lines[i] : "");
      std::string k;
      ls >> k;
      const std::string v = header(i, k == "width" ? "width" : "height");
      long long value = 0;
      std::size_t used = 0;
      try {
        value = std::stoll(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || value < 1) bad(i, "'" + v + "' is not a positive integer");
      (k == "width" ? w : h) = value;
    }
    if (w == 0 || h == 0) bad(2, "expected one 'height H' and one 'width W' line");
    (void)header(3, "map");
    if (w != dims_.width || h != dims_.height) {
      fail(field, rel + ": the map is " + std::to_string(w) + " x " + std::to_string(h) +
                      " but grid.size is " + format_dims(dims_, dim_));
    }
    for (std::size_t r = 0; r < static_cast<std::size_t>(h); ++r) {
      const std::size_t li = 4 + r;
      if (li >= lines.size())
        bad(li, "missing map row " + std::to_string(r) + " of " + std::to_string(h));
      const std::string& row = lines[li];
      if (row.size() != static_cast<std::size_t>(w)) {
        bad(li,
            "row has " + std::to_string(row.size()) + " characters, expected " + std::to_string(w));
      }
      std::int32_t run = -1;
      for (std::int32_t x = 0; x <= static_cast<std::int32_t>(w); ++x) {
        bool blocked = false;
        if (x < w) {
          const char ch = row[static_cast<std::size_t>(x)];
          if (ch == '.' || ch == 'G') {
            blocked = false;
          } else if (ch == '@' || ch == 'O' || ch == 'T' || ch == 'S' || ch == 'W') {
            blocked = true;
          } else {
            bad(li, "column " + std::to_string(x + 1) + ": unknown terrain '" + std::string(1, ch) +
                        "'");
          }
        }
        if (blocked && run < 0) run = x;
        if (!blocked && run >= 0) {
          const auto y = static_cast<std::int32_t>(r);
          out.push_back(Box{Cell{run, y, 0}, Cell{x - 1, y, 0}, field});
          run = -1;
        }
      }
    }
    for (std::size_t li = 4 + static_cast<std::size_t>(h); li < lines.size(); ++li) {
      if (lines[li].find_first_not_of(" \t") != std::string::npos)
        bad(li, "more than " + std::to_string(h) + " map rows");
    }
  }

  void load_cost(const YAML::Node& c, Scenario& s) {
    mapping(c, "cost");
    keys(c, "cost", {"obstacle", "turn", "current"});
    CostParams& p = s.params;
    if (present(c["obstacle"])) {
      const YAML::Node o = mapping(c["obstacle"], "cost.obstacle");
      keys(o, "cost.obstacle", {"c", "r_min", "r_max", "distance"});
      if (present(o["c"])) p.c = non_negative(o["c"], "cost.obstacle.c");
      if (present(o["r_min"])) p.r_min = non_negative(o["r_min"], "cost.obstacle.r_min");
      if (present(o["r_max"])) p.r_max = non_negative(o["r_max"], "cost.obstacle.r_max");
      if (p.r_max > DistanceField<2>::kMaxRadius) {
        fail("cost.obstacle.r_max",
             num(p.r_max) + " exceeds " + num(DistanceField<2>::kMaxRadius) +
                 " cells, the largest radius the core's distance field stores (it keeps d^2 <= "
                 "225 in one byte per cell)");
      }
      if (p.r_min > p.r_max) {
        fail("cost.obstacle.r_min", "r_min " + num(p.r_min) + " > r_max " + num(p.r_max));
      }
      if (present(o["distance"])) {
        const std::string m = string(o["distance"], "cost.obstacle.distance");
        if (m == "centre") {
          p.distance = DistanceMetric::kCentre;
        } else if (m == "boundary") {
          p.distance = DistanceMetric::kBoundary;
        } else {
          fail("cost.obstacle.distance",
               "unknown distance \"" + m + "\" (expected centre or boundary)");
        }
      }
    }
    if (present(c["turn"])) {
      const YAML::Node t = mapping(c["turn"], "cost.turn");
      keys(t, "cost.turn", {"k", "mode"});
      if (present(t["k"])) p.k = non_negative(t["k"], "cost.turn.k");
      if (present(t["mode"])) {
        const std::string m = string(t["mode"], "cost.turn.mode");
        if (m == "lattice") {
          p.turn_mode = TurnMode::kLattice;
        } else if (m == "greedy") {
          p.turn_mode = TurnMode::kGreedy;
        } else {
          fail("cost.turn.mode", "unknown mode \"" + m + "\" (expected lattice or greedy)");
        }
      }
    }
    if (present(c["current"])) {
      const YAML::Node k = mapping(c["current"], "cost.current");
      keys(k, "cost.current", {"a", "model", "weights"});
      if (present(k["a"])) p.a = non_negative(k["a"], "cost.current.a");
      if (present(k["model"])) {
        const std::string m = string(k["model"], "cost.current.model");
        if (m == "paper") {
          p.model = CurrentModel::kPaper;
        } else if (m == "energy") {
          p.model = CurrentModel::kEnergy;
        } else if (m == "none") {
          p.model = CurrentModel::kNone;
        } else {
          fail("cost.current.model",
               "unknown model \"" + m + "\" (expected paper, energy or none)");
        }
      }
      if (present(k["weights"])) {
        const YAML::Node w = sequence(k["weights"], "cost.current.weights");
        if (w.size() != 7) {
          fail("cost.current.weights",
               "expected 7 numbers (one per angle class), got " + std::to_string(w.size()));
        }
        for (std::size_t i = 0; i < 7; ++i) {
          p.weights[i] = non_negative(w[i], "cost.current.weights[" + std::to_string(i) + "]");
        }
      }
    }
  }

  double member(const YAML::Node& m, const std::string& field, const char* key) const {
    return number(required(m, field, key), field + "." + key);
  }

  void load_current(const YAML::Node& c, Scenario& s) {
    mapping(c, "current");
    keys(c, "current", {"uniform", "vortex", "double_gyre", "jet", "file"});
    if (c.size() != 1)
      fail("current", "give exactly one of uniform, vortex, double_gyre, jet, file");
    CurrentSpec& k = s.current;
    if (c["uniform"]) {
      const YAML::Node u = sequence(c["uniform"], "current.uniform");
      if (u.size() != static_cast<std::size_t>(dim_)) {
        fail("current.uniform", std::string("expected ") + (dim_ == 2 ? "[u, v]" : "[u, v, w]") +
                                    " for a " + std::to_string(dim_) + "D grid, got " +
                                    std::to_string(u.size()) + " entries");
      }
      k.kind = CurrentSpec::Kind::kUniform;
      for (int i = 0; i < dim_; ++i) {
        k.uniform[i] =
            number(u[static_cast<std::size_t>(i)], "current.uniform[" + std::to_string(i) + "]");
      }
    } else if (c["vortex"]) {
      const std::string f = "current.vortex";
      const YAML::Node v = mapping(c["vortex"], f);
      keys(v, f, {"centre", "radius", "peak"});
      const YAML::Node ctr = sequence(required(v, f, "centre"), f + ".centre");
      if (ctr.size() != 2)
        fail(f + ".centre",
             "expected [x, y] (the vertical axis), got " + std::to_string(ctr.size()) + " entries");
      k.kind = CurrentSpec::Kind::kVortex;
      k.centre = Vec3(number(ctr[0], f + ".centre[0]"), number(ctr[1], f + ".centre[1]"), 0.0);
      k.radius = positive(required(v, f, "radius"), f + ".radius");
      k.peak = member(v, f, "peak");
    } else if (c["double_gyre"]) {
      const std::string f = "current.double_gyre";
      const YAML::Node g = mapping(c["double_gyre"], f);
      keys(g, f, {"amplitude", "length"});
      k.kind = CurrentSpec::Kind::kDoubleGyre;
      k.amplitude = member(g, f, "amplitude");
      k.length = positive(required(g, f, "length"), f + ".length");
    } else if (c["jet"]) {
      const std::string f = "current.jet";
      const YAML::Node j = mapping(c["jet"], f);
      keys(j, f, {"y0", "width", "peak"});
      k.kind = CurrentSpec::Kind::kJet;
      k.y0 = member(j, f, "y0");
      k.width = positive(required(j, f, "width"), f + ".width");
      k.peak = member(j, f, "peak");
    } else {
      load_current_file(c["file"], k);
    }
    s.params.per_cell_current = k.per_cell();
    if (!k.per_cell()) s.params.uniform_current = k.uniform;
  }

  // `current: {file: F}`: F relative to the scenario, dims equal to the grid.
  void load_current_file(const YAML::Node& n, CurrentSpec& k) const {
    const std::string rel = string(n, "current.file");
    std::filesystem::path p(rel);
    if (p.is_relative()) p = std::filesystem::path(file_).parent_path() / p;
    CurrentGrid g;
    std::string error;
    if (std::filesystem::is_directory(p)) fail("current.file", rel + ": is a directory");
    if (!read_current_file(p.string(), g, error)) fail("current.file", rel + ": " + error);
    const Dims want{dims_.width, dims_.height, dim_ == 2 ? 1 : dims_.depth};
    if (g.dims.width != want.width || g.dims.height != want.height || g.dims.depth != want.depth) {
      fail("current.file", rel + ": the field is " + std::to_string(g.dims.width) + " x " +
                               std::to_string(g.dims.height) + " x " +
                               std::to_string(g.dims.depth) + " but grid.size is " +
                               format_dims(dims_, dim_));
    }
    k.kind = CurrentSpec::Kind::kFile;
    k.sample_dims = g.dims;
    k.samples = std::make_shared<const std::vector<Vec3>>(std::move(g.values));
  }

  // The vehicle must be able to make headway somewhere, and a sampled field
  // must fit the core's quantised per-cell store.
  void check_current(const Scenario& s) const {
    const CurrentSpec& k = s.current;
    const double v = s.params.speed;
    const char* field = k.kind == CurrentSpec::Kind::kUniform      ? "current.uniform"
                        : k.kind == CurrentSpec::Kind::kVortex     ? "current.vortex"
                        : k.kind == CurrentSpec::Kind::kDoubleGyre ? "current.double_gyre"
                        : k.kind == CurrentSpec::Kind::kFile       ? "current.file"
                                                                   : "current.jet";
    if (!k.per_cell()) {
      const double w = k.uniform.norm();
      if (w >= v) {
        fail(field, "|w| = " + num(w) + " >= vehicle.speed " + num(v) +
                        " everywhere: the vehicle cannot hold station or head upstream anywhere");
      }
      return;
    }
    bool slower_somewhere = false;
    for (std::int32_t z = 0; z < dims_.depth; ++z) {
      for (std::int32_t y = 0; y < dims_.height; ++y) {
        for (std::int32_t x = 0; x < dims_.width; ++x) {
          const Cell c{x, y, z};
          const Vec3 w = k.at(c);
          for (int i = 0; i < 3; ++i) {
            if (!std::isfinite(w[i]) || std::fabs(w[i]) > CurrentField<2>::kMaxComponent) {
              fail(field, "the field reaches " + num(w[i]) + " m/s at " + format_cell(c, dim_) +
                              ", beyond the per-cell store's +-" +
                              num(CurrentField<2>::kMaxComponent) + " m/s");
            }
          }
          if (w.norm() < v) slower_somewhere = true;
        }
      }
    }
    if (!slower_somewhere) {
      fail(field, "|w| >= vehicle.speed " + num(v) +
                      " at every cell: the vehicle cannot hold station or head upstream anywhere");
    }
  }

  void load_events(const YAML::Node& list_node, Scenario& s) {
    const YAML::Node list = sequence(list_node, "events");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string f = "events[" + std::to_string(i) + "]";
      const YAML::Node e = mapping(list[i], f);
      keys(e, f, {"after_moves", "add", "clear"});
      Event ev;
      ev.field = f;
      ev.after_moves = integer(required(e, f, "after_moves"), f + ".after_moves");
      if (ev.after_moves < 0)
        fail(f + ".after_moves", std::to_string(ev.after_moves) + " is negative");
      for (const char* which : {"add", "clear"}) {
        if (!present(e[which])) continue;
        const std::string lf = f + "." + which;
        const YAML::Node items = sequence(e[which], lf);
        const bool add = std::string(which) == "add";
        for (std::size_t j = 0; j < items.size(); ++j) {
          const std::string itf = lf + "[" + std::to_string(j) + "]";
          if (add && items[j].IsMap() && items[j]["on_path"]) {
            keys(items[j], itf, {"box", "cell", "on_path"});
            if (items[j].size() != 1) fail(itf, "give exactly one of box, cell, on_path");
            ev.add_on_path.push_back(on_path(items[j]["on_path"], itf + ".on_path", ev));
            continue;
          }
          obstacle(items[j], itf, false, add ? ev.add : ev.clear);
        }
      }
      s.events.push_back(std::move(ev));
    }
  }

  OnPath on_path(const YAML::Node& n, const std::string& f, const Event& ev) const {
    mapping(n, f);
    keys(n, f, {"ahead", "size"});
    OnPath o;
    o.field = f;
    o.ahead = integer(required(n, f, "ahead"), f + ".ahead");
    if (o.ahead < 1) fail(f + ".ahead", std::to_string(o.ahead) + " is not positive");
    if (ev.after_moves == 0) {
      fail(f, "needs a path to place the box on: after_moves must be at least 1");
    }
    const YAML::Node size = sequence(required(n, f, "size"), f + ".size");
    if (size.size() != static_cast<std::size_t>(dim_)) {
      fail(f + ".size", std::string("expected ") + (dim_ == 2 ? "[sx, sy]" : "[sx, sy, sz]") +
                            " for a " + std::to_string(dim_) + "D grid, got " +
                            std::to_string(size.size()) + " entries");
    }
    const Coord lim[3] = {dims_.width, dims_.height, dims_.depth};
    std::int32_t v[3] = {1, 1, 1};
    for (int i = 0; i < dim_; ++i) {
      const std::string sf = f + ".size[" + std::to_string(i) + "]";
      const Coord c = integer(size[static_cast<std::size_t>(i)], sf);
      if (c < 1) fail(sf, std::to_string(c) + " is not positive");
      if (c > lim[i])
        fail(sf, std::to_string(c) + " is larger than the grid " + format_dims(dims_, dim_));
      v[i] = static_cast<std::int32_t>(c);
    }
    o.size = Cell{v[0], v[1], v[2]};
    return o;
  }

  void load_sensor(const YAML::Node& n, Scenario& s) const {
    const std::string f = "sensor";
    mapping(n, f);
    keys(n, f, {"range", "fov", "prior"});
    SensorSpec& k = s.sensor;
    k.enabled = true;
    k.range = positive(required(n, f, "range"), f + ".range");
    if (k.range > kMaxSensorRange) {
      fail(f + ".range", num(k.range) + " exceeds the simulated sensor's limit of " +
                             num(kMaxSensorRange) + " cells");
    }
    if (present(n["fov"])) {
      k.fov = positive(n["fov"], f + ".fov");
      if (k.fov > 360.0) fail(f + ".fov", num(k.fov) + " degrees is more than all round (360)");
    }
    if (present(n["prior"])) {
      const std::string p = string(n["prior"], f + ".prior");
      if (p == "none") {
        k.prior_static = false;
      } else if (p == "static") {
        k.prior_static = true;
      } else {
        fail(f + ".prior", "unknown prior \"" + p + "\" (expected none or static)");
      }
    }
  }

  // Start and goal must be passable on the map the first plan sees (static
  // obstacles, then after_moves 0 events): not blocked, not within r_min
  // (d as cost.obstacle.distance measures it).
  void check_endpoint(const Scenario& s, const CellIn& p, const std::string& field) const {
    struct Change {
      const Box* box;
      bool blocked;
    };
    std::vector<Change> changes;
    const bool boundary = s.params.distance == DistanceMetric::kBoundary;
    // the reach of the r_min ball along an axis (boundary: |v_i| - 1/2 <= r_min)
    const auto r = static_cast<std::int32_t>(std::floor(s.params.r_min + (boundary ? 0.5 : 0.0)));
    const Cell c = to_cell(p);
    auto near = [&](const Box& b) {
      return b.hi.x >= c.x - r && b.lo.x <= c.x + r && b.hi.y >= c.y - r && b.lo.y <= c.y + r &&
             (s.dim == 2 || (b.hi.z >= c.z - r && b.lo.z <= c.z + r));
    };
    for (const Box& b : s.obstacles) {
      if (near(b)) changes.push_back({&b, true});
    }
    for (const Event& e : s.events) {
      if (e.after_moves != 0) continue;
      for (const Box& b : e.add) {
        if (near(b)) changes.push_back({&b, true});
      }
      for (const Box& b : e.clear) {
        if (near(b)) changes.push_back({&b, false});
      }
    }
    // Nearest blocked cell within the r_min ball (exhaustive: r_min <= 15).
    const std::int32_t rz = s.dim == 2 ? 0 : r;
    double best = kInfinity;
    const Box* culprit = nullptr;
    for (std::int32_t dz = -rz; dz <= rz; ++dz) {
      for (std::int32_t dy = -r; dy <= r; ++dy) {
        for (std::int32_t dx = -r; dx <= r; ++dx) {
          const Cell q{c.x + dx, c.y + dy, c.z + dz};
          auto t = [boundary](std::int32_t v) {
            const double a = std::abs(v) - (boundary ? 0.5 : 0.0);
            return a > 0.0 ? a * a : 0.0;
          };
          const double d = std::sqrt(t(dx) + t(dy) + t(dz));
          if (d > s.params.r_min || d >= best) continue;
          const Box* last = nullptr;
          bool blocked = false;
          for (const Change& ch : changes) {
            const Box& b = *ch.box;
            if (q.x >= b.lo.x && q.x <= b.hi.x && q.y >= b.lo.y && q.y <= b.hi.y && q.z >= b.lo.z &&
                q.z <= b.hi.z) {
              blocked = ch.blocked;
              last = ch.box;
            }
          }
          if (blocked) {
            best = d;
            culprit = last;
          }
        }
      }
    }
    if (culprit == nullptr) return;
    if (best == 0.0) fail(field, text(p) + " is inside the obstacle " + culprit->field);
    fail(field, text(p) + " is within cost.obstacle.r_min " + num(s.params.r_min) + " of " +
                    culprit->field + " (d = " + num(best) + "): the cell is impassable");
  }

  std::string file_;
  const std::string* text_ = nullptr;                 // load_scenario_text: the file's contents
  const GeoRef* geo_ = nullptr;                       // set once geo: is loaded
  std::shared_ptr<const std::vector<float>> seabed_;  // from a bathymetry obstacle file
  int dim_ = 2;
  Dims dims_{};
  CellIn start_;
  CellIn goal_;
};

Scenario load(const std::string& path, const std::string* text) {
  try {
    return Loader(path, text).load();
  } catch (const ScenarioError&) {
    throw;
  } catch (const YAML::Exception& e) {
    // conversions we did not anticipate: still a clean input error
    throw ScenarioError(path, "line " + std::to_string(e.mark.line + 1), e.msg);
  }
}

}  // namespace

Scenario load_scenario(const std::string& path) { return load(path, nullptr); }

Scenario load_scenario_text(const std::string& text, const std::string& path) {
  return load(path, &text);
}

}  // namespace auvplan::cli
