#pragma once

// The results database of a sweep or tune: DIR/sweep.sqlite (SQLite 3).
//
//   sweep(key TEXT PRIMARY KEY, value TEXT)     what the database holds: format
//       ("apfplan.sweepdb/2"), kind (sweep | tune), name, source (the sweep file's path),
//       sha256 (of its bytes), spec (its text), run_count (runs of the whole expansion),
//       parameters (JSON list of the swept parameters), created_utc, apfplan_version,
//       git_revision
//   runs(run_id TEXT PRIMARY KEY, run_index INTEGER, scenario TEXT, scenario_sha256 TEXT,
//        guide TEXT, sampling TEXT, seed INTEGER, "<param>" ... one column per swept
//        parameter named after it (REAL; INTEGER for integer, TEXT for choice parameters),
//        status TEXT (ok | collision | error), error TEXT, wall_s REAL, finished_utc TEXT)
//   metrics(run_id TEXT, metric TEXT, value REAL, PRIMARY KEY (run_id, metric))
//       long format, one row per run and summary metric (flatten_metrics; NULL for NaN):
//       the set of metrics varies with the scenario's obstacles, and a long table needs no
//       schema change when the evaluation layer adds one.
//
// Durability: WAL journal, synchronous=FULL and one transaction per run (its runs row and
// all its metrics rows), so a run is in the file entirely or not at all; kill -9 or a power
// cut loses at most the runs not yet committed and cannot corrupt the file (SQLite's WAL
// recovery). FULL rather than NORMAL: NORMAL already survives a killed process, but FULL
// also survives a power cut of a cluster node, and one fsync per run costs nothing next to a
// run's simulation (a second or so).
//
// Locking: every connection uses locking_mode=EXCLUSIVE. The first write takes a lock held
// until the connection closes, so a second process opening the same database is refused
// ("in use by another process") instead of interleaving; and with an exclusive lock SQLite
// keeps the WAL index in memory rather than in a shared-memory file, so the database also
// works on network file systems (one writer per file: one shard per DIR).

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/common/result.h"
#include "core/params/registry.h"
#include "core/sweep/run_record.h"

struct sqlite3;

namespace apfplan::sweep {

inline constexpr std::string_view kDbFormat = "apfplan.sweepdb/2";
inline constexpr std::string_view kDbFileName = "sweep.sqlite";

/// DIR/sweep.sqlite when `path` is an existing directory, else `path` itself.
std::filesystem::path database_path(const std::filesystem::path& path);

/// The rows of the sweep table that identify what a database holds.
struct DbInfo {
  std::string kind;  ///< "sweep" or "tune"
  std::string name;
  std::string source;
  std::string sha256;
  std::string spec_text;
  std::size_t run_count = 0;
  nlohmann::json parameters = nlohmann::json::array();
};

/// The swept parameters as stored in DbInfo::parameters: [{"name", "unit", "type"}, ...].
nlohmann::json parameters_json(const std::vector<const ParamSpec*>& params);

/// The DbInfo of a database made from a sweep or tune file: `kind`, the file's name,
/// source_path, sha256 and text (`spec`: a SweepSpec or TuneSpec), the runs of its whole
/// expansion and its swept parameters.
template <class Spec>
DbInfo spec_db_info(std::string kind, const Spec& spec, std::size_t run_count,
                    const std::vector<const ParamSpec*>& params) {
  DbInfo info;
  info.kind = std::move(kind);
  info.name = spec.name;
  info.source = spec.source_path;
  info.sha256 = spec.sha256;
  info.spec_text = spec.text;
  info.run_count = run_count;
  info.parameters = parameters_json(params);
  return info;
}

class SweepDb {
 public:
  /// Opens `file` for a sweep or tune, creating it (and its folder) with the schema and the
  /// sweep table when it does not exist. An existing database must hold the same sweep file
  /// (sha256), else the error says what it holds. Takes the exclusive lock.
  static Result<SweepDb> open_for_writing(const std::filesystem::path& file, const DbInfo& info,
                                          const std::vector<const ParamSpec*>& params);
  /// Opens an existing database (report, export, merge); it must have the format above.
  static Result<SweepDb> open_existing(const std::filesystem::path& file);

  SweepDb(SweepDb&& other) noexcept;
  SweepDb& operator=(SweepDb&& other) noexcept;
  ~SweepDb();

  const std::filesystem::path& path() const;
  /// The sweep table.
  Result<std::map<std::string, std::string>> info() const;
  /// Names of the parameter columns of the runs table, in order.
  Result<std::vector<std::string>> parameter_columns() const;
  /// Ids of the runs already recorded (any status).
  Result<std::set<std::string>> run_ids() const;
  /// run_index of the recorded runs that have this status ("ok", "collision", "error").
  Result<std::vector<std::size_t>> runs_with_status(std::string_view status) const;
  /// Inserts the run and its metrics in one transaction (all or nothing). The record's values
  /// must match the parameter columns of open_for_writing.
  Status insert(const RunRecord& record);
  /// The metrics of a recorded run (NaN for NULL); empty when it has none.
  Result<std::map<std::string, double>> metrics_of(const std::string& run_id) const;
  /// Runs SQL that returns no rows (several statements allowed).
  Status exec(const std::string& sql) const;
  /// For queries of code that knows the schema (tune's evaluations table).
  sqlite3* handle() const;

 private:
  struct Impl;
  explicit SweepDb(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// One row of the runs table with its metrics.
struct ResultRow {
  std::string run_id;
  std::size_t run_index = 0;
  std::string scenario, scenario_sha256, guide, sampling;
  int seed = 0;
  std::vector<double> values;       ///< per parameter column (a choice's index)
  std::vector<std::string> labels;  ///< the same as text ("40", "lanes")
  std::string status, error;
  double wall_s = 0.0;
  std::string finished_utc;
  std::map<std::string, double> metrics;
};

/// A whole database in memory, runs in expansion order.
struct SweepResults {
  std::map<std::string, std::string> info;
  std::vector<std::string> params;  ///< parameter column names
  std::vector<ResultRow> runs;
};
/// With `metrics` given, only those metrics are read (a report of a large sweep needs four).
Result<SweepResults> read_results(const SweepDb& db,
                                  const std::vector<std::string>* metrics = nullptr);

struct MergeStats {
  std::size_t runs_added = 0;      ///< new in OUT
  std::size_t runs_duplicate = 0;  ///< already there (kept once: the first seen wins)
};
/// The checks merge_databases makes before writing anything: every input exists and is a
/// results database, all hold the same sweep file, and so does `out` when it exists.
Status check_mergeable(const std::filesystem::path& out,
                       const std::vector<std::filesystem::path>& inputs);

/// Merges shard databases of one sweep into `out` (created when absent; an existing one must
/// hold the same sweep). Every input must hold the same sweep file (sha256). A run present
/// in several inputs (or already in OUT) is kept once, from the first file that had it; its
/// metrics come with it. One transaction per input.
Result<MergeStats> merge_databases(const std::filesystem::path& out,
                                   const std::vector<std::filesystem::path>& inputs);

/// Writes every table of the database as CSV into out_dir: sweep.csv, runs.csv (by
/// run_index), metrics.csv (long format, by run_index then metric) and, for a tune,
/// evaluations.csv. Reals are printed shortest-exact (they read back as the same double),
/// NULL as an empty cell. Returns the files written.
Result<std::vector<std::filesystem::path>> export_csv(const SweepDb& db,
                                                      const std::filesystem::path& out_dir);

}  // namespace apfplan::sweep
