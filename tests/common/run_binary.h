#pragma once

// Running the built apfplan binary from a test (posix_spawn, stdout and stderr to files):
// shared by the cli, integration and sweep tests, with the scratch directories of files.h and
// the bad-input corpus lists of expected_errors.h.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "tests/common/expected_errors.h"
#include "tests/common/files.h"

extern char** environ;

namespace apfplan::testing {

namespace fs = std::filesystem;

inline const fs::path kSourceDir = APFPLAN_SOURCE_DIR;
inline const fs::path kBinary = APFPLAN_BINARY;

/// The lines of a text, without their '\n' (a last line without one counts; no empty line
/// after a final '\n').
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

struct RunResult {
  bool exited = false;  // normally, not by a signal
  int exit_code = -1;
  int signal = 0;
  std::string out, err;
};

// Starts argv[0] (looked up on PATH when it has no '/') with stdout and stderr sent to files
// (so that nothing is lost or interleaved), stdin from /dev/null, and this process's
// environment with the entries of env_extra ("K=V") put in; returns its pid, or -1 after a
// test failure.
inline pid_t spawn_process(const std::vector<std::string>& argv_in, const fs::path& out_path,
                           const fs::path& err_path,
                           const std::vector<std::string>& env_extra = {}) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> argv_storage = argv_in;
  std::vector<char*> argv;
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_storage;
  for (char** e = environ; *e != nullptr; ++e) env_storage.emplace_back(*e);
  for (const auto& kv : env_extra) {
    const std::string key = kv.substr(0, kv.find('=') + 1);
    std::erase_if(env_storage, [&](const std::string& e) { return e.starts_with(key); });
    env_storage.push_back(kv);
  }
  std::vector<char*> envp;
  for (auto& e : env_storage) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    ADD_FAILURE() << "cannot start " << argv_in[0] << ": " << std::strerror(rc);
    return -1;
  }
  return pid;
}

// The built binary with `args`, as spawn_process starts it.
inline pid_t spawn_apfplan(const std::vector<std::string>& args, const fs::path& out_path,
                           const fs::path& err_path) {
  std::vector<std::string> argv = {kBinary.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  return spawn_process(argv, out_path, err_path);
}

// Waits for a spawned process and collects its exit status and output.
inline RunResult wait_process(pid_t pid, const fs::path& out_path, const fs::path& err_path) {
  RunResult run;
  if (pid < 0) return run;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  run.exited = WIFEXITED(status);
  run.exit_code = run.exited ? WEXITSTATUS(status) : -1;
  run.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  run.out = slurp(out_path);
  run.err = slurp(err_path);
  return run;
}

// A process run to its end (spawn_process, then wait_process), its output in a scratch folder.
inline RunResult run_process(const std::vector<std::string>& argv,
                             const std::vector<std::string>& env_extra = {}) {
  const TempDir dir;
  const fs::path out_path = dir.path() / "stdout", err_path = dir.path() / "stderr";
  return wait_process(spawn_process(argv, out_path, err_path, env_extra), out_path, err_path);
}

inline RunResult run_apfplan(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {kBinary.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_process(argv);
}

}  // namespace apfplan::testing
