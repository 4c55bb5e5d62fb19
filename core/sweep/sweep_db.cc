#include "core/sweep/sweep_db.h"

#include <sqlite3.h>

#include <charconv>
#include <cmath>
#include <limits>

#include "core/common/build_info.h"
#include "core/common/csv.h"
#include "core/common/file_io.h"
#include "core/experiment/manifest.h"
#include "core/sweep/sqlite_util.h"

namespace apfplan::sweep {

namespace fs = std::filesystem;
using namespace sqlite;  // NOLINT: the SQLite helpers of this module

namespace {

std::string shortest(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

const char* column_type(const ParamSpec& spec) {
  switch (spec.type) {
    case ParamType::kChoice:
      return "TEXT";
    case ParamType::kInteger:
      return "INTEGER";
    case ParamType::kReal:
      break;
  }
  return "REAL";
}

std::string schema_sql(const std::vector<const ParamSpec*>& params) {
  std::string runs =
      "CREATE TABLE runs (run_id TEXT PRIMARY KEY, run_index INTEGER NOT NULL, scenario TEXT NOT "
      "NULL, scenario_sha256 TEXT NOT NULL, guide TEXT NOT NULL, sampling TEXT NOT NULL, seed "
      "INTEGER NOT NULL";
  for (const ParamSpec* p : params) {
    runs += ", " + quote_identifier(p->name) + " " + column_type(*p);
  }
  runs +=
      ", status TEXT NOT NULL CHECK (status IN ('ok', 'collision', 'error')), error TEXT, wall_s "
      "REAL NOT NULL, finished_utc TEXT NOT NULL);\n";
  return "CREATE TABLE sweep (key TEXT PRIMARY KEY, value TEXT NOT NULL);\n" + runs +
         "CREATE TABLE metrics (run_id TEXT NOT NULL REFERENCES runs (run_id), metric TEXT NOT "
         "NULL, value REAL, PRIMARY KEY (run_id, metric)) WITHOUT ROWID;\n"
         "CREATE INDEX runs_by_index ON runs (run_index);\n";
}

Result<std::map<std::string, std::string>> read_info(sqlite3* db, const fs::path& path) {
  std::map<std::string, std::string> out;
  Statement st(db, "SELECT key, value FROM sweep");
  if (!st.ok()) return Error{db_error(db, path, "not an apfplan results database")};
  int rc = 0;
  while ((rc = st.step()) == SQLITE_ROW) out[st.text(0)] = st.text(1);
  if (rc != SQLITE_DONE) return Error{db_error(db, path, "cannot read the sweep table")};
  return out;
}

Status check_format(const std::map<std::string, std::string>& info, const fs::path& path) {
  const auto it = info.find("format");
  if (it == info.end() || it->second != kDbFormat) {
    return Error{path.string() + ": not an apfplan results database (format '" +
                 (it == info.end() ? std::string("none") : it->second) + "', expected '" +
                 std::string(kDbFormat) + "')"};
  }
  return {};
}

}  // namespace

fs::path database_path(const fs::path& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) ? path / kDbFileName : path;
}

nlohmann::json parameters_json(const std::vector<const ParamSpec*>& params) {
  nlohmann::json out = nlohmann::json::array();
  for (const ParamSpec* p : params) {
    const char* type = p->type == ParamType::kChoice    ? "choice"
                       : p->type == ParamType::kInteger ? "integer"
                                                        : "real";
    out.push_back({{"name", std::string(p->name)}, {"unit", std::string(p->unit)}, {"type", type}});
  }
  return out;
}

struct SweepDb::Impl {
  Connection conn;
  fs::path path;
  std::vector<const ParamSpec*> params;  // for insert (writers only)
  std::vector<std::string> param_columns;
};

SweepDb::SweepDb(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SweepDb::SweepDb(SweepDb&& other) noexcept = default;
SweepDb& SweepDb::operator=(SweepDb&& other) noexcept = default;
SweepDb::~SweepDb() = default;

const fs::path& SweepDb::path() const { return impl_->path; }
sqlite3* SweepDb::handle() const { return impl_->conn.db; }

Status SweepDb::exec(const std::string& sql) const {
  return exec_sql(impl_->conn.db, impl_->path, sql);
}

Result<SweepDb> SweepDb::open_for_writing(const fs::path& file, const DbInfo& info,
                                          const std::vector<const ParamSpec*>& params) {
  auto impl = std::make_unique<Impl>();
  impl->path = file;
  impl->params = params;
  std::error_code ec;
  if (file.has_parent_path()) fs::create_directories(file.parent_path(), ec);
  if (ec) return Error{file.parent_path().string() + ": cannot create folder: " + ec.message()};
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(file.c_str(), &db,
                                 SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                                 nullptr);
  impl->conn.db = db;
  if (rc != SQLITE_OK) return Error{db_error(db, file, "cannot open")};
  if (Status st = configure(db, file); !st) return st.error();
  // BEGIN IMMEDIATE takes the write lock now, so a second process is refused here.
  if (Status st = exec_sql(db, file, "BEGIN IMMEDIATE;"); !st) return st.error();
  if (table_exists(db, "sweep")) {
    auto existing = read_info(db, file);
    if (!existing) return existing.error();
    if (Status st = check_format(*existing, file); !st) return st.error();
    if ((*existing)["sha256"] != info.sha256 || (*existing)["kind"] != info.kind) {
      return Error{file.string() + ": holds the results of " + describe_info(*existing) +
                   ", not of " + info.kind + " '" + info.name + "' (" + info.source +
                   ", sha256 " + info.sha256.substr(0, 12) +
                   "); use another output folder or delete the database"};
    }
  } else {
    if (Status st = exec_sql(db, file, schema_sql(params)); !st) return st.error();
    const BuildInfo& build = build_info();
    const std::map<std::string, std::string> rows = {
        {"format", std::string(kDbFormat)},
        {"kind", info.kind},
        {"name", info.name},
        {"source", info.source},
        {"sha256", info.sha256},
        {"spec", info.spec_text},
        {"run_count", std::to_string(info.run_count)},
        {"parameters", info.parameters.dump()},
        {"created_utc", utc_now_iso8601()},
        {"apfplan_version", build.version},
        {"git_revision", build.git_revision},
    };
    Statement ins(db, "INSERT INTO sweep (key, value) VALUES (?, ?)");
    if (!ins.ok()) return Error{db_error(db, file, "cannot create the schema")};
    for (const auto& [k, v] : rows) {
      ins.reset();
      ins.bind(1, k);
      ins.bind(2, v);
      if (ins.step() != SQLITE_DONE) return Error{db_error(db, file, "cannot write")};
    }
  }
  if (Status st = exec_sql(db, file, "COMMIT;"); !st) return st.error();
  SweepDb out(std::move(impl));
  auto columns = out.parameter_columns();
  if (!columns) return columns.error();
  out.impl_->param_columns = *columns;
  std::vector<std::string> expected;
  for (const ParamSpec* p : params) expected.emplace_back(p->name);
  if (out.impl_->param_columns != expected) {
    return Error{file.string() + ": its runs table has other parameter columns than this sweep"};
  }
  return out;
}

Result<SweepDb> SweepDb::open_existing(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    return Error{file.string() + ": no such results database (expected DIR/" +
                 std::string(kDbFileName) + " of apfplan sweep or tune)"};
  }
  auto impl = std::make_unique<Impl>();
  impl->path = file;
  sqlite3* db = nullptr;
  const int rc =
      sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_FULLMUTEX, nullptr);
  impl->conn.db = db;
  if (rc != SQLITE_OK) return Error{db_error(db, file, "cannot open")};
  if (Status st = configure(db, file); !st) return st.error();
  if (!table_exists(db, "sweep")) {
    return Error{file.string() + ": not an apfplan results database (no sweep table)"};
  }
  auto info = read_info(db, file);
  if (!info) return info.error();
  if (Status st = check_format(*info, file); !st) return st.error();
  SweepDb out(std::move(impl));
  auto columns = out.parameter_columns();
  if (!columns) return columns.error();
  out.impl_->param_columns = *columns;
  return out;
}

