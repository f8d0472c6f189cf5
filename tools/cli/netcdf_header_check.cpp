// Check of a NetCDF classic header (CDF-1, CDF-2, CDF-5) against the format
// grammar and the file size; see netcdf_header_check.h and docs/tools.md.
//
// Layout reminders (all integers big-endian):
//   header    = magic numrecs dim_list gatt_list var_list
//   *_list    = tag nelems [element ...]   (tag 0 and nelems 0: ABSENT)
//   name      = nelems bytes, zero-padded to a multiple of 4
//   dim       = name dim_length             (length 0: the record dimension)
//   attr      = name nc_type nelems values  (values zero-padded to 4)
//   var       = name ndims dimid... vatt_list nc_type vsize begin
// "W" fields (numrecs, nelems, name lengths, dim lengths, ndims, dimids,
// vsize) are 4 bytes in CDF-1/2 and 8 in CDF-5; tags and nc_type are always
// 4; begin is 4 bytes in CDF-1 and 8 in CDF-2/5.
#include "netcdf_header_check.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

namespace auvplan::cli {
namespace {

// libnetcdf API limits the importer relies on (netcdf.h): names are copied
// into buffers of NC_MAX_NAME + 1 bytes; ranks are at most NC_MAX_VAR_DIMS;
// ids and counts come back as C ints.
constexpr std::uint64_t kMaxName = 256;      // NC_MAX_NAME
constexpr std::uint64_t kMaxVarDims = 1024;  // NC_MAX_VAR_DIMS
constexpr std::uint64_t kMaxCount = 0x7fffffffU;
constexpr std::uint64_t kMaxNonNeg64 = 0x7fffffffffffffffULL;  // CDF-5 NON_NEG is an INT64

constexpr std::uint64_t kTagDimension = 0x0A;
constexpr std::uint64_t kTagVariable = 0x0B;
constexpr std::uint64_t kTagAttribute = 0x0C;

/// External size of one value, 0 if the type is not valid for the version.
std::uint64_t type_size(std::uint64_t type, bool cdf5) {
  switch (type) {
    case 1:  // NC_BYTE
    case 2:  // NC_CHAR
      return 1;
    case 3: return 2;  // NC_SHORT
    case 4:            // NC_INT
    case 5:            // NC_FLOAT
      return 4;
    case 6: return 8;  // NC_DOUBLE
    case 7:            // NC_UBYTE (CDF-5 only, as all below)
      return cdf5 ? 1 : 0;
    case 8: return cdf5 ? 2 : 0;  // NC_USHORT
    case 9: return cdf5 ? 4 : 0;  // NC_UINT
    case 10:                      // NC_INT64
    case 11:                      // NC_UINT64
      return cdf5 ? 8 : 0;
    default: return 0;
  }
}

std::string str(std::uint64_t v) { return std::to_string(v); }

std::uint64_t round4(std::uint64_t n) { return n + ((4U - (n & 3U)) & 3U); }

/// Well-formed UTF-8 (structure only: lead byte, continuation bytes).
bool utf8_ok(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t more = 0;
    if (c < 0x80U) {
      more = 0;
    } else if ((c & 0xE0U) == 0xC0U && c >= 0xC2U) {
      more = 1;
    } else if ((c & 0xF0U) == 0xE0U) {
      more = 2;
    } else if ((c & 0xF8U) == 0xF0U && c <= 0xF4U) {
      more = 3;
    } else {
      return false;
    }
    if (more > s.size() - i - 1) return false;
    for (std::size_t k = 1; k <= more; ++k) {
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0U) != 0x80U) return false;
    }
    i += more + 1;
  }
  return true;
}

struct VarLayout {
  std::string label;
  bool record = false;
  std::uint64_t bytes = 0;   ///< data bytes (per record for record variables), unpadded
  std::uint64_t padded = 0;  ///< bytes rounded up to 4
  std::uint64_t begin = 0;
};

class Parser {
 public:
  Parser(const unsigned char* data, std::size_t size, std::uint64_t file_size,
         NetcdfHeaderCheck& out)
      : d_(data), size_(size), file_size_(file_size), out_(out) {}

