#include "core/scenario/json_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace apfplan::scenario_json {

namespace {

using nlohmann::json;

// Where the parser is in the document, kept up to date from nlohmann's parse events so that
// a syntax error can name the value it broke in, and duplicate keys (which nlohmann resolves
// silently by keeping the last) can be caught.
class PointerTracker {
 public:
  void on_event(json::parse_event_t event, const json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        begin_child();
        if (frames_.size() >= static_cast<std::size_t>(kMaxDepth)) {
          throw InputError{pointer(), "nesting deeper than " + std::to_string(kMaxDepth) +
                                          " levels of objects and arrays"};
        }
        frames_.push_back(Frame{event == json::parse_event_t::object_start, {}, {}, 0});
        break;
      case json::parse_event_t::key: {
        Frame& top = frames_.back();
        const auto& key = parsed.get_ref<const std::string&>();
        top.token = key;
        if (!top.keys.insert(key).second) {
          throw InputError{pointer(), "duplicate key '" + key + "' (each key may appear once)"};
        }
        break;
      }
      case json::parse_event_t::value:
        begin_child();
        end_child();
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        end_child();
        break;
    }
  }

  /// The pointer of the value being parsed (the innermost open container, or its current
  /// member or element).
  std::string pointer() const {
    std::string out;
    for (const Frame& frame : frames_) {
      if (!frame.token) break;
      out = append_pointer(out, *frame.token);
    }
    return out.empty() ? "/" : out;
  }

 private:
  struct Frame {
    bool is_object = false;
    std::set<std::string> keys;        // objects: keys seen so far
    std::optional<std::string> token;  // the member or element being parsed, if any
    std::size_t next_index = 0;        // arrays: index of the next element
  };

  void begin_child() {
    if (frames_.empty()) return;
    Frame& top = frames_.back();
    if (!top.is_object) top.token = std::to_string(top.next_index++);
  }
  void end_child() {
    if (!frames_.empty()) frames_.back().token.reset();
  }

  std::vector<Frame> frames_;
};

// Control characters outside JSON's whitespace cannot appear in JSON text, not even inside
// strings; finding one means the file is not text.
void reject_binary(std::string_view text) {
  std::size_t line = 1, column = 1;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 && c != '\n' && c != '\r' && c != '\t') {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", byte);
      throw InputError{"/", "binary data, expected JSON text (byte " + std::string(hex) +
                                " at line " + std::to_string(line) + ", column " +
                                std::to_string(column) + ")"};
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
}

// "[json.exception.parse_error.101] parse error at line 3, column 7: syntax error ..." ->
// "line 3, column 7: syntax error ...".
std::string strip_exception_prefix(std::string_view what) {
  if (const auto at = what.find("parse error at "); at != std::string_view::npos) {
    return std::string(what.substr(at + 15));
  }
  if (const auto close = what.find("] ");
      what.starts_with("[json.exception.") && close != std::string_view::npos) {
    return std::string(what.substr(close + 2));
  }
  return std::string(what);
}

std::string unit_suffix(std::string_view unit) {
  return unit.empty() || unit == "1" ? "" : " " + std::string(unit);
}

std::string join(const std::vector<std::string_view>& names, std::string_view separator) {
  std::string out;
  for (const auto& name : names) {
    if (!out.empty()) out += separator;
    out += name;
  }
  return out;
}

}  // namespace

json parse_strict(std::string_view text) {
  if (std::all_of(text.begin(), text.end(),
                  [](char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; })) {
    throw InputError{"/", "empty file, expected a JSON object"};
  }
  reject_binary(text);
  PointerTracker tracker;
  try {
    return json::parse(text.begin(), text.end(),
                       [&tracker](int /*depth*/, json::parse_event_t event, json& parsed) {
                         tracker.on_event(event, parsed);
                         return true;
                       });
  } catch (const json::parse_error& e) {
    throw InputError{tracker.pointer(), "invalid JSON at " + strip_exception_prefix(e.what())};
  } catch (const json::out_of_range& e) {
    // The only out_of_range of the parser: a number beyond the range of a double (1e400).
    throw InputError{tracker.pointer(), "number out of range, expected a finite number (" +
                                            strip_exception_prefix(e.what()) + ")"};
  } catch (const json::exception& e) {
    throw InputError{tracker.pointer(), "invalid JSON: " + strip_exception_prefix(e.what())};
  }
}

std::string escape_pointer_token(std::string_view token) {
  std::string out;
  out.reserve(token.size());
  for (const char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string append_pointer(const std::string& pointer, std::string_view token) {
  const std::string base = pointer == "/" ? "" : pointer;
  return base + "/" + escape_pointer_token(token);
}

std::string format_number(double value) {
  std::ostringstream os;
  os.precision(12);
  os << value;
  return os.str();
}

std::string describe(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      return sanitize(value.dump(), 40);
    case json::value_t::number_float:
      return format_number(value.get<double>());
    case json::value_t::string:
      return "string \"" + sanitize(value.get_ref<const std::string&>(), 40) + "\"";
    case json::value_t::array:
      return "array";
    case json::value_t::object:
      return "object";
    case json::value_t::binary:
    case json::value_t::discarded:
      break;
  }
  return "invalid value";
}

std::string sanitize(std::string_view text, std::size_t max_chars) {
  std::string out;
  out.reserve(std::min(text.size(), max_chars));
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\n' || c == '\r' || c == '\t') {
      out += ' ';
    } else if (byte < 0x20 || byte > 0x7E) {
      out += '?';
    } else {
      out += c;
    }
  }
  if (out.size() > max_chars) {
    out.resize(max_chars > 3 ? max_chars - 3 : 0);
    out += "...";
  }
  return out;
}

