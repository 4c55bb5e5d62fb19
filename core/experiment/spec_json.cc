#include "core/experiment/spec_json.h"

#include <algorithm>

namespace apfplan::sweep::spec_json {

namespace sj = scenario_json;
using sj::JsonReader;

Error make_error(std::string_view source, std::string_view pointer, std::string_view message) {
  return Error{sj::sanitize(source, 4096) + ": " +
               sj::sanitize(std::string(pointer) + ": " + std::string(message), 300)};
}

bool is_name(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_' || c == '-';
  });
}

std::string read_name(const scenario_json::JsonReader& root) {
  const scenario_json::JsonReader name = root.required("name");
  std::string text = name.string();
  if (!is_name(text)) {
    name.fail("must be 1-64 characters of A-Z a-z 0-9 _ - (got " +
              scenario_json::describe(name.json()) + ")");
  }
  return text;
}

void check_schema(const JsonReader& root, std::string_view schema) {
  root.expect_object();
  const JsonReader r = root.required("schema");
  if (!r.is_string() || r.string() != schema) {
    r.fail("must be \"" + std::string(schema) + "\" (got " + sj::describe(r.json()) + ")");
  }
}

std::optional<JsonReader> optional_renamed(const JsonReader& root, std::string_view key,
                                           std::string_view old_key) {
  if (root.has(key) && root.has(old_key)) {
    root.fail_at(old_key, "is the older name of '" + std::string(key) + "': give one of them");
  }
  return root.optional(root.has(old_key) ? old_key : key);
}

JsonReader required_renamed(const JsonReader& root, std::string_view key,
                            std::string_view old_key) {
  if (auto value = optional_renamed(root, key, old_key)) return *value;
  return root.required(key);
}

}  // namespace apfplan::sweep::spec_json
