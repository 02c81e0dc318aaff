#pragma once
// Reading a sweep catalogue in tests: each row of a query as "a|b|c|" (NULL for a
// null), opened read-only and waiting on a writer, so a running sweep can be watched.
#include <sqlite3.h>

#include <string>
#include <vector>

namespace millsim::test {

inline std::vector<std::string> query_rows(const std::string& db, const std::string& sql) {
  std::vector<std::string> out;
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return out;
  }
  sqlite3_busy_timeout(h, 5000);
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr) == SQLITE_OK)
    while (sqlite3_step(s) == SQLITE_ROW) {
      std::string r;
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        const unsigned char* t = sqlite3_column_text(s, c);
        r += (t ? reinterpret_cast<const char*>(t) : "NULL") + std::string("|");
      }
      out.push_back(r);
    }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

}  // namespace millsim::test
