#pragma once

// Helpers of the sweep tests: temporary folders and scenario files.

#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace apfplan::sweep::testing {

inline const std::filesystem::path kSourceDir = APFPLAN_SOURCE_DIR;

class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "apfplan_sweep_XXXXXX").string();
    path_ = ::mkdtemp(pattern.data());
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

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
