// benchmark.json (the rows at full precision), the files written from it, and the merge of
// shards' records.
#include <climits>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/benchmark/benchmark.h"
#include "core/common/file_io.h"
#include "core/common/json_number.h"
#include "core/scenario/json_reader.h"
#include "core/sweep/spec_json.h"

namespace apfplan::benchmark {

namespace fs = std::filesystem;
using scenario_json::JsonReader;

namespace {

constexpr const char* kFormat = "apfplan.benchmark/3";
constexpr const char* kRecordFile = "benchmark.json";
constexpr std::size_t kMaxRecordBytes = std::size_t{1} << 30;

/// Every plain field of a row with its key in benchmark.json, for writing (Row const) and
/// reading alike, so that the two directions cannot drift apart.
template <class Row, class Visit>
void visit_row_fields(Row& r, Visit&& visit) {
  visit("file", r.file);
  visit("guide", r.guide);
  visit("refusal", r.refusal);
  visit("import_warnings", r.import_warnings);
  visit("solved", r.solved);
  visit("goal_reached", r.evidence.goal_reached);
  visit("goal_reached_time_s", r.evidence.goal_reached_time);
  visit("goal_t_from_s", r.evidence.goal_t_from);
  visit("goal_t_to_s", r.evidence.goal_t_to);
  visit("solution_t_end_s", r.evidence.solution_t_end);
  visit("collision_steps", r.evidence.collision_steps);
  visit("drivable_area_share", r.evidence.drivable_area_share);
  visit("feasible", r.evidence.feasible);
  visit("collision_events", r.collision_events);
  visit("at_fault_collisions", r.at_fault_collisions);
  visit("rear_contacts", r.rear_contacts);
  visit("ttc_min_s", r.ttc_min_s);
  visit("ok_cycles", r.ok_cycles);
  visit("cycles", r.cycles);
  visit("plan_median_ms", r.plan_median_ms);
  visit("plan_p99_ms", r.plan_p99_ms);
  visit("wall_s", r.wall_s);
  visit("non_finite", r.non_finite);
}

/// The same for the feasibility object (its first violation apart: an object or null).
template <class Feasibility, class Visit>
void visit_feasibility_fields(Feasibility& f, Visit&& visit) {
  visit("checked", f.checked);
  visit("feasible", f.feasible);
  visit("violating_steps", f.violating_steps);
}

template <class T>
nlohmann::json json_value(const T& v) {
  return v;
}
nlohmann::json json_value(double v) { return json_number(v); }  // NaN (undefined) is null

nlohmann::json row_json(const BenchmarkRow& r) {
  nlohmann::json j, feasibility;
  const auto put = [](nlohmann::json& into) {
    return [&into](const char* key, const auto& value) { into[key] = json_value(value); };
  };
  visit_row_fields(r, put(j));
  visit_feasibility_fields(r.feasibility, put(feasibility));
  const auto& first = r.feasibility.first;
  feasibility["first"] = first ? nlohmann::json{{"t_s", first->t},
                                                {"what", first->what},
                                                {"value", first->value},
                                                {"limit", first->limit}}
                               : nlohmann::json();
  j["feasibility"] = feasibility;
  j["non_ok_reasons"] = r.non_ok_reasons;
  return j;
}

// ---- reading back: every complaint at its JSON pointer (JsonReader throws InputError)

void read(const JsonReader& r, std::string_view key, std::string& out) {
  out = r.required_string(key);
}
void read(const JsonReader& r, std::string_view key, int& out) {
  out = r.required_integer(key, 0, INT_MAX);
}
void read(const JsonReader& r, std::string_view key, double& out) {
  const JsonReader v = r.required(key);
  out = v.json().is_null() ? kNaN : v.finite_number();
}
void read(const JsonReader& r, std::string_view key, bool& out) {
  const JsonReader v = r.required(key);
  if (!v.json().is_boolean()) {
    v.fail("expected true or false (got " + scenario_json::describe(v.json()) + ")");
  }
  out = v.json().get<bool>();
}

std::vector<std::string> strings(const JsonReader& r, std::string_view key) {
  const JsonReader list = r.required(key);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < list.size(); ++i) out.push_back(list.element(i).string());
  return out;
}

BenchmarkRow read_row(const JsonReader& r) {
  BenchmarkRow row;
  const auto get = [](const JsonReader& from) {
    return [&from](const char* key, auto& value) { read(from, key, value); };
  };
  visit_row_fields(row, get(r));
  const JsonReader feasibility = r.required("feasibility");
  visit_feasibility_fields(row.feasibility, get(feasibility));
  if (const JsonReader first = feasibility.required("first"); !first.json().is_null()) {
    FeasibilityViolation v;
    read(first, "t_s", v.t);
    read(first, "what", v.what);
    read(first, "value", v.value);
    read(first, "limit", v.limit);
    row.feasibility.first = v;
  }
  const JsonReader reasons = r.required("non_ok_reasons");
  reasons.expect_object();
  for (const std::string& k : reasons.keys()) read(reasons, k, row.non_ok_reasons[k]);
  return row;
}

BenchmarkRecord read_record(const JsonReader& root) {
  root.expect_object();
  if (const std::string format = root.required_string("format"); format != kFormat) {
    // apfplan.benchmark/1 said "variant(s)" where /2 says "guide(s)" (issue 28); /3 judges a
    // solution up to the goal (reading 59) and adds solution_t_end_s.
    root.required("format").fail(std::string("expected \"") + kFormat + "\" (got \"" + format +
                                 "\"; a shard of another apfplan version: run it again)");
  }
  BenchmarkRecord record;
  record.guides = strings(root, "guides");
  record.overrides = strings(root, "overrides");
  const JsonReader shard = root.required("shard");
  record.shard.count = static_cast<std::size_t>(shard.required_integer("count", 1, INT_MAX));
  record.shard.index = static_cast<std::size_t>(
      shard.required_integer("index", 1, static_cast<int>(record.shard.count)));
  int files_total = 0;
  read(root, "files_total", files_total);
  record.files_total = static_cast<std::size_t>(files_total);
  const JsonReader rows = root.required("rows");
  for (std::size_t i = 0; i < rows.size(); ++i) record.rows.push_back(read_row(rows.element(i)));
  return record;
}

Result<BenchmarkRecord> read_record_file(const fs::path& dir) {
  const fs::path path = fs::is_regular_file(dir) ? dir : dir / kRecordFile;
  auto text = read_file(path, kMaxRecordBytes);
  if (!text) return text.error();
  return sweep::spec_json::guarded<BenchmarkRecord>(path.string(), "benchmark record", [&] {
    const nlohmann::json document = scenario_json::parse_strict(*text);
    return read_record(JsonReader(document, "/"));
  });
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "none" : out;
}

/// Table::markdown with '|' in cells escaped (a refusal may hold one).
std::string markdown(Table t) {
  for (auto& row : t.rows) {
    for (std::string& cell : row) {
      for (std::size_t at = cell.find('|'); at != std::string::npos; at = cell.find('|', at + 2)) {
        cell.insert(at, "\\");
      }
    }
  }
  return t.markdown();
}

std::string benchmark_markdown(const BenchmarkRecord& record) {
  std::size_t files = 0;
  for (std::size_t i = 0; i < record.rows.size(); ++i) {
    files += i == 0 || record.rows[i].file != record.rows[i - 1].file;
  }
  std::string out = "# CommonRoad benchmark\n\n" + std::to_string(files) + " file(s)";
  if (record.shard.count > 1) {
    out += " (shard " + std::to_string(record.shard.index) + "/" +
           std::to_string(record.shard.count) + " of " + std::to_string(record.files_total) + ")";
  }
  out += "; guides " + join(record.guides) + "; overrides " + join(record.overrides) +
         "; adaptive sampling. Reasons of the non-ok cycles: benchmark_reasons.md.\n\n";
  return out + markdown(guides_table(record)) + "\n" + markdown(files_table(record.rows));
}

}  // namespace

