// Fuzz target: the current-field readers. First byte even: the bytes are a
// NetCDF file for `auvplan current import` (libnetcdf parses the header and
// attributes; the importer then picks variables by CF attributes, reads,
// unpacks with scale_factor/add_offset/_FillValue, and resamples onto a
// small grid). Odd: the bytes are an `auvplan-current 1` text file for the
// scenario's `current: {file:}` reader. The importer opens a path
// (nc_open), so the bytes go to a file in a private temporary directory;
// nc_open_mem would test the same parser. Malformed classic headers are
// not filtered here: the importer's own header check
// (tools/cli/netcdf_header_check.h) must refuse them before nc_open, as it
// does for the CLI. Invariants: exit 0 or 3 (always 3 when the header check
// refuses the bytes), or true/false from the reader with a reason; never a
// crash or an exception.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "current_file.h"
#include "fuzz_files.h"
#include "fuzz_input.h"
#include "netcdf_header_check.h"
#include "tool_commands.h"

namespace {

bool hdf5_signature(const std::string& b) {
  return b.size() >= 8 && b.compare(0, 8, std::string("\x89HDF\r\n\x1a\n", 8)) == 0;
}

const std::string& grid_scenario() {
  static const std::string path = auvplan_fuzz::write_file(
      "g.yaml", "grid: {size: [4, 3, 2]}\nstart: [0, 0, 0]\ngoal: [3, 2, 1]\n");
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string body(reinterpret_cast<const char*>(data + 1), size - 1);
  if ((data[0] & 1U) == 0U) {
    // netCDF-4 (HDF5) files go to libhdf5 unchecked (the header check
    // covers the classic formats only); libhdf5 is not fuzzed here.
    if (hdf5_signature(body)) return 0;
    const std::string nc = auvplan_fuzz::write_file("f.nc", body);
    const std::string out = auvplan_fuzz::tmpdir() + "/out.txt";
    auvplan_fuzz::Quiet quiet;
    const int code = auvplan::cli::current_command(
        {"import", nc, "--grid", grid_scenario(), "--origin", "10,20", "--cell-size", "1500",
         "--time", "0", "--depth-range", "0:10", "-o", out, "--json"});
    AUVPLAN_FUZZ_CHECK(code == 0 || code == 3);
    // What the header check refuses never reaches nc_open and is an error.
    const auto* bytes = reinterpret_cast<const unsigned char*>(body.data());
    if (!auvplan::cli::check_netcdf_header(bytes, body.size()).ok) AUVPLAN_FUZZ_CHECK(code == 3);
  } else {
    const std::string path = auvplan_fuzz::write_file("f.txt", body);
    auvplan::cli::CurrentGrid g;
    std::string error;
    if (auvplan::cli::read_current_file(path, g, error)) {
      AUVPLAN_FUZZ_CHECK(g.values.size() == static_cast<std::size_t>(g.dims.width) *
                                                static_cast<std::size_t>(g.dims.height) *
                                                static_cast<std::size_t>(g.dims.depth));
    } else {
      AUVPLAN_FUZZ_CHECK(!error.empty());
    }
  }
  return 0;
}
