// A count read from a results store with the SQLite C API (read-only), for
// the CLI tests that check what a sweep stored.
#ifndef FOWTCCD_TESTS_STORE_COUNT_H_
#define FOWTCCD_TESTS_STORE_COUNT_H_

#include <sqlite3.h>

#include <string>

namespace fowtccd::testing {

// The first column of the first row of `sql` over the store at `path`, or
// -1 if the file cannot be opened or the query gives no row.
inline long long StoreCount(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  long long n = -1;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 1000);
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      n = sqlite3_column_int64(st, 0);
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return n;
}

}  // namespace fowtccd::testing

#endif  // FOWTCCD_TESTS_STORE_COUNT_H_
