#include "sqlite.hpp"

namespace dvpf::bag::detail {

namespace {
std::string explain(int rc) {
  switch (rc & 0xff) {
    case SQLITE_CORRUPT:
      return " (the file is corrupt or truncated)";
    case SQLITE_NOTADB:
      return " (not an SQLite database: corrupt, truncated or another kind of file)";
    case SQLITE_FULL:
      return " (the disk is full)";
    case SQLITE_READONLY:
    case SQLITE_CANTOPEN:
    case SQLITE_PERM:
      return " (check that the folder exists and is writable)";
    default:
      return "";
  }
}
}  // namespace

Database::Database(std::filesystem::path path, Mode mode) : path_(std::move(path)) {
  int flags = 0;
  switch (mode) {
    case Mode::kCreate:
      flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
    case Mode::kReadOnly:
      flags = SQLITE_OPEN_READONLY;
      break;
    case Mode::kReadWrite:
      flags = SQLITE_OPEN_READWRITE;
      break;
  }
  const int rc = sqlite3_open_v2(path_.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError(path_.string() + ": cannot open: " + msg + explain(rc));
  }
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, 2000);
}

Database::~Database() {
  if (db_) sqlite3_close_v2(db_);
}

void Database::fail(int rc, const std::string& what) const {
  throw BagError(path_.string() + ": " + what + ": " + sqlite3_errmsg(db_) + explain(rc));
}

void Database::exec(const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw BagError(path_.string() + ": " + sql.substr(0, 60) + ": " + msg + explain(rc));
  }
}

std::int64_t Database::query_int(const std::string& sql) {
  Statement s(*this, sql);
  if (!s.step()) fail(SQLITE_ERROR, "no row from " + sql);
  return s.int64(0);
}

std::int64_t Database::last_insert_id() const { return sqlite3_last_insert_rowid(db_); }

bool Database::has_table(const std::string& name) {
  Statement s(*this, "SELECT COUNT(*) FROM sqlite_master WHERE type='table' AND name=?");
  s.bind(1, name);
  s.step();
  return s.int64(0) > 0;
}

std::uint64_t Database::size_bytes() {
  return static_cast<std::uint64_t>(query_int("PRAGMA page_count") * query_int("PRAGMA page_size"));
}

Statement::Statement(Database& db, const std::string& sql) : db_(db), sql_(sql) {
  const int rc = sqlite3_prepare_v2(db.handle(), sql.c_str(), -1, &stmt_, nullptr);
  if (rc != SQLITE_OK) db.fail(rc, "prepare '" + sql.substr(0, 80) + "'");
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int i, std::int64_t v) {
  const int rc = sqlite3_bind_int64(stmt_, i, v);
  if (rc != SQLITE_OK) db_.fail(rc, "bind");
  return *this;
}
Statement& Statement::bind(int i, const std::string& v) {
  const int rc =
      sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  if (rc != SQLITE_OK) db_.fail(rc, "bind");
  return *this;
}
Statement& Statement::bind_blob(int i, std::span<const std::uint8_t> v) {
  // SQLITE_STATIC: the caller's bytes live until step() returns.
  const int rc =
      sqlite3_bind_blob64(stmt_, i, v.data(), static_cast<sqlite3_uint64>(v.size()), SQLITE_STATIC);
  if (rc != SQLITE_OK) db_.fail(rc, "bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  sqlite3_reset(stmt_);
  db_.fail(rc, "'" + sql_.substr(0, 60) + "'");
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::int64_t Statement::int64(int col) const { return sqlite3_column_int64(stmt_, col); }

std::string Statement::text(int col) const {
  const auto* p = sqlite3_column_text(stmt_, col);
  const int n = sqlite3_column_bytes(stmt_, col);
  return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n))
           : std::string();
}

std::vector<std::uint8_t> Statement::blob(int col) const {
  const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_, col));
  const int n = sqlite3_column_bytes(stmt_, col);
  return p ? std::vector<std::uint8_t>(p, p + n) : std::vector<std::uint8_t>();
}

bool Statement::is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }

}  // namespace dvpf::bag::detail
