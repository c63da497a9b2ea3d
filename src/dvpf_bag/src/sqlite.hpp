// RAII over the SQLite C API (Debian's libsqlite3): one connection, prepared statements, and
// SQLite's return codes turned into BagError naming the file and sqlite3_errstr's text.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "dvpf/bag/error.hpp"

namespace dvpf::bag::detail {

class Database;

class Statement {
 public:
  Statement(Database& db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, const std::string& v);
  Statement& bind_blob(int i, std::span<const std::uint8_t> v);
  /// One step: true when a row is ready, false when done. Throws BagError.
  bool step();
  /// step() until done, then reset().
  void run();
  void reset();
  std::int64_t int64(int col) const;
  std::string text(int col) const;
  std::vector<std::uint8_t> blob(int col) const;
  bool is_null(int col) const;

 private:
  Database& db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string sql_;
};

class Database {
 public:
  enum class Mode { kCreate, kReadOnly, kReadWrite };
  /// Opens `path`. Throws BagError naming it (not a database, cannot be created, ...).
  Database(std::filesystem::path path, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void exec(const std::string& sql);
  std::int64_t query_int(const std::string& sql);
  std::int64_t last_insert_id() const;
  bool has_table(const std::string& name);
  /// page_count * page_size (the file as this connection sees it, WAL included).
  std::uint64_t size_bytes();
  sqlite3* handle() const { return db_; }
  const std::filesystem::path& path() const { return path_; }
  /// Throws BagError "<file>: <what>: <sqlite message>" for code `rc`.
  [[noreturn]] void fail(int rc, const std::string& what) const;

 private:
  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

}  // namespace dvpf::bag::detail
