#pragma once
// A small reader of SQL query results over a run database (swarm check, swarm report, tests).
#include <cstdint>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace swarm::recorder {

class Query {
 public:
  // Throws DatabaseError on a bad statement.
  Query(sqlite3* db, const std::string& sql);
  ~Query();
  Query(const Query&) = delete;
  Query& operator=(const Query&) = delete;
  Query& bind(int index, std::int64_t v);  // 1-based
  Query& bind(int index, double v);
  Query& bind(int index, const std::string& v);
  // Steps to the next row; false at the end.
  bool next();
  std::int64_t i(int col) const;  // 0-based
  double d(int col) const;
  std::string s(int col) const;
  bool null(int col) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
};

// The single value of `SELECT ...` (0 if none or NULL).
std::int64_t scalar(sqlite3* db, const std::string& sql);

}  // namespace swarm::recorder