Result<std::map<std::string, std::string>> SweepDb::info() const {
  return read_info(impl_->conn.db, impl_->path);
}

Result<std::vector<std::string>> SweepDb::parameter_columns() const {
  Statement st(impl_->conn.db, "SELECT name FROM pragma_table_info('runs') ORDER BY cid");
  if (!st.ok()) return Error{db_error(impl_->conn.db, impl_->path, "cannot read the runs table")};
  std::vector<std::string> all;
  while (st.step() == SQLITE_ROW) all.push_back(st.text(0));
  // The parameter columns sit between seed and status.
  std::vector<std::string> out;
  bool inside = false;
  for (const auto& c : all) {
    if (c == "status") inside = false;
    if (inside) out.push_back(c);
    if (c == "seed") inside = true;
  }
  return out;
}

Result<std::set<std::string>> SweepDb::run_ids() const {
  Statement st(impl_->conn.db, "SELECT run_id FROM runs");
  if (!st.ok()) return Error{db_error(impl_->conn.db, impl_->path, "cannot read the runs table")};
  std::set<std::string> out;
  int rc = 0;
  while ((rc = st.step()) == SQLITE_ROW) out.insert(st.text(0));
  if (rc != SQLITE_DONE) return Error{db_error(impl_->conn.db, impl_->path, "cannot read runs")};
  return out;
}

