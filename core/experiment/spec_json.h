#pragma once

// Reading helpers shared by the sweep, tune and suite file parsers (strict JSON like scenario
// files, read with scenario_json::JsonReader, which throws InputError at a JSON pointer): the
// schema, the name, the one-line errors and the parse and load bodies. The readers of what
// only sweep and tune files hold (scenario entries, parameter values, scales) are in
// core/sweep/spec_json.h.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "core/common/file_io.h"
#include "core/common/result.h"
#include "core/scenario/json_reader.h"

namespace apfplan::sweep {

/// Sweep, tune and suite files larger than this are rejected before parsing.
inline constexpr std::size_t kMaxSpecBytes = 1u << 20;

}  // namespace apfplan::sweep

namespace apfplan::sweep::spec_json {

/// "SOURCE: POINTER: MESSAGE", sanitised and capped like the scenario loader's errors.
Error make_error(std::string_view source, std::string_view pointer, std::string_view message);

/// 1-64 characters of [A-Za-z0-9_-] (it names files and appears in reports).
bool is_name(const std::string& text);

/// The required "name" of a sweep, tune or suite file, checked with is_name.
std::string read_name(const scenario_json::JsonReader& root);

/// The "schema" key must be exactly `schema`.
void check_schema(const scenario_json::JsonReader& root, std::string_view schema);

/// The value at `key`, or at its older name `old_key`, read the same (issue 28: "guides" and
/// "guide" were "variants" and "variant"); none when neither is there; both is an error.
std::optional<scenario_json::JsonReader> optional_renamed(const scenario_json::JsonReader& root,
                                                          std::string_view key,
                                                          std::string_view old_key);
/// Likewise for a key that must be there ("missing required key 'KEY'" names the new one).
scenario_json::JsonReader required_renamed(const scenario_json::JsonReader& root,
                                           std::string_view key, std::string_view old_key);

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

/// The shared body of parse_sweep, parse_tune and parse_suite: strict JSON, read(root) -> Spec,
/// which also records its source, sha256 and text; errors are one line (guarded).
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

/// The shared body of load_sweep, load_tune and load_suite: reads the file (at most
/// kMaxSpecBytes) and parses it with parse(text, source, its folder); an unreadable file is a
/// one-line error.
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
