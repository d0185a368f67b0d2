#pragma once
// The one error type of the importers (PX4 parameters, Gazebo SDF/URDF, overlays).
// what() = "<file>:<line>: <key>: <condition>" (":<line>" where there is a line); a bad input
// never yields a half-built result. Derived from std::invalid_argument: a CLI maps it to exit 2.
#include <stdexcept>
#include <string>

namespace ftmr::import {

class ImportError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Largest input file an importer reads (1 MiB, as for airframe files).
inline constexpr unsigned long long kMaxImportFileBytes = 1ull << 20;

/// Reads a regular file of at most kMaxImportFileBytes; ImportError "<path>: <reason>" otherwise.
std::string read_import_file(const std::string& path);

}  // namespace ftmr::import
