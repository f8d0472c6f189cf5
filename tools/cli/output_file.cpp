#include "output_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace auvplan::cli {

namespace fs = std::filesystem;

std::string output_file_problem(const std::string& path,
                                const std::vector<std::string>& extensions) {
  const fs::path p(path);
  if (path.empty()) return "empty file name";
  if (!extensions.empty()) {
    const std::string ext = p.extension().string();
    bool ok = false;
    std::string list;
    for (const std::string& e : extensions) {
      ok = ok || e == ext;
      list += (list.empty() ? "" : " or ") + e;
    }
    if (!ok) {
      return (ext.empty() ? std::string("no extension")
                          : "extension " + ext + " is not supported") +
             " (use " + list + ")";
    }
  }
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (st.type() == fs::file_type::not_found) return "directory " + dir.string() + " does not exist";
  if (ec) return "directory " + dir.string() + ": " + ec.message();
  if (!fs::is_directory(st)) return dir.string() + " is not a directory";
  if (access(dir.c_str(), W_OK) != 0) {
    return "directory " + dir.string() + " is not writable (" + std::strerror(errno) + ")";
  }
  if (fs::is_directory(p, ec)) return "is a directory";
  return "";
}

std::string write_error(const std::string& name, int err) {
  return name + ": " +
         (err != 0 ? std::string("cannot write (") + std::strerror(err) + ")"
                   : std::string("cannot write"));
}

}  // namespace auvplan::cli