Result<std::vector<std::size_t>> SweepDb::runs_with_status(std::string_view status) const {
  Statement st(impl_->conn.db, "SELECT run_index FROM runs WHERE status = ? ORDER BY run_index");
  if (!st.ok()) return Error{db_error(impl_->conn.db, impl_->path, "cannot read the runs table")};
  st.bind(1, status);
  std::vector<std::size_t> out;
  while (st.step() == SQLITE_ROW) out.push_back(static_cast<std::size_t>(st.integer(0)));
  return out;
}

Status SweepDb::insert(const RunRecord& r) {
  sqlite3* db = impl_->conn.db;
  const auto& params = impl_->params;
  if (r.values.size() != params.size()) {
    return Error{impl_->path.string() + ": run " + r.run_id + " has " +
                 std::to_string(r.values.size()) + " parameter values, the table " +
                 std::to_string(params.size())};
  }
  std::string sql =
      "INSERT INTO runs (run_id, run_index, scenario, scenario_sha256, guide, sampling, seed";
  std::string marks = "?, ?, ?, ?, ?, ?, ?";
  for (const ParamSpec* p : params) {
    sql += ", " + quote_identifier(p->name);
    marks += ", ?";
  }
  sql += ", status, error, wall_s, finished_utc) VALUES (" + marks + ", ?, ?, ?, ?)";
  if (Status st = exec(std::string("BEGIN IMMEDIATE;")); !st) return st;
  auto fail = [&](std::string_view what) {
    const std::string message = db_error(db, impl_->path, what);
    sqlite3_exec(db, "ROLLBACK;", nullptr, nullptr, nullptr);
    return Status(Error{message});
  };
  {
    Statement run(db, sql);
    if (!run.ok()) return fail("cannot prepare the insert");
    int i = 1;
    run.bind(i++, r.run_id);
    run.bind_int(i++, static_cast<long long>(r.run_index));
    run.bind(i++, r.scenario);
    run.bind(i++, r.scenario_sha256);
    run.bind(i++, r.guide);
    run.bind(i++, r.sampling);
    run.bind_int(i++, r.seed);
    for (std::size_t j = 0; j < params.size(); ++j, ++i) {
      switch (params[j]->type) {
        case ParamType::kChoice:
          run.bind(i, canonical_value(*params[j], r.values[j]));
          break;
        case ParamType::kInteger:
          run.bind_int(i, std::llround(r.values[j]));
          break;
        case ParamType::kReal:
          run.bind(i, r.values[j]);
          break;
      }
    }
    run.bind(i++, to_string(r.status));
    if (r.error.empty()) {
      run.bind_null(i++);
    } else {
      run.bind(i++, r.error);
    }
    run.bind(i++, r.wall_s);
    run.bind(i++, r.finished_utc);
    if (run.step() != SQLITE_DONE) return fail("cannot insert run " + r.run_id);
  }
  {
    Statement metric(db, "INSERT INTO metrics (run_id, metric, value) VALUES (?, ?, ?)");
    if (!metric.ok()) return fail("cannot prepare the insert");
    for (const MetricValue& m : r.metrics) {
      metric.reset();
      metric.bind(1, r.run_id);
      metric.bind(2, m.name);
      metric.bind(3, m.value);
      if (metric.step() != SQLITE_DONE) return fail("cannot insert metric " + m.name);
    }
  }
  if (sqlite3_exec(db, "COMMIT;", nullptr, nullptr, nullptr) != SQLITE_OK) {
    return fail("cannot commit run " + r.run_id);
  }
  return {};
}

Result<std::map<std::string, double>> SweepDb::metrics_of(const std::string& run_id) const {
  Statement st(impl_->conn.db, "SELECT metric, value FROM metrics WHERE run_id = ?");
  if (!st.ok()) return Error{db_error(impl_->conn.db, impl_->path, "cannot read metrics")};
  st.bind(1, run_id);
  std::map<std::string, double> out;
  while (st.step() == SQLITE_ROW) out[st.text(0)] = st.real(1);
  return out;
}

