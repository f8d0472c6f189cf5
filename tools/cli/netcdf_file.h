// Reading CF-convention NetCDF variables for the importers (current and
// bathymetry): a checked open (the classic header check of
// netcdf_header_check.h first, then libnetcdf), variables found by name or
// standard_name, their dimensions classified as longitude / latitude /
// depth / time by CF attributes or names, and their data unpacked
// (scale_factor, add_offset) with fill and missing values as NaN. Errors
// are ImportError (import_common.h) naming the file and the variable.
// Host-only; needs libnetcdf (AUVPLAN_HAVE_NETCDF) for the definitions.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "import_common.h"

namespace auvplan::cli {

enum class Axis { kX, kY, kZ, kT, kOther };

/// "longitude", "latitude", "depth", "time" or "other".
const char* axis_name(Axis a);

struct DimInfo {
  std::string name;
  std::size_t len = 0;
  Axis axis = Axis::kOther;
  std::vector<double> coord;  ///< empty without a coordinate variable (depths: positive down)
  std::string units;          ///< of the coordinate variable
};

struct Var {
  std::string name;
  int id = -1;
  std::vector<DimInfo> dims;
  std::vector<double> data;    ///< unpacked, C order of dims; NaN where fill / missing
  std::size_t fill_count = 0;  ///< values that were fill / missing / non-finite
};

/// Set to "1", the classic header check is skipped (tests replay the kept
/// libnetcdf crash inputs through the CLI this way).
extern const char* const kSkipHeaderCheckEnv;

class NcFile {
 public:
  /// Checks the header, then nc_open. Throws ImportError (MemoryLimitError
  /// for NC_ENOMEM). O(header size) before libnetcdf.
  explicit NcFile(const std::string& path);
  ~NcFile();
  NcFile(const NcFile&) = delete;
  NcFile& operator=(const NcFile&) = delete;

  /// Throws ImportError("PATH: why").
  [[noreturn]] void fail(const std::string& why) const;
  /// A libnetcdf status: NC_NOERR passes, anything else throws with `what`.
  void check(int st, const std::string& what) const;

  /// A text attribute ("" if absent or not text). O(attribute length).
  std::string text_att(int var, const char* name) const;
  /// A numeric attribute (empty if absent or text). O(attribute length).
  std::vector<double> num_att(int var, const char* name) const;
  /// Variable id by name, else by standard_name; -1 if neither. O(variables).
  int find(const std::string& key) const;
  std::string var_name(int v) const;
  /// Variable v with its dimensions' coordinates, unpacked. O(its values +
  /// its coordinates); allocates 8 bytes a value.
  Var read(int v) const;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int id_ = -1;
};

}  // namespace auvplan::cli
