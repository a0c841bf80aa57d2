#pragma once
// The run as `swarm view` reads it: RUN_DIR/run.db, read-only, row by row as the recorder commits
// them. A finished run is read whole at the first poll; a live one (the recorder still writing,
// in WAL mode, so a reader never blocks it) is followed by polling for rows newer than the last
// read (the recorder commits every 100 ms). The database may not exist yet when a live run is
// starting: open() says when it does.
#include <memory>
#include <optional>
#include <string>

#include "swarm/view/model.hpp"

namespace swarm::recorder {
class RunDatabase;
}

namespace swarm::view {

class RunSource {
 public:
  // `run_db`: the run's database file (recorder::resolve_run_db gives it for a run folder).
  // `starting`: the run is starting (swarm run --view), so the file may exist before the
  // recorder has written its schema and run row; open() then says false until they are there
  // instead of throwing.
  explicit RunSource(std::string run_db, bool starting = false);
  ~RunSource();
  RunSource(const RunSource&) = delete;
  RunSource& operator=(const RunSource&) = delete;

  // Opens the database and reads its run row when both exist; true once done. Throws
  // recorder::DatabaseError when the file is there but not a run database this swarm reads.
  bool open();
  // Reads into `t` what was recorded since the last poll (at most `max_rows` per table, the rest
  // at the next poll); returns the rows read. Nothing before open().
  std::size_t poll(Timeline& t, std::size_t max_rows = 50000);
  // The recorder wrote its end-of-run marker, and every row up to it has been polled.
  bool finished() const { return finished_ && drained_; }
  // The run's fixed picture, its bounds covering the starts, the sources and every pose of `t`
  // (the field's grid is sampled again only when those bounds grow).
  const RunInfo& info(const Timeline& t);
  const std::string& path() const { return path_; }

 private:
  void read_run_row();
  std::string path_;
  bool starting_ = false;
  std::unique_ptr<recorder::RunDatabase> db_;
  bool finished_ = false, drained_ = false;
  RunInfo info_;
  std::vector<std::pair<double, double>> fixed_points_;  // starts and sources
  std::shared_ptr<const field::Field> field_;
  std::optional<Bounds> grid_bounds_;
  std::int64_t last_id_[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // per table, the last row id read
};

}  // namespace swarm::view
