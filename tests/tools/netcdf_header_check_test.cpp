// Unit tests of the NetCDF classic header check (tools/cli/netcdf_header_check.h):
//  - files made by ncgen from the importer's CDL fixtures, in CDF-1, CDF-2
//    and CDF-5, are accepted (also when given only their header), netCDF-4
//    is recognised as HDF5;
//  - every truncation of those files is refused with a field and a reason,
//    or, if accepted, libnetcdf opens it and reads every variable;
//  - a header built here field by field is accepted and then broken one
//    field at a time (counts, names, types, dimension ids, offsets,
//    numrecs, vsize, tags, magic), in all three versions.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "nc_fixtures.h"
#include "netcdf_header_check.h"

#ifdef AUVPLAN_TEST_HAVE_NETCDF
#include <netcdf.h>
#endif

namespace auvplan::cli::test {
namespace netcdf_header_check_test {  // this file's helpers: one unit with the folder's other tests
                                      // in unity builds
namespace {

namespace fs = std::filesystem;
using Bytes = std::string;

bool have_ncgen() { return std::system("command -v ncgen >/dev/null 2>&1") == 0; }

fs::path dir() {
  fs::path d = scratch_dir() / "nchk";
  fs::create_directories(d);
  return d;
}

NetcdfHeaderCheck check(const Bytes& b) {
  return check_netcdf_header(reinterpret_cast<const unsigned char*>(b.data()), b.size());
}

std::string describe(const NetcdfHeaderCheck& r) {
  return (r.ok ? "ok" : "refused") + std::string(": ") + r.field + ": " + r.reason;
}

// libnetcdf opens the file and reads every variable as doubles; "" or the error.
std::string open_and_read(const fs::path& p) {
#ifdef AUVPLAN_TEST_HAVE_NETCDF
  int id = -1;
  int st = nc_open(p.c_str(), NC_NOWRITE, &id);
  if (st != NC_NOERR) return std::string("nc_open: ") + nc_strerror(st);
  int nvars = 0;
  std::string error;
  st = nc_inq_nvars(id, &nvars);
  for (int v = 0; st == NC_NOERR && v < nvars; ++v) {
    int ndims = 0;
    nc_type type = 0;
    st = nc_inq_varndims(id, v, &ndims);
    if (st == NC_NOERR) st = nc_inq_vartype(id, v, &type);
    if (st != NC_NOERR || type == NC_CHAR) continue;
    std::vector<int> dims(static_cast<std::size_t>(ndims));
    st = nc_inq_vardimid(id, v, dims.data());
    std::size_t n = 1;
    for (const int d : dims) {
      std::size_t len = 0;
      if (st == NC_NOERR) st = nc_inq_dimlen(id, d, &len);
      n *= len;
    }
    std::vector<double> data(n + 1);
    if (st == NC_NOERR) st = nc_get_var_double(id, v, data.data());
  }
  if (st != NC_NOERR) error = std::string("reading: ") + nc_strerror(st);
  (void)nc_close(id);
  return error;
#else
  (void)p;
  return "";
#endif
}

struct Fixture {
  std::string name;
  std::string cdl;
};

std::vector<Fixture> fixtures() {
  return {
      {"a", cdl_a()},
      {"a_unlimited", cdl_a("uo", "time, depth, lat, lon", "time = UNLIMITED")},
      {"b", cdl_b()},
      // one record variable of a 2-byte type: records are not padded
      {"one_record_short",
       "netcdf r {\ndimensions: time = UNLIMITED ; x = 3 ;\nvariables:\n byte b(x) ;\n"
       " short r(time) ; r:units = \"m\" ;\ndata:\n b = 1, 2, 3 ;\n r = 5, 6, 7 ;\n}\n"},
  };
}

struct Kind {
  const char* ncgen;
  NetcdfFormat format;
};
const Kind kKinds[] = {{"classic", NetcdfFormat::kCdf1},
                       {"64-bit offset", NetcdfFormat::kCdf2},
                       {"cdf5", NetcdfFormat::kCdf5}};

fs::path ncgen(const std::string& name, const std::string& kind, const std::string& cdl) {
  const fs::path c = dir() / (name + ".cdl");
  fs::path n = dir() / (name + ".nc");
  write_text(c, cdl);
  const std::string cmd =
      "ncgen -k " + quote(kind) + " -o " + quote(n.string()) + " " + quote(c.string());
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return n;
}

TEST(NetcdfHeaderCheck, NcgenFixturesAllVersions) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  for (const Fixture& f : fixtures()) {
    for (const Kind& k : kKinds) {
      const std::string label = f.name + " (" + k.ncgen + ")";
      const fs::path p =
          ncgen(f.name + "_" + std::to_string(static_cast<int>(k.format)), k.ncgen, f.cdl);
      const Bytes b = read_text(p);
      ASSERT_GE(b.size(), 4U) << label;
      const NetcdfHeaderCheck r = check(b);
      ASSERT_TRUE(r.ok) << label << ": " << describe(r);
      EXPECT_EQ(r.format, k.format) << label;
      EXPECT_GT(r.header_size, 8U) << label;
      EXPECT_LT(r.header_size, b.size()) << label;
      // the header alone (plus the real file size) is enough
      const auto* data = reinterpret_cast<const unsigned char*>(b.data());
      const std::size_t hs = static_cast<std::size_t>(r.header_size);
      EXPECT_TRUE(check_netcdf_header(data, hs, b.size()).ok) << label;
      // one byte less: asks for more, says where
      const NetcdfHeaderCheck part = check_netcdf_header(data, hs - 1, b.size());
      EXPECT_FALSE(part.ok) << label;
      EXPECT_GT(part.need, hs - 1) << label;
      EXPECT_LE(part.need, b.size()) << label;
      EXPECT_FALSE(part.field.empty()) << label;
      // and from the file
      const NetcdfHeaderCheck fr = check_netcdf_file(p.string());
      EXPECT_TRUE(fr.ok) << label << ": " << describe(fr);
      EXPECT_EQ(open_and_read(p), "") << label;
    }
  }
  const fs::path nc4 = ncgen("a_nc4", "netCDF-4", cdl_a());
  const NetcdfHeaderCheck r = check_netcdf_file(nc4.string());
  EXPECT_TRUE(r.ok) << describe(r);
  EXPECT_EQ(r.format, NetcdfFormat::kHdf5);
}

// Every prefix of every fixture, as a whole file: refused with a field and
// a reason (and no request for more bytes, there are none), or accepted and
// then opened and read by libnetcdf. Accepted prefixes may only lack the
// padding after the last value.
TEST(NetcdfHeaderCheck, EveryTruncationRefusedOrReadable) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  int refused = 0;
  int accepted = 0;
  int files = 0;
  for (const Fixture& f : fixtures()) {
    for (const Kind& k : kKinds) {
      const std::string label = f.name + " (" + k.ncgen + ")";
      const Bytes full = read_text(
          ncgen("t_" + f.name + std::to_string(static_cast<int>(k.format)), k.ncgen, f.cdl));
      ++files;
      for (std::size_t len = 0; len < full.size(); ++len) {
        const Bytes b = full.substr(0, len);
        const NetcdfHeaderCheck r = check(b);
        if (!r.ok) {
          ++refused;
          EXPECT_EQ(r.need, 0U) << label << " at " << len;
          EXPECT_FALSE(r.field.empty()) << label << " at " << len;
          EXPECT_FALSE(r.reason.empty()) << label << " at " << len;
          continue;
        }
        ++accepted;
        EXPECT_GE(len + 3, full.size()) << label << " accepted at " << len << " of " << full.size();
        const fs::path p = dir() / "truncated.nc";
        write_text(p, b);
        EXPECT_EQ(open_and_read(p), "") << label << " at " << len;
      }
    }
  }
  EXPECT_LE(accepted, 3 * files);  // at most the last value's padding is missing
  std::cout << "truncations: " << refused << " refused, " << accepted << " accepted and read\n";
}

// ---------------------------------------------------------------------------
// A header built field by field, offsets of the fields recorded so that a
// test can break one of them.

struct Builder {
  int version = 1;
  Bytes b;
  std::map<std::string, std::size_t> at;  ///< field -> offset

