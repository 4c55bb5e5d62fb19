#pragma once

#include <string>

namespace apfplan {

/// What this binary is: filled in at build time from CMake and git (cmake/build_info.cmake).
struct BuildInfo {
  std::string version;       ///< project version, e.g. "0.1.0"
  std::string git_revision;  ///< short hash, "-dirty" when built from a modified tree
  /// "clean", "dirty" (a tracked file modified or an untracked one added, results/ aside) or
  /// "unknown" (no git, or not a checkout), at build time.
  std::string git_tree;
  std::string build_type;    ///< Release, Debug, ...
  std::string compiler;      ///< e.g. "GNU 12.2.0"
};

const BuildInfo& build_info();

}  // namespace apfplan