nlohmann::json record_to_json(const BenchmarkRecord& record) {
  nlohmann::json rows = nlohmann::json::array();
  for (const BenchmarkRow& r : record.rows) rows.push_back(row_json(r));
  return {{"format", kFormat},
          {"guides", record.guides},
          {"overrides", record.overrides},
          {"shard", {{"index", record.shard.index}, {"count", record.shard.count}}},
          {"files_total", record.files_total},
          {"rows", rows}};
}

Result<BenchmarkRecord> record_from_json(const nlohmann::json& json, const std::string& source) {
  return sweep::spec_json::guarded<BenchmarkRecord>(
      source, "benchmark record", [&] { return read_record(JsonReader(json, "/")); });
}

Status write_benchmark(const fs::path& dir, const BenchmarkRecord& record) {
  const Table reasons = reasons_table(record.rows);
  const std::pair<std::string, std::string> files[] = {
      {kRecordFile, record_to_json(record).dump(2) + "\n"},
      {"benchmark.md", benchmark_markdown(record)},
      {"benchmark.csv", files_table(record.rows).csv()},
      {"benchmark_summary.csv", guides_table(record).csv()},
      {"benchmark_reasons.csv", reasons.csv()},
      {"benchmark_reasons.md", markdown(reasons)}};
  for (const auto& [name, text] : files) {
    if (Status st = write_file_atomic(dir / name, text); !st) return st;
  }
  return Status::Ok();
}

