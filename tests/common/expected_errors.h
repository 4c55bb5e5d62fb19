#pragma once

// The expected.txt of a bad-input corpus (tests/bad_inputs/, tests/data/commonroad/bad/):
// shared by the loader tests and the tests that drive the binary.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace apfplan::testing {

/// One line of a bad-input corpus's expected.txt: the file, where the error points (a JSON
/// pointer or an XML element path) and a substring of the message, tab-separated; '#' lines
/// and empty ones are skipped.
struct ExpectedError {
  std::string file, where, substring;
};

inline std::vector<ExpectedError> read_expected_errors(const std::filesystem::path& expected_txt) {
  std::ifstream in(expected_txt);
  std::vector<ExpectedError> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    ExpectedError e;
    std::getline(fields, e.file, '\t');
    std::getline(fields, e.where, '\t');
    std::getline(fields, e.substring);
    out.push_back(e);
  }
  return out;
}

}  // namespace apfplan::testing
