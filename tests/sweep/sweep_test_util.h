#pragma once

// Helpers of the sweep tests: scenario files (temporary folders and slurp from
// tests/common/files.h).

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/common/files.h"

namespace apfplan::sweep::testing {

inline const std::filesystem::path kSourceDir = APFPLAN_SOURCE_DIR;

using apfplan::testing::slurp;
using apfplan::testing::TempDir;

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

/// scenarios/paper_static.json renamed (so that its content differs) and shortened to
/// `duration_s`, written to `path`.
inline void write_scenario(const std::filesystem::path& path, const std::string& name,
                           double duration_s = 20.0) {
  auto doc = nlohmann::json::parse(slurp(kSourceDir / "scenarios" / "paper_static.json"));
  doc["name"] = name;
  doc["simulation"]["duration"] = duration_s;
  write_text(path, doc.dump(2));
}

}  // namespace apfplan::sweep::testing