namespace {

Status check_same(const BenchmarkRecord& a, const BenchmarkRecord& b, const std::string& a_name,
                  const std::string& b_name) {
  auto differs = [&](const std::string& what, const std::string& x, const std::string& y) {
    return Error{b_name + ": " + what + " " + y + ", but " + x + " in " + a_name +
                 " (not shards of one benchmark)"};
  };
  if (a.guides != b.guides) return differs("guides", join(a.guides), join(b.guides));
  if (a.overrides != b.overrides) return differs("overrides", join(a.overrides), join(b.overrides));
  if (a.shard.count != b.shard.count || a.files_total != b.files_total) {
    return differs("shards of",
                   std::to_string(a.files_total) + " files / " + std::to_string(a.shard.count),
                   std::to_string(b.files_total) + " files / " + std::to_string(b.shard.count));
  }
  return Status::Ok();
}

}  // namespace

Result<BenchmarkRecord> merge_records(const std::vector<fs::path>& dirs,
                                      std::vector<std::string>* notes) {
  if (dirs.empty()) return Error{"no shard to merge"};
  BenchmarkRecord merged;
  std::map<std::string, std::vector<BenchmarkRow>> by_file;  // sorted as collect_files sorts
  std::set<std::size_t> shards;
  std::size_t duplicates = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    auto record = read_record_file(dirs[i]);
    if (!record) return record.error();
    if (i == 0) merged = *record;
    if (Status st = check_same(merged, *record, dirs.front().string(), dirs[i].string()); !st) {
      return st.error();
    }
    shards.insert(record->shard.index);
    std::map<std::string, std::vector<BenchmarkRow>> mine;
    for (BenchmarkRow& r : record->rows) mine[r.file].push_back(std::move(r));
    for (auto& [file, rows] : mine) {
      const bool fresh = by_file.emplace(file, std::move(rows)).second;
      duplicates += fresh ? 0 : 1;
    }
  }
  merged.rows.clear();
  for (auto& [file, rows] : by_file) {
    for (BenchmarkRow& r : rows) merged.rows.push_back(std::move(r));
  }
  if (notes && shards.size() < merged.shard.count) {
    notes->push_back("merged " + std::to_string(shards.size()) + " of " +
                     std::to_string(merged.shard.count) +
                     " shards: " + std::to_string(by_file.size()) + " of " +
                     std::to_string(merged.files_total) + " files");
  }
  if (notes && duplicates > 0) {
    notes->push_back(std::to_string(duplicates) +
                     " file(s) found in more than one shard, kept from the first");
  }
  merged.shard = {};
  return merged;
}

}  // namespace apfplan::benchmark
