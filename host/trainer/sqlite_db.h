// A thin RAII layer over the SQLite C API: errors become JournalError naming the database
// file and SQLite's message.
#pragma once
#include <sqlite3.h>
#include <cstdint>
#include <stdexcept>
#include <string>
#include "trainer/journal_error.h"

namespace gl::trainer {

class SqliteDb;

class Statement {
public:
    Statement(SqliteDb& db, const char* sql);
    ~Statement();
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;

    Statement& bind(int i, double v);
    Statement& bind(int i, int64_t v);
    Statement& bind(int i, int v) { return bind(i, static_cast<int64_t>(v)); }
    Statement& bind(int i, const std::string& v);
    bool step();  // true while a row is available
    void run();   // step to completion, expecting no rows
    double column_double(int i) const;
    int64_t column_int(int i) const;
    std::string column_text(int i) const;
    bool column_null(int i) const;

private:
    SqliteDb& db_;
    sqlite3_stmt* stmt_ = nullptr;
};

class SqliteDb {
public:
    explicit SqliteDb(const std::string& path, bool create);
    ~SqliteDb();
    SqliteDb(const SqliteDb&) = delete;
    SqliteDb& operator=(const SqliteDb&) = delete;

    void exec(const char* sql);
    [[noreturn]] void fail(const std::string& what) const;
    sqlite3* handle() { return db_; }
    int64_t last_insert_rowid() { return sqlite3_last_insert_rowid(db_); }  // of this connection's last INSERT
    const std::string& path() const { return path_; }

private:
    std::string path_;
    sqlite3* db_ = nullptr;
};

}  // namespace gl::trainer