  bool run(NetcdfFormat format) {
    cdf5_ = format == NetcdfFormat::kCdf5;
    w_ = cdf5_ ? 8 : 4;
    begin_width_ = format == NetcdfFormat::kCdf1 ? 4 : 8;
    pos_ = 4;
    std::uint64_t numrecs = 0;
    if (!be(w_, numrecs, "numrecs")) return false;
    if (numrecs == (cdf5_ ? ~std::uint64_t{0} : std::uint64_t{0xffffffffU}))
      return fail("numrecs", "streaming (indeterminate) record count is not supported");
    if (cdf5_ && numrecs > kMaxNonNeg64) return fail("numrecs", "negative value " + str(numrecs));
    numrecs_ = numrecs;
    if (!dims() || !attrs("gatt_list") || !vars()) return false;
    out_.header_size = pos_;
    return layout();
  }

 private:
  bool fail(const std::string& field, const std::string& reason) {
    out_.field = field;
    out_.reason = reason;
    return false;
  }

  std::uint64_t left() const { return file_size_ - pos_; }

  /// n more bytes must exist at pos_ (in the file, and in the bytes given).
  bool avail(std::uint64_t n, const std::string& field) {
    if (n > left()) {
      return fail(field, "the header needs " + str(n) + " bytes at byte " + str(pos_) +
                             " but the file ends at byte " + str(file_size_));
    }
    if (pos_ + n > size_) {
      out_.need = pos_ + n;
      return fail(field, "the header continues past the " + str(size_) + " bytes read");
    }
    return true;
  }

  bool be(std::uint64_t width, std::uint64_t& v, const std::string& field) {
    if (!avail(width, field)) return false;
    v = 0;
    for (std::uint64_t i = 0; i < width; ++i) v = (v << 8U) | d_[pos_ + i];
    pos_ += width;
    return true;
  }

  /// A NON_NEG field: 4 bytes (CDF-1/2), 8 bytes and at most 2^63 - 1 (CDF-5).
  bool word(std::uint64_t& v, const std::string& field) {
    if (!be(w_, v, field)) return false;
    if (cdf5_ && v > kMaxNonNeg64) return fail(field, "negative value " + str(v));
    return true;
  }

  /// Zero padding from pos_ to the next multiple of 4 after n bytes of data.
  bool padding(std::uint64_t n, const std::string& field) {
    const std::uint64_t pad = round4(n) - n;
    if (!avail(pad, field)) return false;
    for (std::uint64_t i = 0; i < pad; ++i) {
      if (d_[pos_ + i] != 0) return fail(field, "header padding is not zero bytes");
    }
    pos_ += pad;
    return true;
  }

  bool name(const std::string& field, std::string& out) {
    std::uint64_t n = 0;
    if (!word(n, field)) return false;
    if (n == 0) return fail(field, "empty name");
    if (n > kMaxName) {
      return fail(
          field, "name of " + str(n) + " bytes is longer than NC_MAX_NAME (" + str(kMaxName) + ")");
    }
    if (!avail(n, field)) return false;
    out.assign(reinterpret_cast<const char*>(d_ + pos_), static_cast<std::size_t>(n));
    pos_ += n;
    for (const char ch : out) {
      const auto c = static_cast<unsigned char>(ch);
      if (c < 0x20U || c == 0x7FU || c == '/') {
        char buf[64];
        std::snprintf(buf, sizeof buf, "name contains byte 0x%02x", c);
        return fail(field, buf);
      }
    }
    if (!utf8_ok(out)) return fail(field, "name is not valid UTF-8");
    return padding(n, field);
  }

