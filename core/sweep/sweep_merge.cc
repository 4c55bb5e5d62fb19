// apfplan merge: shard databases into one (sweep_db.h).
#include <system_error>

#include "core/sweep/sqlite_util.h"
#include "core/sweep/sweep_db.h"

namespace apfplan::sweep {

namespace fs = std::filesystem;
using namespace sqlite;  // NOLINT: the SQLite helpers of this module

namespace {

// The sweep table of a database, or the error.
Result<std::map<std::string, std::string>> info_of(const fs::path& file) {
  auto db = SweepDb::open_existing(file);
  if (!db) return db.error();
  return db->info();
}

// The same sweep or tune file (a key a database lacks reads as empty).
bool same_sweep(const std::map<std::string, std::string>& a,
                const std::map<std::string, std::string>& b) {
  const auto get = [](const std::map<std::string, std::string>& m, const char* key) {
    const auto it = m.find(key);
    return it == m.end() ? std::string() : it->second;
  };
  return get(a, "sha256") == get(b, "sha256") && get(a, "kind") == get(b, "kind");
}

// "FILE: holds ..., but FIRST holds ...".
Error other_sweep(const fs::path& file, const std::map<std::string, std::string>& info,
                  const fs::path& first, const std::map<std::string, std::string>& first_info) {
  return Error{file.string() + ": holds " + describe_info(info) + ", but " + first.string() +
               " holds " + describe_info(first_info)};
}

// An empty output database takes the schema and sweep table of the first shard (the same
// sweep file gives the same columns everywhere).
Status copy_schema(sqlite3* db, const fs::path& out, const fs::path& first) {
  if (Status st =
          exec_sql(db, out, "ATTACH DATABASE " + quote_literal(first.string()) + " AS src;");
      !st) {
    return st;
  }
  std::vector<std::string> ddl;
  {
    Statement st(db,
                 "SELECT sql FROM src.sqlite_master WHERE sql IS NOT NULL AND name NOT LIKE "
                 "'sqlite_%' ORDER BY type = 'index', rowid");
    if (!st.ok()) return Error{db_error(db, first, "cannot read the schema")};
    while (st.step() == SQLITE_ROW) ddl.push_back(st.text(0) + ";");
  }
  for (const auto& sql : ddl) {
    if (Status st = exec_sql(db, out, sql); !st) return st;
  }
  if (Status st = exec_sql(db, out, "INSERT INTO main.sweep SELECT * FROM src.sweep;"); !st) {
    return st;
  }
  if (Status st = exec_sql(db, out, "COMMIT; DETACH DATABASE src;"); !st) return st;
  return exec_sql(db, out, "BEGIN IMMEDIATE;");
}

long long count_rows(sqlite3* db, const char* sql) {
  Statement count(db, sql);
  return count.ok() && count.step() == SQLITE_ROW ? count.integer(0) : 0LL;
}

// The runs of one shard that the output does not have yet, then their metrics (the foreign key
// wants the run first), and its evaluations.
Status merge_shard(sqlite3* db, const fs::path& out, const fs::path& file, bool has_evaluations,
                   MergeStats& stats) {
  if (Status st = exec_sql(db, out, "ATTACH DATABASE " + quote_literal(file.string()) + " AS src;");
      !st) {
    return st;
  }
  const auto in_shard = static_cast<std::size_t>(count_rows(db, "SELECT count(*) FROM src.runs"));
  std::string sql =
      "BEGIN IMMEDIATE;"
      "CREATE TEMP TABLE new_runs AS SELECT run_id FROM src.runs WHERE run_id NOT IN (SELECT "
      "run_id FROM main.runs);"
      "INSERT INTO main.runs SELECT * FROM src.runs WHERE run_id IN (SELECT run_id FROM "
      "new_runs);"
      "INSERT INTO main.metrics SELECT * FROM src.metrics WHERE run_id IN (SELECT run_id FROM "
      "new_runs);"
      "DROP TABLE new_runs;";
  if (has_evaluations)
    sql += "INSERT OR IGNORE INTO main.evaluations SELECT * FROM src.evaluations;";
  const long long before = count_rows(db, "SELECT count(*) FROM main.runs");
  if (Status st = exec_sql(db, out, sql); !st) {
    sqlite3_exec(db, "ROLLBACK; DROP TABLE IF EXISTS temp.new_runs; DETACH DATABASE src;", nullptr,
                 nullptr, nullptr);
    return Error{file.string() + ": cannot merge: " + st.error().message};
  }
  if (Status st = exec_sql(db, out, "COMMIT; DETACH DATABASE src;"); !st) return st;
  const auto added =
      static_cast<std::size_t>(count_rows(db, "SELECT count(*) FROM main.runs") - before);
  stats.runs_added += added;
  stats.runs_duplicate += in_shard - added;
  return {};
}

}  // namespace

Status check_mergeable(const fs::path& out_arg, const std::vector<fs::path>& inputs) {
  if (inputs.empty()) return Error{"no shard database given"};
  const fs::path out = database_path(out_arg);
  std::map<std::string, std::string> first_info;
  fs::path first;
  std::error_code ec;
  for (const fs::path& in : inputs) {
    const fs::path file = database_path(in);
    if (fs::exists(out, ec) && fs::equivalent(file, out, ec)) {
      return Error{file.string() + ": is the output database itself"};
    }
    auto info = info_of(file);
    if (!info) return info.error();
    if (first.empty()) {
      first_info = *info;
      first = file;
    } else if (!same_sweep(*info, first_info)) {
      return other_sweep(file, *info, first, first_info);
    }
  }
  if (fs::exists(out, ec)) {
    auto info = info_of(out);
    if (!info) return info.error();
    if (!same_sweep(*info, first_info)) return other_sweep(out, *info, first, first_info);
  }
  return {};
}

Result<MergeStats> merge_databases(const fs::path& out_arg, const std::vector<fs::path>& inputs) {
  if (Status st = check_mergeable(out_arg, inputs); !st) return st.error();
  const fs::path out = database_path(out_arg);
  std::vector<fs::path> files;
  for (const fs::path& in : inputs) files.push_back(database_path(in));
  std::error_code ec;
  const bool create = !fs::exists(out, ec);
  if (create && out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
  Connection conn;
  const int rc =
      sqlite3_open_v2(out.c_str(), &conn.db,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, nullptr);
  if (rc != SQLITE_OK) return Error{db_error(conn.db, out, "cannot open")};
  sqlite3* db = conn.db;
  if (Status st = configure(db, out); !st) return st.error();
  if (Status st = exec_sql(db, out, "BEGIN IMMEDIATE;"); !st) return st.error();
  if (!table_exists(db, "sweep")) {
    if (Status st = copy_schema(db, out, files.front()); !st) return st.error();
  }
  if (Status st = exec_sql(db, out, "COMMIT;"); !st) return st.error();
  const bool has_evaluations = table_exists(db, "evaluations");
  MergeStats stats;
  for (const fs::path& file : files) {
    if (Status st = merge_shard(db, out, file, has_evaluations, stats); !st) return st.error();
  }
  return stats;
}

}  // namespace apfplan::sweep
