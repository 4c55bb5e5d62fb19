#include "core/sweep/spec_json.h"

#include <glob.h>

#include <algorithm>
#include <set>

namespace apfplan::sweep::spec_json {

namespace sj = scenario_json;
using sj::JsonReader;

namespace {

bool is_glob(std::string_view s) { return s.find_first_of("*?[") != std::string_view::npos; }

std::string choice_names(const ParamSpec& spec) {
  std::string out;
  for (const auto& c : spec.choices) out += (out.empty() ? "" : " | ") + std::string(c);
  return out;
}

}  // namespace

std::size_t registry_index(const ParamSpec* spec) {
  return static_cast<std::size_t>(spec - param_registry().data());
}

std::vector<ScenarioEntry> read_scenario_entries(const JsonReader& r,
                                                 const std::filesystem::path& base_dir) {
  if (r.size() == 0) r.fail("must list at least one scenario file");
  std::vector<ScenarioEntry> out;
  std::set<std::filesystem::path> seen;
  auto add = [&](const std::filesystem::path& path, std::size_t entry) {
    const auto key = std::filesystem::absolute(path).lexically_normal();
    if (seen.insert(key).second) out.push_back({path, entry});
  };
  for (std::size_t i = 0; i < r.size(); ++i) {
    const JsonReader e = r.element(i);
    const std::string text = e.string();
    if (text.empty()) e.fail("must be a scenario file path or glob (got an empty string)");
    const std::filesystem::path path = base_dir / text;
    if (!is_glob(text)) {
      add(path, i);
      continue;
    }
    glob_t matches{};
    const int rc = ::glob(path.c_str(), 0, nullptr, &matches);
    std::vector<std::string> files;
    for (std::size_t k = 0; rc == 0 && k < matches.gl_pathc; ++k) {
      std::error_code ec;
      if (std::filesystem::is_regular_file(matches.gl_pathv[k], ec)) {
        files.emplace_back(matches.gl_pathv[k]);
      }
    }
    ::globfree(&matches);
    if (files.empty()) e.fail("no file matches '" + sj::sanitize(path.string(), 200) + "'");
    std::sort(files.begin(), files.end());
    for (const auto& f : files) add(f, i);
  }
  return out;
}

double read_param_value(const JsonReader& r, const ParamSpec& spec) {
  if (spec.type == ParamType::kChoice) {
    if (r.is_string()) {
      const std::string text = r.string();
      const auto it = std::find(spec.choices.begin(), spec.choices.end(), text);
      if (it != spec.choices.end()) return static_cast<double>(it - spec.choices.begin());
    }
    r.fail("must be one of " + choice_names(spec) + " (got " + sj::describe(r.json()) + ")");
  }
  const double v = r.finite_number();
  Params scratch = default_params();
  if (const Status st = set_param(scratch, spec.name, v); !st) {
    // set_param's message starts with the parameter's name; the pointer says it already.
    std::string message = st.error().message;
    const std::string prefix = std::string(spec.name) + ": ";
    if (message.starts_with(prefix)) message.erase(0, prefix.size());
    r.fail(message);
  }
  return v;
}

ValueScale read_scale(const JsonReader& r) {
  if (!r.has("scale")) return ValueScale::kLinear;
  return r.required_choice("scale", {"linear", "log"}) == 0 ? ValueScale::kLinear
                                                             : ValueScale::kLog;
}

}  // namespace apfplan::sweep::spec_json