Result<SweepResults> read_results(const SweepDb& db, const std::vector<std::string>* metrics) {
  SweepResults out;
  auto info = db.info();
  if (!info) return info.error();
  out.info = *info;
  auto columns = db.parameter_columns();
  if (!columns) return columns.error();
  out.params = *columns;
  std::string sql = "SELECT run_id, run_index, scenario, scenario_sha256, guide, sampling, seed";
  for (const auto& c : out.params) sql += ", " + quote_identifier(c);
  sql += ", status, error, wall_s, finished_utc FROM runs ORDER BY run_index, run_id";
  Statement st(db.handle(), sql);
  if (!st.ok()) return Error{db_error(db.handle(), db.path(), "cannot read the runs table")};
  std::map<std::string, std::size_t> by_id;
  while (st.step() == SQLITE_ROW) {
    ResultRow row;
    row.run_id = st.text(0);
    row.run_index = static_cast<std::size_t>(st.integer(1));
    row.scenario = st.text(2);
    row.scenario_sha256 = st.text(3);
    row.guide = st.text(4);
    row.sampling = st.text(5);
    row.seed = static_cast<int>(st.integer(6));
    int col = 7;
    for (const auto& name : out.params) {
      const ParamSpec* spec = find_param(name);
      if (spec != nullptr && spec->type == ParamType::kChoice) {
        const std::string text = st.text(col);
        const auto it = std::find(spec->choices.begin(), spec->choices.end(), text);
        row.labels.push_back(text);
        row.values.push_back(it == spec->choices.end()
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : static_cast<double>(it - spec->choices.begin()));
      } else {
        const double v = st.real(col);
        row.values.push_back(v);
        row.labels.push_back(spec != nullptr ? canonical_value(*spec, v) : shortest(v));
      }
      ++col;
    }
    row.status = st.text(col++);
    row.error = st.text(col++);
    row.wall_s = st.real(col++);
    row.finished_utc = st.text(col++);
    by_id[row.run_id] = out.runs.size();
    out.runs.push_back(std::move(row));
  }
  std::string metric_sql = "SELECT run_id, metric, value FROM metrics";
  if (metrics != nullptr) {
    metric_sql += " WHERE metric IN (";
    for (std::size_t i = 0; i < metrics->size(); ++i) {
      metric_sql += (i == 0 ? "" : ", ") + quote_literal((*metrics)[i]);
    }
    metric_sql += ")";
  }
  Statement m(db.handle(), metric_sql);
  if (!m.ok()) return Error{db_error(db.handle(), db.path(), "cannot read the metrics table")};
  while (m.step() == SQLITE_ROW) {
    const auto it = by_id.find(m.text(0));
    if (it != by_id.end()) out.runs[it->second].metrics[m.text(1)] = m.real(2);
  }
  return out;
}

namespace {

Status export_query(sqlite3* db, const fs::path& db_path, const std::string& sql,
                    const fs::path& file) {
  Statement st(db, sql);
  if (!st.ok()) return Error{db_error(db, db_path, "cannot export")};
  std::vector<std::string> header;
  const int n = sqlite3_column_count(st.get());
  for (int c = 0; c < n; ++c) header.emplace_back(sqlite3_column_name(st.get(), c));
  CsvTable table(header);
  int rc = 0;
  while ((rc = st.step()) == SQLITE_ROW) {
    for (int c = 0; c < n; ++c) {
      switch (sqlite3_column_type(st.get(), c)) {
        case SQLITE_NULL:
          table.add(std::string_view());
          break;
        case SQLITE_INTEGER:
          table.add(static_cast<long long>(st.integer(c)));
          break;
        case SQLITE_FLOAT:
          table.add(std::string_view(shortest(sqlite3_column_double(st.get(), c))));
          break;
        default:
          table.add(std::string_view(st.text(c)));
          break;
      }
    }
    table.end_row();
  }
  if (rc != SQLITE_DONE) return Error{db_error(db, db_path, "cannot export")};
  return write_file_atomic(file, table.text());
}

}  // namespace

Result<std::vector<fs::path>> export_csv(const SweepDb& db, const fs::path& out_dir) {
  std::vector<std::pair<std::string, std::string>> queries = {
      {"sweep.csv", "SELECT key, value FROM sweep ORDER BY key"},
      {"runs.csv", "SELECT * FROM runs ORDER BY run_index, run_id"},
      {"metrics.csv",
       "SELECT m.run_id, m.metric, m.value FROM metrics m JOIN runs r USING (run_id) ORDER BY "
       "r.run_index, r.run_id, m.metric"},
  };
  if (table_exists(db.handle(), "evaluations")) {
    queries.emplace_back("evaluations.csv", "SELECT * FROM evaluations ORDER BY evaluation");
  }
  std::vector<fs::path> written;
  for (const auto& [name, sql] : queries) {
    const fs::path file = out_dir / name;
    if (Status st = export_query(db.handle(), db.path(), sql, file); !st) return st.error();
    written.push_back(file);
  }
  return written;
}

}  // namespace apfplan::sweep