// ---- JsonReader

void JsonReader::fail(std::string message) const { throw InputError{pointer_, std::move(message)}; }

void JsonReader::fail_at(std::string_view key, std::string message) const {
  throw InputError{append_pointer(pointer_, key), std::move(message)};
}

void JsonReader::expect_object() const {
  if (!value_->is_object()) fail("must be an object (got " + describe(*value_) + ")");
}

void JsonReader::expect_array() const {
  if (!value_->is_array()) fail("must be an array (got " + describe(*value_) + ")");
}

double JsonReader::finite_number() const {
  if (!value_->is_number()) fail("must be a number (got " + describe(*value_) + ")");
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("must be a finite number (got " + describe(*value_) + ")");
  return v;
}

double JsonReader::number(const Bound& bound) const {
  const double v = finite_number();
  const std::string unit = unit_suffix(bound.unit);
  if (bound.lo_open ? !(v > bound.lo) : !(v >= bound.lo)) {
    fail(std::string("must be ") + (bound.lo_open ? "> " : ">= ") + format_number(bound.lo) + unit +
         " (got " + format_number(v) + ")");
  }
  if (bound.hi_open ? !(v < bound.hi) : !(v <= bound.hi)) {
    fail(std::string("must be ") + (bound.hi_open ? "< " : "<= ") + format_number(bound.hi) + unit +
         " (got " + format_number(v) + ")");
  }
  return v;
}

int JsonReader::integer(int lo, int hi) const {
  if (!value_->is_number()) fail("must be an integer (got " + describe(*value_) + ")");
  const double v = value_->get<double>();
  if (!std::isfinite(v) || std::floor(v) != v) {
    fail("must be an integer (got " + describe(*value_) + ")");
  }
  if (v < lo) fail("must be >= " + std::to_string(lo) + " (got " + describe(*value_) + ")");
  if (v > hi) fail("must be <= " + std::to_string(hi) + " (got " + describe(*value_) + ")");
  return static_cast<int>(v);
}

std::string JsonReader::string() const {
  if (!value_->is_string()) fail("must be a string (got " + describe(*value_) + ")");
  return value_->get<std::string>();
}

void JsonReader::check_keys(std::initializer_list<std::string_view> allowed) const {
  check_keys(std::vector<std::string_view>(allowed));
}

void JsonReader::check_keys(const std::vector<std::string_view>& allowed) const {
  expect_object();
  for (const auto& item : value_->items()) {
    if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
      fail_at(item.key(), "unknown key (expected one of " + join(allowed, ", ") + ")");
    }
  }
}

bool JsonReader::has(std::string_view key) const {
  expect_object();
  return value_->contains(key);
}

JsonReader JsonReader::required(std::string_view key) const {
  expect_object();
  const auto it = value_->find(key);
  if (it == value_->end()) fail("missing required key '" + std::string(key) + "'");
  return JsonReader(*it, append_pointer(pointer_, key));
}

std::optional<JsonReader> JsonReader::optional(std::string_view key) const {
  expect_object();
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonReader(*it, append_pointer(pointer_, key));
}

std::vector<std::string> JsonReader::keys() const {
  expect_object();
  std::vector<std::string> out;
  for (const auto& item : value_->items()) out.push_back(item.key());
  return out;
}

double JsonReader::optional_number(std::string_view key, const Bound& bound,
                                   double fallback) const {
  const auto child = optional(key);
  return child ? child->number(bound) : fallback;
}

std::string JsonReader::optional_string(std::string_view key, std::string fallback) const {
  const auto child = optional(key);
  return child ? child->string() : std::move(fallback);
}

std::size_t JsonReader::required_choice(std::string_view key,
                                        const std::vector<std::string_view>& names) const {
  const JsonReader child = required(key);
  const std::string expected = "must be one of " + join(names, " | ");
  if (!child.is_string()) child.fail(expected + " (got " + describe(child.json()) + ")");
  const auto& text = child.json().get_ref<const std::string&>();
  const auto it = std::find(names.begin(), names.end(), text);
  if (it == names.end()) child.fail(expected + " (got " + describe(child.json()) + ")");
  return static_cast<std::size_t>(it - names.begin());
}

std::size_t JsonReader::size() const {
  expect_array();
  return value_->size();
}

JsonReader JsonReader::element(std::size_t index) const {
  expect_array();
  return JsonReader(value_->at(index), append_pointer(pointer_, std::to_string(index)));
}

}  // namespace apfplan::scenario_json