  /// tag + nelems of a list; n elements of at least `min_size` bytes each
  /// must fit in what is left of the file.
  bool list_head(const std::string& list, std::uint64_t tag_expected, const char* what,
                 std::uint64_t min_size, std::uint64_t& n) {
    std::uint64_t tag = 0;
    if (!be(4, tag, list)) return false;
    if (!word(n, list + ".nelems")) return false;
    if (tag != tag_expected && (tag != 0 || n != 0)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "tag 0x%llx is neither 0x%02llx nor ABSENT (0 0)",
                    static_cast<unsigned long long>(tag),
                    static_cast<unsigned long long>(tag_expected));
      return fail(list, buf);
    }
    if (n > kMaxCount) return fail(list + ".nelems", str(n) + " " + what + " (more than 2^31 - 1)");
    if (n > left() / min_size) {
      return fail(list + ".nelems", str(n) + " " + what + " cannot fit in the " + str(left()) +
                                        " bytes left in the file (at byte " + str(pos_) + ")");
    }
    return true;
  }

  bool dims() {
    std::uint64_t n = 0;
    if (!list_head("dim_list", kTagDimension, "dimensions", 2 * w_ + 4, n)) return false;
    dim_len_.clear();
    dim_name_.clear();
    bool have_record = false;
    for (std::uint64_t i = 0; i < n; ++i) {
      std::string at = "dim_list[" + str(i) + "]";
      std::string nm;
      if (!name(at + ".name", nm)) return false;
      at += " '" + nm + "'.dim_length";
      std::uint64_t len = 0;
      if (!word(len, at)) return false;
      if (len == 0) {
        if (have_record)
          return fail(at, "a second record (unlimited) dimension; at most one is allowed");
        have_record = true;
      }
      dim_len_.push_back(len);
      dim_name_.push_back(nm);
    }
    return true;
  }

  bool attrs(const std::string& list) {
    std::uint64_t n = 0;
    if (!list_head(list, kTagAttribute, "attributes", 2 * w_ + 8, n)) return false;
    for (std::uint64_t i = 0; i < n; ++i) {
      std::string at = list + "[" + str(i) + "]";
      std::string nm;
      if (!name(at + ".name", nm)) return false;
      at += " '" + nm + "'";
      std::uint64_t type = 0;
      if (!be(4, type, at + ".nc_type")) return false;
      const std::uint64_t size = type_size(type, cdf5_);
      if (size == 0) return fail(at + ".nc_type", bad_type(type));
      std::uint64_t count = 0;
      if (!word(count, at + ".nelems")) return false;
      if (count > left() / size) {
        return fail(at + ".nelems", str(count) + " values of " + str(size) +
                                        " bytes cannot fit in the " + str(left()) +
                                        " bytes left in the file");
      }
      const std::uint64_t bytes = count * size;
      if (!avail(bytes, at + ".values")) return false;
      pos_ += bytes;
      if (!padding(bytes, at + ".values")) return false;
    }
    return true;
  }

  std::string bad_type(std::uint64_t type) const {
    return "invalid type " + str(type) + " (" + (cdf5_ ? "1 to 11 in CDF-5" : "1 to 6 in CDF-1/2") +
           ")";
  }

  bool vars() {
    std::uint64_t n = 0;
    // name, ndims, empty vatt_list, nc_type, vsize, begin
    const std::uint64_t min_size = (w_ + 4) + w_ + (4 + w_) + 4 + w_ + begin_width_;
    if (!list_head("var_list", kTagVariable, "variables", min_size, n)) return false;
    vars_.clear();
    for (std::uint64_t i = 0; i < n; ++i) {
      VarLayout v;
      std::string nm;
      if (!name("var_list[" + str(i) + "].name", nm)) return false;
      v.label = "var_list[" + str(i) + "] '" + nm + "'";
      std::uint64_t ndims = 0;
      if (!word(ndims, v.label + ".ndims")) return false;
      if (ndims > kMaxVarDims) {
        return fail(v.label + ".ndims", "rank " + str(ndims) + " is more than NC_MAX_VAR_DIMS (" +
                                            str(kMaxVarDims) + ")");
      }
      std::uint64_t elems = 1;
      for (std::uint64_t k = 0; k < ndims; ++k) {
        const std::string field = v.label + ".dimids[" + str(k) + "]";
        std::uint64_t id = 0;
        if (!be(w_, id, field)) return false;
        if (id >= dim_len_.size()) {
          return fail(field, "dimension id " + str(id) + " is not one of the " +
                                 str(dim_len_.size()) + " dimensions");
        }
        const std::uint64_t len = dim_len_[static_cast<std::size_t>(id)];
        if (len == 0) {
          if (k != 0) {
            return fail(field, "the record dimension '" + dim_name_[static_cast<std::size_t>(id)] +
                                   "' may only be a variable's first dimension");
          }
          v.record = true;
          continue;
        }
        if (__builtin_mul_overflow(elems, len, &elems))
          return fail(field, "the variable's size overflows 64 bits");
      }
      if (!attrs(v.label + ".vatt_list")) return false;
      std::uint64_t type = 0;
      if (!be(4, type, v.label + ".nc_type")) return false;
      const std::uint64_t size = type_size(type, cdf5_);
      if (size == 0) return fail(v.label + ".nc_type", bad_type(type));
      if (__builtin_mul_overflow(elems, size, &v.bytes) || v.bytes > kMaxNonNeg64)
        return fail(v.label + ".nc_type", "the variable's size overflows 63 bits");
      v.padded = round4(v.bytes);
      std::uint64_t vsize = 0;
      if (!word(vsize, v.label + ".vsize")) return false;
      // vsize is redundant (libnetcdf recomputes it); accept the padded
      // size, the unpadded one, and 2^32 - 1 for sizes beyond 32 bits.
      const bool big = !cdf5_ && v.padded > 0xfffffffcU && vsize == 0xffffffffU;
      if (vsize != v.padded && vsize != v.bytes && !big) {
        return fail(v.label + ".vsize", "vsize " + str(vsize) +
                                            " does not match the shape and type (" + str(v.padded) +
                                            " bytes" + (v.record ? " per record)" : ")"));
      }
      if (!be(begin_width_, v.begin, v.label + ".begin")) return false;
      vars_.push_back(v);
    }
    return true;
  }

  /// Data offsets: after the header, in header order, not overlapping, and
  /// inside the file (records: all numrecs of them).
  bool layout() {
    std::uint64_t end = out_.header_size;  // end of the previous variable's data
    for (const VarLayout& v : vars_) {
      if (v.record) continue;
      if (!placed(v, end)) return false;
      if (v.begin > file_size_ || v.bytes > file_size_ - v.begin) {
        return fail(v.label + ".begin", "data of " + str(v.bytes) + " bytes at byte " +
                                            str(v.begin) + " ends past the end of the file (" +
                                            str(file_size_) + " bytes)");
      }
      end = v.begin + v.padded;
    }
    std::uint64_t recsize = 0;
    std::size_t nrec = 0;
    const VarLayout* only = nullptr;
    for (const VarLayout& v : vars_) {
      if (!v.record) continue;
      ++nrec;
      only = &v;
      if (__builtin_add_overflow(recsize, v.padded, &recsize))
        return fail(v.label + ".vsize", "the record size overflows 64 bits");
    }
    // One record variable: records are not padded (format spec, "Note on padding").
    if (nrec == 1) recsize = only->bytes;
    for (const VarLayout& v : vars_) {
      if (!v.record) continue;
      if (!placed(v, end)) return false;
      if (v.begin > file_size_) {
        return fail(v.label + ".begin", "begin " + str(v.begin) + " is past the end of the file (" +
                                            str(file_size_) + " bytes)");
      }
      if (numrecs_ > 0) {
        std::uint64_t last = 0;
        const bool over = __builtin_mul_overflow(numrecs_ - 1, recsize, &last) ||
                          __builtin_add_overflow(last, v.bytes, &last) ||
                          last > file_size_ - v.begin;
        if (over) {
          return fail(v.label + ".begin", str(numrecs_) + " records of " + str(recsize) +
                                              " bytes from byte " + str(v.begin) +
                                              " end past the end of the file (" + str(file_size_) +
                                              " bytes); numrecs or the record variables are wrong");
        }
      }
      if (__builtin_add_overflow(v.begin, v.padded, &end))
        return fail(v.label + ".vsize", "the record size overflows 64 bits");
    }
    return true;
  }

  /// v.begin is after the header and the previous variable's data.
  bool placed(const VarLayout& v, std::uint64_t end) {
    if (v.begin < out_.header_size) {
      return fail(v.label + ".begin", "begin " + str(v.begin) + " is inside the header (" +
                                          str(out_.header_size) + " bytes)");
    }
    if (v.begin < end) {
      return fail(v.label + ".begin", "begin " + str(v.begin) +
                                          " overlaps the previous variable's data (which ends at "
                                          "byte " +
                                          str(end) + ")");
    }
    return true;
  }

  const unsigned char* d_;
  std::size_t size_;
  std::uint64_t file_size_;
  NetcdfHeaderCheck& out_;
  bool cdf5_ = false;
  std::uint64_t w_ = 4;
  std::uint64_t begin_width_ = 4;
  std::uint64_t pos_ = 0;
  std::uint64_t numrecs_ = 0;
  std::vector<std::uint64_t> dim_len_;
  std::vector<std::string> dim_name_;
  std::vector<VarLayout> vars_;
};

}  // namespace

