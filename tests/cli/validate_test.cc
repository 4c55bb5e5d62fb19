// Runs the built apfplan binary (APFPLAN_BINARY) as a user would: `apfplan validate` on the
// bad-input corpus (tests/bad_inputs/expected.txt) and on the shipped scenarios, and the
// top-level options.
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../common/run_binary.h"

namespace {

namespace fs = std::filesystem;

using apfplan::testing::kBinary;
using apfplan::testing::kSourceDir;
using apfplan::testing::run_apfplan;
using apfplan::testing::RunResult;
using apfplan::testing::slurp;
using apfplan::testing::TempDir;
const fs::path kCorpus = kSourceDir / "tests" / "bad_inputs";

using apfplan::testing::lines_of;

bool printable(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return c >= 0x20 && c <= 0x7E; });
}

std::vector<apfplan::testing::ExpectedError> corpus_expectations() {
  return apfplan::testing::read_expected_errors(kCorpus / "expected.txt");
}

// The contract of `apfplan validate BAD_FILE`: exit 2, no crash, nothing on stdout, exactly
// one printable line on stderr that starts with the path and carries a JSON pointer. Returns
// that line ("" when the contract is broken).
std::string expect_one_line_rejection(const fs::path& path) {
  const RunResult run = run_apfplan({"validate", path.string()});
  EXPECT_TRUE(run.exited) << path << " killed by signal " << run.signal;
  EXPECT_EQ(run.exit_code, 2) << path;
  EXPECT_EQ(run.out, "") << path;
  const auto lines = lines_of(run.err);
  EXPECT_EQ(lines.size(), 1u) << path << "\n" << run.err;
  if (lines.size() != 1 || run.err.back() != '\n') return "";
  const std::string& line = lines.front();
  EXPECT_TRUE(printable(line)) << line;
  EXPECT_EQ(line.rfind(path.string() + ": /", 0), 0u) << line;
  return line;
}

void expect_rejected(const fs::path& path, const std::string& pointer,
                     const std::string& substring) {
  const std::string line = expect_one_line_rejection(path);
  const std::string head = path.string() + ": " + pointer + ": ";
  EXPECT_EQ(line.rfind(head, 0), 0u) << "expected " << head << "\n  got " << line;
  EXPECT_NE(line.find(substring, head.size()), std::string::npos)
      << "expected '" << substring << "' in\n  " << line;
}

TEST(CliValidate, EveryBadInputIsRejectedWithItsOneLineError) {
  const auto manifest = corpus_expectations();
  ASSERT_GE(manifest.size(), 30u);
  for (const auto& e : manifest) expect_rejected(kCorpus / e.file, e.where, e.substring);
}

TEST(CliValidate, FilesOfTheCorpusWithoutAManifestLineAreRejectedToo) {
  // A file added without its line in expected.txt (the scenario tests flag those) still has
  // to give the contract's one line.
  std::set<std::string> listed;
  for (const auto& e : corpus_expectations()) listed.insert(e.file);
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    const std::string name = entry.path().filename().string();
    if (name == "README.md" || name == "expected.txt" || name == "generate.py") continue;
    if (listed.count(name) == 0) expect_one_line_rejection(entry.path());
  }
}

TEST(CliValidate, TenMegabyteFileIsRejectedBeforeParsing) {
  const TempDir dir;
  const fs::path big = dir.path() / "ten_megabytes.json";
  {
    std::ofstream out(big, std::ios::binary);
    out << "{\"schema\": \"apfplan.scenario/1\", \"description\": \"";
    out << std::string(10u << 20, 'x') << "\"}";
  }
  expect_rejected(big, "/", "bytes, more than the");
}

TEST(CliValidate, MissingFileIsRejected) {
  const TempDir dir;
  expect_rejected(dir.path() / "missing.json", "/", "cannot read");
}

TEST(CliValidate, ManyFilesGiveOneLinePerBadFile) {
  const auto manifest = corpus_expectations();
  std::vector<std::string> args = {"validate",
                                   (kSourceDir / "scenarios" / "s_curve.json").string()};
  for (const auto& e : manifest) args.push_back((kCorpus / e.file).string());
  const RunResult run = run_apfplan(args);
  EXPECT_TRUE(run.exited);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "ok s_curve\n");
  const auto lines = lines_of(run.err);
  ASSERT_EQ(lines.size(), manifest.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i].rfind((kCorpus / manifest[i].file).string() + ": /", 0), 0u) << lines[i];
  }
}

TEST(CliValidate, EveryShippedScenarioIsValid) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kSourceDir / "scenarios")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 4u);
  std::vector<std::string> args = {"validate"};
  std::string expected_out;
  for (const auto& file : files) {
    args.push_back(file.string());
    const auto doc = nlohmann::json::parse(slurp(file));
    expected_out += "ok " + doc.at("name").get<std::string>() + "\n";
  }
  const RunResult run = run_apfplan(args);
  EXPECT_TRUE(run.exited);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  EXPECT_EQ(run.out, expected_out);
}

TEST(CliValidate, NoFileIsAUsageError) {
  const RunResult run = run_apfplan({"validate"});
  EXPECT_TRUE(run.exited);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(lines_of(run.err).size(), 1u);
}

TEST(CliTopLevel, HelpAndVersionExitZero) {
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"--help"}, {"validate", "--help"}, {"--version"}}) {
    const RunResult run = run_apfplan(args);
    EXPECT_TRUE(run.exited) << args.front();
    EXPECT_EQ(run.exit_code, 0) << args.front();
    EXPECT_FALSE(run.out.empty()) << args.front();
    EXPECT_EQ(run.err, "") << args.front();
  }
  EXPECT_NE(run_apfplan({"--help"}).out.find("validate"), std::string::npos);
  EXPECT_EQ(run_apfplan({"validate", "--help"}).out.rfind("usage: apfplan validate", 0), 0u);
  EXPECT_EQ(run_apfplan({"--version"}).out.rfind("apfplan ", 0), 0u);
}

TEST(CliTopLevel, UnknownCommandExitsTwo) {
  const RunResult run = run_apfplan({"frobnicate"});
  EXPECT_TRUE(run.exited);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "");
  EXPECT_EQ(lines_of(run.err).size(), 1u);
  EXPECT_NE(run.err.find("frobnicate"), std::string::npos);
}

}  // namespace
