#pragma once

// The SQLite helpers of the sweep database (sweep_db.cc) and its merge (sweep_merge.cc).

#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <string_view>

#include "core/common/result.h"

namespace apfplan::sweep::sqlite {

/// "name" with its double quotes doubled: an SQL identifier.
std::string quote_identifier(std::string_view name);
/// 'text' with its single quotes doubled: an SQL string literal.
std::string quote_literal(std::string_view text);

/// A prepared statement, finalized on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) {
    rc_ = sqlite3_prepare_v2(db, sql.c_str(), static_cast<int>(sql.size()), &stmt_, nullptr);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  bool ok() const { return rc_ == SQLITE_OK && stmt_ != nullptr; }
  sqlite3_stmt* get() const { return stmt_; }
  void bind(int i, std::string_view text) const {
    sqlite3_bind_text(stmt_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
  }
  void bind(int i, double v) const {
    if (std::isfinite(v)) {
      sqlite3_bind_double(stmt_, i, v);
    } else {
      sqlite3_bind_null(stmt_, i);
    }
  }
  void bind_int(int i, long long v) const { sqlite3_bind_int64(stmt_, i, v); }
  void bind_null(int i) const { sqlite3_bind_null(stmt_, i); }
  int step() const { return sqlite3_step(stmt_); }
  void reset() const {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  std::string text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    return p == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(p));
  }
  double real(int col) const {
    return sqlite3_column_type(stmt_, col) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN()
                                                          : sqlite3_column_double(stmt_, col);
  }
  long long integer(int col) const { return sqlite3_column_int64(stmt_, col); }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  int rc_ = SQLITE_ERROR;
};

/// An open connection, closed on scope exit.
struct Connection {
  sqlite3* db = nullptr;
  ~Connection() {
    if (db != nullptr) sqlite3_close_v2(db);
  }
};

/// "PATH: WHAT: REASON" for the last error of `db` (a lock said as such).
std::string db_error(sqlite3* db, const std::filesystem::path& path, std::string_view what);
/// Runs the statements; the error names the file.
Status exec_sql(sqlite3* db, const std::filesystem::path& path, const std::string& sql);
/// locking_mode before the first access (see sweep_db.h), then WAL and FULL sync.
Status configure(sqlite3* db, const std::filesystem::path& path);
bool table_exists(sqlite3* db, std::string_view name);
/// "KIND 'NAME' (SOURCE, sha256 PREFIX)" of a database's sweep table.
std::string describe_info(const std::map<std::string, std::string>& info);

}  // namespace apfplan::sweep::sqlite