  std::size_t w() const { return version == 5 ? 8 : 4; }
  void be(std::uint64_t v, std::size_t width) {
    for (std::size_t i = width; i-- > 0;) b.push_back(static_cast<char>((v >> (8 * i)) & 0xffU));
  }
  void word(const std::string& field, std::uint64_t v) {
    at[field] = b.size();
    be(v, w());
  }
  void u32(const std::string& field, std::uint64_t v) {
    at[field] = b.size();
    be(v, 4);
  }
  void name(const std::string& field, const std::string& s) {
    word(field, s.size());
    at[field + ".bytes"] = b.size();
    b += s;
    while (b.size() % 4 != 0) b.push_back('\0');
  }
};

struct Var {
  std::string name;
  std::vector<std::uint64_t> dimids;
  int type;
  bool record;
  std::uint64_t bytes;  // per record when record
};

// dims: time (record), lat = 2, lon = 3. Global attribute title = "t".
// Variables: lat(lat) float, lon(lon) float, u(time, lat, lon) short with
// units = "m/s", v(time, lat, lon) double. numrecs = 2.
Bytes build(int version, std::map<std::string, std::size_t>* fields = nullptr) {
  Builder h;
  h.version = version;
  h.b = std::string("CDF") + static_cast<char>(version);
  h.word("numrecs", 2);
  h.u32("dim_list", 10);
  h.word("dim_list.nelems", 3);
  const char* dn[] = {"time", "lat", "lon"};
  const std::uint64_t dl[] = {0, 2, 3};
  for (int i = 0; i < 3; ++i) {
    const std::string d = "dim" + std::to_string(i);
    h.name(d + ".name", dn[i]);
    h.word(d + ".len", dl[i]);
  }
  h.u32("gatt_list", 12);
  h.word("gatt_list.nelems", 1);
  h.name("gatt0.name", "title");
  h.u32("gatt0.type", 2);
  h.word("gatt0.nelems", 1);
  h.at["gatt0.values"] = h.b.size();
  h.b += "t";
  while (h.b.size() % 4 != 0) h.b.push_back('\0');
  const std::vector<Var> vars = {{"lat", {1}, 5, false, 8},
                                 {"lon", {2}, 5, false, 12},
                                 {"u", {0, 1, 2}, 3, true, 12},
                                 {"v", {0, 1, 2}, 6, true, 48}};
  h.u32("var_list", 11);
  h.word("var_list.nelems", vars.size());
  std::vector<std::size_t> begin_at;
  for (std::size_t i = 0; i < vars.size(); ++i) {
    const Var& v = vars[i];
    const std::string p = "var" + std::to_string(i);
    h.name(p + ".name", v.name);
    h.word(p + ".ndims", v.dimids.size());
    for (std::size_t k = 0; k < v.dimids.size(); ++k)
      h.word(p + ".dimid" + std::to_string(k), v.dimids[k]);
    if (v.name == "u") {
      h.u32(p + ".vatt_list", 12);
      h.word(p + ".vatt_list.nelems", 1);
      h.name(p + ".att0.name", "units");
      h.u32(p + ".att0.type", 2);
      h.word(p + ".att0.nelems", 3);
      h.b += "m/s";
      h.b.push_back('\0');
    } else {
      h.u32(p + ".vatt_list", 0);
      h.word(p + ".vatt_list.nelems", 0);
    }
    h.u32(p + ".type", static_cast<std::uint64_t>(v.type));
    h.word(p + ".vsize", (v.bytes + 3) / 4 * 4);
    h.at[p + ".begin"] = h.b.size();
    begin_at.push_back(h.b.size());
    h.be(0, version == 1 ? 4 : 8);
  }
  // data: lat, lon, then 2 records of (u, v)
  std::uint64_t off = h.b.size();
  const std::size_t bw = version == 1 ? 4 : 8;
  auto patch = [&](std::size_t pos, std::uint64_t v) {
    for (std::size_t i = 0; i < bw; ++i)
      h.b[pos + i] = static_cast<char>((v >> (8 * (bw - 1 - i))) & 0xffU);
  };
  std::uint64_t recsize = 0;
  for (const Var& v : vars) recsize += v.record ? (v.bytes + 3) / 4 * 4 : 0;
  for (std::size_t i = 0; i < vars.size(); ++i) {
    if (vars[i].record) continue;
    patch(begin_at[i], off);
    off += (vars[i].bytes + 3) / 4 * 4;
  }
  for (std::size_t i = 0; i < vars.size(); ++i) {
    if (!vars[i].record) continue;
    patch(begin_at[i], off);
    off += (vars[i].bytes + 3) / 4 * 4;
  }
  off += recsize;  // second record
  h.at["(end of header)"] = h.b.size();
  h.b.resize(static_cast<std::size_t>(off), '\0');
  if (fields != nullptr) *fields = h.at;
  return h.b;
}

void put(Bytes& b, std::size_t pos, std::size_t width, std::uint64_t v) {
  for (std::size_t i = 0; i < width; ++i)
    b[pos + i] = static_cast<char>((v >> (8 * (width - 1 - i))) & 0xffU);
}

TEST(NetcdfHeaderCheck, BuiltHeaderIsValidAndReadable) {
  for (const int version : {1, 2, 5}) {
    const Bytes b = build(version);
    const NetcdfHeaderCheck r = check(b);
    ASSERT_TRUE(r.ok) << "CDF-" << version << ": " << describe(r);
    const fs::path p = dir() / ("built" + std::to_string(version) + ".nc");
    write_text(p, b);
    EXPECT_EQ(open_and_read(p), "") << "CDF-" << version;
#ifdef AUVPLAN_TEST_HAVE_NETCDF
    int id = -1;
    ASSERT_EQ(nc_open(p.c_str(), NC_NOWRITE, &id), NC_NOERR);
    std::size_t recs = 0;
    EXPECT_EQ(nc_inq_dimlen(id, 0, &recs), NC_NOERR);
    EXPECT_EQ(recs, 2U);
    (void)nc_close(id);
#endif
  }
}

struct Break {
  const char* what;
  std::function<void(Bytes&, const std::map<std::string, std::size_t>&, std::size_t w)> edit;
  const char* field;
  const char* reason;
  bool cdf5_only = false;
  bool cdf12_only = false;
};

TEST(NetcdfHeaderCheck, BrokenFieldsRefused) {
  using F = std::map<std::string, std::size_t>;
  auto set = [](const char* key, std::uint64_t v, bool tag = false) {
    return
        [key, v, tag](Bytes& b, const F& f, std::size_t w) { put(b, f.at(key), tag ? 4 : w, v); };
  };
  const std::vector<Break> cases = {
      {"huge dimension count", set("dim_list.nelems", 0x40000000), "dim_list.nelems",
       "1073741824 dimensions cannot fit"},
      {"huge global attribute count", set("gatt_list.nelems", 0x7fffffff), "gatt_list.nelems",
       "attributes cannot fit"},
      {"huge variable count", set("var_list.nelems", 23164278), "var_list.nelems",
       "23164278 variables cannot fit"},
      {"count beyond int", set("var_list.nelems", 0x80000000ULL), "var_list.nelems",
       "more than 2^31 - 1"},
      {"huge variable attribute count", set("var2.vatt_list.nelems", 0x10000000),
       "var_list[2] 'u'.vatt_list.nelems", "attributes cannot fit"},
      {"huge name length", set("dim1.name", 0x10000), "dim_list[1].name",
       "name of 65536 bytes is longer than NC_MAX_NAME (256)"},
      {"empty name", set("dim1.name", 0), "dim_list[1].name", "empty name"},
      {"huge attribute nelems", set("gatt0.nelems", 0x7ffffff0), "gatt_list[0] 'title'.nelems",
       "values of 1 bytes cannot fit"},
      {"attribute type 0", set("gatt0.type", 0, true), "gatt_list[0] 'title'.nc_type",
       "invalid type 0"},
      {"variable attribute type 13", set("var2.att0.type", 13, true),
       "var_list[2] 'u'.vatt_list[0] 'units'.nc_type", "invalid type 13"},
      {"variable type 0", set("var0.type", 0, true), "var_list[0] 'lat'.nc_type", "invalid type 0"},
      {"CDF-5 type in CDF-1/2", set("var0.type", 10, true), "var_list[0] 'lat'.nc_type",
       "invalid type 10 (1 to 6 in CDF-1/2)", false, true},
      {"NC_STRING in CDF-5", set("var0.type", 12, true), "var_list[0] 'lat'.nc_type",
       "invalid type 12 (1 to 11 in CDF-5)", true},
      {"dimension id out of range", set("var0.dimid0", 3), "var_list[0] 'lat'.dimids[0]",
       "dimension id 3 is not one of the 3"},
      {"dimension id all ones", set("var1.dimid0", ~std::uint64_t{0} >> 1),
       "var_list[1] 'lon'.dimids[0]", "is not one of the 3"},
      {"record dimension not first", set("var2.dimid1", 0), "var_list[2] 'u'.dimids[1]",
       "the record dimension 'time' may only be a variable's first dimension"},
      {"two record dimensions", set("dim2.len", 0), "dim_list[2] 'lon'.dim_length",
       "a second record (unlimited) dimension"},
      {"rank beyond NC_MAX_VAR_DIMS", set("var0.ndims", 5000), "var_list[0] 'lat'.ndims",
       "rank 5000 is more than NC_MAX_VAR_DIMS (1024)"},
      {"begin inside the header",
       [](Bytes& b, const F& f, std::size_t) { put(b, f.at("var0.begin"), b[3] == 1 ? 4 : 8, 8); },
       "var_list[0] 'lat'.begin", "is inside the header"},
      {"overlapping variables",
       [](Bytes& b, const F& f, std::size_t) {
         const std::size_t bw = b[3] == 1 ? 4 : 8;
         b.replace(f.at("var1.begin"), bw, b.substr(f.at("var0.begin"), bw));
       },
       "var_list[1] 'lon'.begin", "overlaps the previous variable's data"},
      {"data past the end",
       [](Bytes& b, const F& f, std::size_t) {
         put(b, f.at("var1.begin"), b[3] == 1 ? 4 : 8, b.size() + 100);
       },
       "var_list[1] 'lon'.begin", "ends past the end of the file"},
      {"numrecs larger than the file holds", set("numrecs", 1000), "var_list[2] 'u'.begin",
       "1000 records of 60 bytes"},
      {"streaming numrecs CDF-1/2", set("numrecs", 0xffffffffU), "numrecs", "streaming", false,
       true},
      {"streaming numrecs CDF-5", set("numrecs", ~std::uint64_t{0}), "numrecs", "streaming", true},
      {"negative numrecs CDF-5", set("numrecs", 0x8000000000000001ULL), "numrecs", "negative value",
       true},
      {"vsize wrong", set("var0.vsize", 100), "var_list[0] 'lat'.vsize",
       "vsize 100 does not match the shape and type (8 bytes)"},
      {"record vsize wrong", set("var3.vsize", 4), "var_list[3] 'v'.vsize",
       "(48 bytes per record)"},
      {"name padding not zero",
       [](Bytes& b, const F& f, std::size_t) { b[f.at("dim1.name.bytes") + 3] = 'x'; },
       "dim_list[1].name", "header padding is not zero bytes"},
      {"attribute padding not zero",
       [](Bytes& b, const F& f, std::size_t) { b[f.at("gatt0.values") + 1] = 'x'; },
       "gatt_list[0] 'title'.values", "header padding is not zero bytes"},
      {"slash in a name",
       [](Bytes& b, const F& f, std::size_t) { b[f.at("dim1.name.bytes")] = '/'; },
       "dim_list[1].name", "name contains byte 0x2f"},
      {"NUL in a name", [](Bytes& b, const F& f, std::size_t) { b[f.at("var3.name.bytes")] = 0; },
       "var_list[3].name", "name contains byte 0x00"},
      {"invalid UTF-8 name",
       [](Bytes& b, const F& f, std::size_t) { b[f.at("dim1.name.bytes")] = '\xff'; },
       "dim_list[1].name", "not valid UTF-8"},
      {"wrong list tag", set("dim_list", 11, true), "dim_list",
       "tag 0xb is neither 0x0a nor ABSENT"},
      {"tag ABSENT with elements", set("var_list", 0, true), "var_list", "tag 0x0 is neither"},
      {"truncated header",
       [](Bytes& b, const F& f, std::size_t) { b.resize(f.at("(end of header)") - 2); },
       "var_list[3] 'v'.begin", "the file ends at byte"},
      {"version byte 3", [](Bytes& b, const F&, std::size_t) { b[3] = 3; }, "magic",
       "unsupported version byte 3"},
      {"not NetCDF", [](Bytes& b, const F&, std::size_t) { b = "hello, world\n"; }, "magic",
       "not a NetCDF file"},
      {"empty file", [](Bytes& b, const F&, std::size_t) { b.clear(); }, "magic",
       "not a NetCDF file"},
      {"HDF5 signature at byte 1",
       [](Bytes& b, const F&, std::size_t) { b = std::string(" \x89HDF\r\n\x1a\n", 9); }, "magic",
       "not a NetCDF file"},
  };
  for (const int version : {1, 2, 5}) {
    F fields;
    const Bytes good = build(version, &fields);
    const std::size_t w = version == 5 ? 8 : 4;
    for (const Break& c : cases) {
      if ((c.cdf5_only && version != 5) || (c.cdf12_only && version == 5)) continue;
      Bytes b = good;
      c.edit(b, fields, w);
      const NetcdfHeaderCheck r = check(b);
      const std::string label = std::string(c.what) + " (CDF-" + std::to_string(version) + ")";
      EXPECT_FALSE(r.ok) << label;
      EXPECT_EQ(r.field, c.field) << label << ": " << describe(r);
      EXPECT_NE(r.reason.find(c.reason), std::string::npos) << label << ": " << describe(r);
      EXPECT_EQ(r.need, 0U) << label;
    }
  }
}

TEST(NetcdfHeaderCheck, Hdf5PassedThroughAndFileErrors) {
  const Bytes hdf5 = std::string("\x89HDF\r\n\x1a\n", 8) + std::string(100, '\0');
  const NetcdfHeaderCheck h = check(hdf5);
  EXPECT_TRUE(h.ok);
  EXPECT_EQ(h.format, NetcdfFormat::kHdf5);
  const NetcdfHeaderCheck missing = check_netcdf_file((dir() / "no_such.nc").string());
  EXPECT_FALSE(missing.ok);
  EXPECT_EQ(missing.field, "(file)");
  EXPECT_NE(missing.reason.find("cannot open"), std::string::npos) << missing.reason;
  const NetcdfHeaderCheck directory = check_netcdf_file(dir().string());
  EXPECT_FALSE(directory.ok);
  EXPECT_EQ(directory.field, "(file)");
}

// A header longer than the first read (64 KiB): check_netcdf_file reads on.
TEST(NetcdfHeaderCheck, LongHeaderReadInSteps) {
  if (!have_ncgen()) GTEST_SKIP() << "SKIPPED: ncgen (netcdf-bin) not installed";
  std::string cdl = "netcdf big {\ndimensions: x = 2 ;\nvariables:\n double x(x) ;\n";
  for (int i = 0; i < 1000; ++i)
    cdl += " x:attribute_" + std::to_string(i) + " = \"" + std::string(120, 'a') + "\" ;\n";
  cdl += "data:\n x = 1, 2 ;\n}\n";
  const fs::path p = ncgen("long_header", "classic", cdl);
  const NetcdfHeaderCheck r = check_netcdf_file(p.string());
  EXPECT_TRUE(r.ok) << describe(r);
  EXPECT_GT(r.header_size, 65536U);
}

}  // namespace
}  // namespace netcdf_header_check_test
}  // namespace auvplan::cli::test
