#include "app/args.h"

namespace apfplan::cli {

namespace {

// An option's older name, read as its current one (issue 28: `guide` names the guide-line
// choice everywhere; scripts that say --variants or --variant keep working).
std::string current_name(const std::string& name) {
  if (name == "variants") return "guides";
  if (name == "variant") return "guide";
  return name;
}

}  // namespace

Args::Args(std::set<std::string> value_options, std::set<std::string> flags)
    : value_options_(std::move(value_options)), flags_(std::move(flags)) {
  flags_.insert("help");
}

bool Args::parse(const std::vector<std::string>& argv) {
  bool only_positional = false;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& arg = argv[i];
    if (only_positional || arg.size() < 2 || arg.rfind("--", 0) != 0) {
      if (!only_positional && arg == "-h") {
        flags_seen_.insert("help");
        continue;
      }
      if (!only_positional && arg.size() > 1 && arg[0] == '-') {
        error_ = "unknown option '" + arg + "'";
        return false;
      }
      positional_.push_back(arg);
      continue;
    }
    if (arg == "--") {
      only_positional = true;
      continue;
    }
    std::string name = arg.substr(2), value;
    const auto eq = name.find('=');
    const bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (const std::string c = current_name(name); value_options_.count(c)) name = c;
    if (flags_.count(name)) {
      if (inline_value) {
        error_ = "option --" + name + " takes no value";
        return false;
      }
      flags_seen_.insert(name);
    } else if (value_options_.count(name)) {
      if (!inline_value) {
        if (i + 1 >= argv.size()) {
          error_ = "option --" + name + " needs a value";
          return false;
        }
        value = argv[++i];
      }
      values_[name].push_back(value);
    } else {
      error_ = "unknown option '--" + name + "'";
      return false;
    }
  }
  return true;
}

std::optional<std::string> Args::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Args::values(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::string part;
  for (const char c : text) {
    if (c == ',') {
      if (!part.empty()) out.push_back(part);
      part.clear();
    } else {
      part.push_back(c);
    }
  }
  if (!part.empty()) out.push_back(part);
  return out;
}

}  // namespace apfplan::cli