NetcdfHeaderCheck check_netcdf_header(const unsigned char* data, std::size_t size,
                                      std::uint64_t file_size) {
  NetcdfHeaderCheck out;
  if (size > file_size) file_size = size;
  static const unsigned char kHdf5[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (file_size >= 8 && size < 8) {
    out.need = 8;
    out.field = "magic";
    out.reason = "the header continues past the " + std::to_string(size) + " bytes read";
    return out;
  }
  if (size >= 8 && std::memcmp(data, kHdf5, 8) == 0) {
    out.ok = true;
    out.format = NetcdfFormat::kHdf5;
    return out;
  }
  if (size < 4 || std::memcmp(data, "CDF", 3) != 0) {
    out.field = "magic";
    out.reason = "not a NetCDF file (no CDF-1/2/5 or HDF5 signature)";
    return out;
  }
  switch (data[3]) {
    case 1: out.format = NetcdfFormat::kCdf1; break;
    case 2: out.format = NetcdfFormat::kCdf2; break;
    case 5: out.format = NetcdfFormat::kCdf5; break;
    default:
      out.field = "magic";
      out.reason =
          "unsupported version byte " + std::to_string(data[3]) + " after CDF (1, 2 or 5 expected)";
      return out;
  }
  Parser p(data, size, file_size, out);
  out.ok = p.run(out.format);
  if (out.ok) out.need = 0;
  return out;
}

NetcdfHeaderCheck check_netcdf_file(const std::string& path) {
  NetcdfHeaderCheck out;
  out.field = "(file)";
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    out.reason = std::string("cannot open (") + std::strerror(errno) + ")";
    return out;
  }
  struct Closer {
    std::FILE* f;
    ~Closer() { (void)std::fclose(f); }
    Closer(const Closer&) = delete;
    Closer& operator=(const Closer&) = delete;
  } closer{f};
  if (std::fseek(f, 0, SEEK_END) != 0) {
    out.reason = "cannot seek (not a regular file?)";
    return out;
  }
  const long end = std::ftell(f);
  if (end < 0 || std::fseek(f, 0, SEEK_SET) != 0) {
    out.reason = "cannot determine the file size";
    return out;
  }
  const auto file_size = static_cast<std::uint64_t>(end);
  std::vector<unsigned char> buf;
  std::uint64_t want = file_size < 65536 ? file_size : 65536;
  for (;;) {
    const std::size_t have = buf.size();
    buf.resize(static_cast<std::size_t>(want));
    if (std::fread(buf.data() + have, 1, buf.size() - have, f) != buf.size() - have) {
      out = NetcdfHeaderCheck{};
      out.field = "(file)";
      out.reason = "read error";
      return out;
    }
    out = check_netcdf_header(buf.data(), buf.size(), file_size);
    if (out.ok || out.need == 0 || out.need <= buf.size()) return out;
    // The header is longer than what was read: read up to what it needs
    // (at least double, never past the end of the file).
    want = out.need > 2 * want ? out.need : 2 * want;
    if (want > file_size) want = file_size;
  }
}

}  // namespace auvplan::cli
