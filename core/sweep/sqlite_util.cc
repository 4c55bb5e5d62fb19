#include "core/sweep/sqlite_util.h"

namespace apfplan::sweep::sqlite {

namespace fs = std::filesystem;

std::string quote_identifier(std::string_view name) {
  std::string out = "\"";
  for (const char c : name) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string quote_literal(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') out += '\'';
    out += c;
  }
  return out + "'";
}

std::string db_error(sqlite3* db, const fs::path& path, std::string_view what) {
  const int code = db == nullptr ? SQLITE_NOMEM : sqlite3_errcode(db);
  std::string reason = db == nullptr ? "out of memory" : sqlite3_errmsg(db);
  if (code == SQLITE_BUSY || code == SQLITE_LOCKED) {
    reason = "in use by another process (database is locked)";
  }
  return path.string() + ": " + std::string(what) + ": " + reason;
}

Status exec_sql(sqlite3* db, const fs::path& path, const std::string& sql) {
  char* message = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    std::string reason = message != nullptr ? message : "unknown error";
    sqlite3_free(message);
    const int code = sqlite3_errcode(db);
    if (code == SQLITE_BUSY || code == SQLITE_LOCKED) {
      reason = "in use by another process (database is locked)";
    }
    return Error{path.string() + ": " + reason};
  }
  return {};
}

Status configure(sqlite3* db, const fs::path& path) {
  if (Status st = exec_sql(db, path, "PRAGMA locking_mode=EXCLUSIVE;"); !st) return st;
  Statement wal(db, "PRAGMA journal_mode=WAL;");
  if (!wal.ok() || wal.step() != SQLITE_ROW) return Error{db_error(db, path, "cannot open")};
  if (wal.text(0) != "wal") {
    return Error{path.string() + ": cannot switch to WAL journal mode (got '" + wal.text(0) + "')"};
  }
  return exec_sql(db, path, "PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;");
}

bool table_exists(sqlite3* db, std::string_view name) {
  Statement st(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?");
  st.bind(1, name);
  return st.ok() && st.step() == SQLITE_ROW;
}

std::string describe_info(const std::map<std::string, std::string>& info) {
  const auto get = [&](const char* k) {
    const auto it = info.find(k);
    return it == info.end() ? std::string("?") : it->second;
  };
  return get("kind") + " '" + get("name") + "' (" + get("source") + ", sha256 " +
         get("sha256").substr(0, 12) + ")";
}

}  // namespace apfplan::sweep::sqlite
