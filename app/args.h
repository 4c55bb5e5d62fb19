#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace apfplan::cli {

/// Exit codes of every command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  ///< the command ran but something failed (a run, a test)
inline constexpr int kExitUsage = 2;    ///< bad arguments or bad input files

/// The arguments of one command: --name VALUE options (some repeatable), --flag switches and
/// positional arguments. Unknown options are errors.
class Args {
 public:
  /// value_options take a value ("--out DIR" or "--out=DIR"); flags take none.
  Args(std::set<std::string> value_options, std::set<std::string> flags);

  /// false (with error()) on an unknown option or a missing value.
  bool parse(const std::vector<std::string>& argv);
  const std::string& error() const { return error_; }

  bool flag(const std::string& name) const { return flags_seen_.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;
  std::vector<std::string> values(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::set<std::string> value_options_, flags_;
  std::map<std::string, std::vector<std::string>> values_;
  std::set<std::string> flags_seen_;
  std::vector<std::string> positional_;
  std::string error_;
};

/// Splits "a,b,c" into its non-empty parts.
std::vector<std::string> split_list(const std::string& text);

}  // namespace apfplan::cli
