#pragma once

// Reading helpers shared by the sweep and tune file parsers (both strict JSON like scenario
// files, read with scenario_json::JsonReader, which throws InputError at a JSON pointer).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/file_io.h"
#include "core/common/result.h"
#include "core/params/registry.h"
#include "core/scenario/json_reader.h"
#include "core/sweep/sweep_spec.h"

namespace apfplan::sweep::spec_json {

/// "SOURCE: POINTER: MESSAGE", sanitised and capped like the scenario loader's errors.
Error make_error(std::string_view source, std::string_view pointer, std::string_view message);

/// 1-64 characters of [A-Za-z0-9_-] (it names files and appears in reports).
bool is_name(const std::string& text);

/// The required "name" of a sweep or tune file, checked with is_name.
std::string read_name(const scenario_json::JsonReader& root);

/// The "schema" key must be exactly `schema`.
void check_schema(const scenario_json::JsonReader& root, std::string_view schema);

/// A non-empty array of scenario paths or globs, relative to base_dir (see sweep_spec.h).
std::vector<ScenarioEntry> read_scenario_entries(const scenario_json::JsonReader& r,
                                                 const std::filesystem::path& base_dir);

/// A value of a registered parameter: a choice's name (its index is returned) or a number in
/// the registry's range (integral for integer parameters).
double read_param_value(const scenario_json::JsonReader& r, const ParamSpec& spec);

/// "linear" (default when absent) or "log" at key "scale" of r.
ValueScale read_scale(const scenario_json::JsonReader& r);

/// Position of a parameter in param_registry() (the order of columns and run ids).
std::size_t registry_index(const ParamSpec* spec);

/// Runs parse(text) and turns an InputError (or another exception) into a one-line error.
template <class T, class Parse>
Result<T> guarded(std::string_view source, std::string_view what, Parse parse) {
  try {
    return parse();
  } catch (const scenario_json::InputError& e) {
    return make_error(source, e.pointer, e.message);
  } catch (const std::bad_alloc&) {
    return make_error(source, "/", "out of memory while loading the " + std::string(what));
  } catch (const std::exception& e) {
    return make_error(source, "/", std::string("internal error while loading: ") + e.what());
  }
}

/// The shared body of parse_sweep and parse_tune: strict JSON, read(root) -> Spec, which
/// also records its source, sha256 and text; errors are one line (guarded).
template <class Spec, class Read>
Result<Spec> parse_spec(std::string_view text, std::string_view source, std::string_view what,
                        Read read) {
  return guarded<Spec>(source, what, [&] {
    const nlohmann::json document = scenario_json::parse_strict(text);
    Spec spec = read(scenario_json::JsonReader(document, "/"));
    spec.source_path = std::string(source);
    spec.sha256 = sha256_hex(text);
    spec.text = std::string(text);
    return spec;
  });
}

/// The shared body of load_sweep and load_tune: reads the file (at most kMaxSpecBytes) and
/// parses it with parse(text, source, its folder); an unreadable file is a one-line error.
template <class Spec, class Parse>
Result<Spec> load_spec(const std::filesystem::path& path, Parse parse) {
  const std::string source = path.string();
  auto text = read_file(path, kMaxSpecBytes);
  if (!text) {
    std::string reason = text.error().message;
    if (reason.starts_with(source + ": ")) reason.erase(0, source.size() + 2);
    return make_error(source, "/", reason);
  }
  return parse(*text, source, path.parent_path());
}

}  // namespace apfplan::sweep::spec_json
