#pragma once

// `apfplan benchmark`: every CommonRoad file of a folder (or a list) x guide lines,
// closed loop, judged as CommonRoad judges a solution (core/eval/solved.h), into one row per
// file and guide and a summary per guide. A file the importer refuses is a row with the
// refusal, not a failure. The files can be split into shards (as `apfplan sweep --shard`) whose
// records merge into the tables of the whole set.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/common/nan.h"
#include "core/common/result.h"
#include "core/eval/feasibility.h"
#include "core/eval/solved.h"
#include "core/experiment/tables.h"
#include "core/path/guide_line.h"
#include "core/sweep/sweep_spec.h"

namespace apfplan::benchmark {

/// The CommonRoad files of the inputs: each folder's *.xml files (any case; with `recursive`
/// also those below its subfolders), each file as given. Sorted by path, each path once. Errors
/// (one line): an input that does not exist, a file not ending in .xml, no file at all, two
/// files with the same stem (their run folders would clash).
Result<std::vector<std::string>> collect_files(const std::vector<std::string>& inputs,
                                               bool recursive);

/// The files of shard I/N of the sorted list: those whose position is I-1 modulo N, as
/// `apfplan sweep --shard` takes runs.
std::vector<std::string> shard_files(const std::vector<std::string>& files,
                                     const sweep::Shard& shard);

/// One file and guide: the import, and the evidence of the closed-loop run.
struct BenchmarkRow {
  std::string file;     ///< the path as collect_files gave it
  std::string guide;    ///< to_string(Guide)
  /// The importer's one-line error (or that of --set on this file's parameters); empty when
  /// the file was imported and the run made.
  std::string refusal;
  int import_warnings = 0;
  SolvedEvidence evidence;
  bool solved = false;  ///< solved(evidence); false for a refused file
  FeasibilityMetrics feasibility;  ///< the solution's (RunMetrics::solution)
  int collision_events = 0, at_fault_collisions = 0;
  int rear_contacts = 0;  ///< events of class rear (never at fault: the other closed from behind)
  double ttc_min_s = kNaN;
  int ok_cycles = 0, cycles = 0;
  std::map<std::string, int> non_ok_reasons;         ///< PlanReason name -> cycles, only those > 0
  double plan_median_ms = kNaN, plan_p99_ms = kNaN;  ///< over the run's cycles
  double wall_s = kNaN;                              ///< the run's wall time
  /// The run's first non-finite number (records or summary, as `apfplan stress` checks), empty
  /// when every number is finite.
  std::string non_finite;
  bool imported() const { return refusal.empty(); }
};

/// Progress of run_benchmark, reported after each finished run and each refused file.
struct BenchmarkProgress {
  std::size_t files_done = 0, files_total = 0;
  std::size_t runs_done = 0, runs_total = 0;  ///< a refused file's runs count as done
  std::size_t refused = 0;                    ///< files refused so far
  double elapsed_s = 0.0;
  /// When this report finishes a file: its rows (one per guide), else nullptr.
  const std::vector<BenchmarkRow>* file_rows = nullptr;
};

struct BenchmarkSpec {
  std::vector<std::string> files;      ///< CommonRoad files, in collect_files' order
  std::vector<Guide> guides;           ///< run on every file, in this order
  std::vector<std::string> overrides;  ///< --set KEY=VALUE on every file's parameters
  int jobs = 1;                        ///< worker threads; changes nothing but the times
  /// Not empty: each run writes ego.csv, obstacles.csv, summary.json and solution.xml into
  /// out/runs/<file stem>/<guide>/ (the scenario takes the file's stem as its name).
  std::filesystem::path out;
  /// Called serialised, from the workers.
  std::function<void(const BenchmarkProgress&)> progress;
};

/// What benchmark.json holds: enough to write the tables again and to merge shards.
struct BenchmarkRecord {
  std::vector<std::string> guides;
  std::vector<std::string> overrides;
  sweep::Shard shard;              ///< 1/1 for the whole set
  std::size_t files_total = 0;     ///< files of the whole set, before sharding
  std::vector<BenchmarkRow> rows;  ///< by file (sorted), then in the order of `guides`
};

struct BenchmarkResult {
  BenchmarkRecord record;
  Status written;            ///< the first run file that could not be written
  bool interrupted = false;  ///< SIGINT / SIGTERM: some runs did not start, rows incomplete
};

/// Runs every file with every guide on spec.jobs threads; each file is imported once, by
/// the first of its runs, and dropped after its last. record.shard and files_total are left
/// for the caller.
BenchmarkResult run_benchmark(const BenchmarkSpec& spec);

/// benchmark.csv (and the second table of benchmark.md): one row per file and guide.
Table files_table(const std::vector<BenchmarkRow>& rows);
/// benchmark_summary.csv (and the first table of benchmark.md): one row per guide.
Table guides_table(const BenchmarkRecord& record);
/// benchmark_reasons.csv / .md: one row per file, guide and reason of non-ok cycles.
Table reasons_table(const std::vector<BenchmarkRow>& rows);

/// The columns of files_table and guides_table that hold wall-clock times: the only ones
/// that may differ between two runs of the same files (another --jobs, another shard split).
bool is_timing_column(const std::string& column);

nlohmann::json record_to_json(const BenchmarkRecord& record);
/// Reads benchmark.json back; errors name `source` and the JSON pointer.
Result<BenchmarkRecord> record_from_json(const nlohmann::json& json, const std::string& source);

/// Writes DIR/benchmark.json, benchmark.md, benchmark.csv, benchmark_summary.csv and
/// benchmark_reasons.{csv,md}, each to a temporary name and renamed.
Status write_benchmark(const std::filesystem::path& dir, const BenchmarkRecord& record);

/// The records of shards of one benchmark (DIR/benchmark.json each) joined: the rows of every
/// file once (from the first record that has it), sorted as the unsharded run sorts them.
/// Errors (one line, naming the file): a missing or unreadable record, records of other
/// guides, overrides or shard counts. `notes` (optional) receives warnings: shards missing,
/// files found in several shards.
Result<BenchmarkRecord> merge_records(const std::vector<std::filesystem::path>& dirs,
                                      std::vector<std::string>* notes = nullptr);

}  // namespace apfplan::benchmark
