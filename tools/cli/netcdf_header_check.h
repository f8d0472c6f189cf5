// A check of a NetCDF file's header before libnetcdf sees it.
//
// libnetcdf (4.9.0, Debian 12) trusts the counts in a classic-format header:
// a 1 KB file can make nc_open allocate gigabytes, an invalid variable type
// divides by zero inside nc_open, and names longer than NC_MAX_NAME overflow
// the caller's buffers in nc_inq_varname / nc_inq_dim. check_netcdf_header()
// walks the classic header (CDF-1 `CDF\x01`, CDF-2 `CDF\x02`, CDF-5
// `CDF\x05`) by the format grammar and accepts it only if every count fits
// in the bytes that follow, every type and dimension id is valid for the
// version, and every variable's data lies inside the file. Files with the
// HDF5 signature (netCDF-4) are reported as such and not parsed; anything
// else is "not a NetCDF file". Policy and the full list: docs/tools.md.
//
// Pure functions, no exceptions of their own, no I/O except
// check_netcdf_file(), which reads only as much of the file as the header
// needs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace auvplan::cli {

enum class NetcdfFormat {
  kUnknown,
  kCdf1,  ///< classic, `CDF\x01`
  kCdf2,  ///< 64-bit offset, `CDF\x02`
  kCdf5,  ///< 64-bit data, `CDF\x05`
  kHdf5,  ///< netCDF-4 / HDF5 signature: not checked here, left to nc_open
};

struct NetcdfHeaderCheck {
  bool ok = false;
  NetcdfFormat format = NetcdfFormat::kUnknown;
  /// Not ok only because the bytes given end inside the header of a longer
  /// file: call again with at least this many bytes from the start.
  std::uint64_t need = 0;
  std::string field;              ///< where the problem is, e.g. "var_list[2] 'uo'.nc_type"
  std::string reason;             ///< what is wrong with it
  std::uint64_t header_size = 0;  ///< bytes of the classic header, when ok
};

/// Checks the header in `data[0 .. size)`, the first `size` bytes of a file
/// of `file_size` bytes (size <= file_size; pass the whole file or at least
/// the header). Offsets and counts are checked against `file_size`.
NetcdfHeaderCheck check_netcdf_header(const unsigned char* data, std::size_t size,
                                      std::uint64_t file_size);

/// The whole file is in `data`.
inline NetcdfHeaderCheck check_netcdf_header(const unsigned char* data, std::size_t size) {
  return check_netcdf_header(data, size, size);
}

/// Opens `path`, reads the header (growing the read as check_netcdf_header
/// asks, never more than the file) and checks it. I/O errors come back with
/// field "(file)".
NetcdfHeaderCheck check_netcdf_file(const std::string& path);

}  // namespace auvplan::cli
