// Checking an output file name before a command does its work, so that a
// bad -o / --vtk / --json-map is reported with its reason (and before a long
// run) instead of as a bare "cannot write" or a failure of a child process.
// Host-only.
#pragma once

#include <string>
#include <vector>

namespace auvplan::cli {

/// Why `path` cannot be written, or "" if it looks writable: its extension
/// is not one of `extensions` (case-sensitive, with the dot; an empty list
/// accepts any), its directory does not exist or is not a directory or not
/// writable (with the errno text), or `path` is a directory. One stat of the
/// directory and of `path`, one access(2): O(length of path).
std::string output_file_problem(const std::string& path,
                                const std::vector<std::string>& extensions = {});

/// "NAME: REASON" for the errno of a failed open/write (strerror), or
/// "NAME: cannot write" when errno is 0.
std::string write_error(const std::string& name, int err);

}  // namespace auvplan::cli
