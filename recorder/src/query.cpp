#include "swarm/recorder/query.hpp"

#include <sqlite3.h>

#include "swarm/recorder/run_database.hpp"

namespace swarm::recorder {

Query::Query(sqlite3* db, const std::string& sql) : db_(db) {
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st_, nullptr) != SQLITE_OK)
    throw DatabaseError(std::string(sqlite3_errmsg(db)) + " in: " + sql);
}
Query::~Query() { sqlite3_finalize(st_); }
Query& Query::bind(int index, std::int64_t v) {
  sqlite3_bind_int64(st_, index, v);
  return *this;
}
Query& Query::bind(int index, double v) {
  sqlite3_bind_double(st_, index, v);
  return *this;
}
Query& Query::bind(int index, const std::string& v) {
  sqlite3_bind_text(st_, index, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  return *this;
}
bool Query::next() {
  const int rc = sqlite3_step(st_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  throw DatabaseError(sqlite3_errmsg(db_));
}
std::int64_t Query::i(int col) const { return sqlite3_column_int64(st_, col); }
double Query::d(int col) const { return sqlite3_column_double(st_, col); }
std::string Query::s(int col) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(st_, col));
  return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(st_, col))) : std::string();
}
bool Query::null(int col) const { return sqlite3_column_type(st_, col) == SQLITE_NULL; }

std::int64_t scalar(sqlite3* db, const std::string& sql) {
  Query q(db, sql);
  return q.next() ? q.i(0) : 0;
}

}  // namespace swarm::recorder
