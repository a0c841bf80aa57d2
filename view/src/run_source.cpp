#include "swarm/view/run_source.hpp"

#include <algorithm>
#include <filesystem>

#include "swarm/field/field.hpp"
#include "swarm/recorder/query.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::view {

using recorder::Query;

RunSource::RunSource(std::string run_db, bool starting) : path_(std::move(run_db)), starting_(starting) {}
RunSource::~RunSource() = default;

bool RunSource::open() {
  if (db_ && !info_.name.empty()) return true;
  if (!db_) {
    if (!std::filesystem::exists(path_)) return false;
    try {
      db_ = std::make_unique<recorder::RunDatabase>(path_, recorder::RunDatabase::Mode::ReadOnly);
    } catch (const recorder::DatabaseError&) {
      if (starting_) return false;  // created, its schema not yet written: later
      throw;
    }
  }
  read_run_row();
  if (!info_.name.empty()) starting_ = false;
  return !info_.name.empty();
}

void RunSource::read_run_row() {
  Query q(db_->handle(), "SELECT scenario_name, scenario_text, seed, started_wall_s FROM runs ORDER BY run_id LIMIT 1");
  if (!q.next()) return;  // the recorder has created the schema, not yet its run row
  info_.name = q.s(0).empty() ? "run" : q.s(0);
  info_.seed = static_cast<std::uint64_t>(q.i(2));
  info_.started_wall_s = q.d(3);
  const std::string text = q.s(1);
  if (text.empty()) {
    info_.problem = "the database holds no scenario text: no field to draw";
    return;
  }
  try {
    const scenario::Scenario sc = scenario::parse_scenario(text, info_.name + ".yaml");
    info_.strategy = to_string(sc.strategy.type);
    info_.agents = sc.agents.count;
    info_.max_steps = sc.stop.max_steps;
    info_.dt = sc.clock.dt;
    using T = scenario::StrategyType;
    if (sc.strategy.type == T::switching || sc.strategy.type == T::cooperative) {
      info_.mu = sc.strategy.switching.mu;
      info_.r_c = sc.strategy.switching.r_c;
    }
    for (const Vec3& s : scenario::start_positions(sc, sc.agents.count)) fixed_points_.emplace_back(s.x(), s.y());
    std::shared_ptr<const field::Field> f = field::make_field(sc.world.field);
    info_.field_kind = f->kind();
    info_.dims = f->dims();
    if (!scenario::is_mission(sc.strategy.type))
      for (const auto& s : f->minima()) {
        info_.sources.push_back({s.position.x(), s.position.y(), s.position.z(), s.value});
        fixed_points_.emplace_back(s.position.x(), s.position.y());
      }
    for (const auto& t : sc.world.targets) fixed_points_.emplace_back(t.position.x(), t.position.y());
    field_ = std::move(f);
  } catch (const std::exception& e) {
    info_.problem = std::string("the run's scenario does not parse here: ") + e.what();
  }
}

std::size_t RunSource::poll(Timeline& t, std::size_t max_rows) {
  if (!open()) return 0;
  sqlite3* db = db_->handle();
  if (!finished_) {
    // Read the marker before the rows: every row committed before it is then read below.
    Query q(db, "SELECT ended_wall_s IS NOT NULL FROM runs ORDER BY run_id LIMIT 1");
    finished_ = q.next() && q.i(0) != 0;
  }
  t.set_switching(info_.mu, info_.r_c);
  std::size_t n = 0;
  bool more = false;
  // One table: rows with id above the last read, in id order.
  const auto table = [&](int k, const std::string& sql, auto&& row) {
    Query q(db, sql + " WHERE id > ? ORDER BY id LIMIT ?");
    q.bind(1, last_id_[k]).bind(2, static_cast<std::int64_t>(max_rows));
    std::size_t got = 0;
    while (q.next()) {
      last_id_[k] = q.i(0);
      row(q);
      ++got;
    }
    n += got;
    more = more || got >= max_rows;
  };
  table(
      0,
      "SELECT id, agent_id, incarnation, step, time_s, x, y, z, vx, vy, vz, heading, mode, group_id, recv_wall_s FROM poses",
      [&](Query& q) {
        t.add(PoseRow{q.i(1), q.i(2), q.i(3), q.d(4), q.d(5), q.d(6), q.d(7), q.d(8), q.d(9), q.d(10), q.d(11), q.s(12),
                      q.i(13), q.d(14)});
      });
  table(1, "SELECT id, agent_id, step, deliver_step, x, y, z, value, latency_ms, dropped, recv_wall_s FROM readings",
        [&](Query& q) {
          t.add(ReadingRow{q.i(1), q.i(2), q.i(3), q.d(4), q.d(5), q.d(6), q.d(7), q.d(8), q.i(9) != 0, q.d(10)});
        });
  table(2, "SELECT id, agent_id, step, x, y, z, value, noise_variance, group_id, recv_wall_s FROM measurements",
        [&](Query& q) {
          t.add(MeasurementRow{q.i(1), q.i(2), q.d(3), q.d(4), q.d(5), q.d(6), q.d(7), q.i(8), q.d(9)});
        });
  table(
      3,
      "SELECT id, group_id, step, estimator_id, cx, cy, cz, value, snr, covariance_trace, filter, recv_wall_s FROM estimates",
      [&](Query& q) {
        EstimateRow r{q.i(1), q.i(2), q.i(3),       q.d(4),  q.d(5),       q.d(6),
                      q.d(7), q.d(8), std::nullopt, q.s(10), std::nullopt, q.d(11)};
        if (!q.null(9)) r.covariance_trace = q.d(9);
        t.add(std::move(r));
      });
  table(
      4,
      "SELECT id, group_id, step, estimator_id, n_min, members, dissolved, change, reason, recv_wall_s FROM group_states",
      [&](Query& q) {
        GroupRow r{q.i(1), q.i(2), q.i(3), q.i(4), {}, q.i(6) != 0, q.s(7), q.s(8), q.d(9)};
        const auto m = nlohmann::json::parse(q.s(5), nullptr, false);
        if (m.is_array())
          for (const auto& a : m)
            if (a.is_number_integer()) r.members.push_back(a.get<std::int64_t>());
        t.add(std::move(r));
      });
  table(5, "SELECT id, source_id, step, severity, time_s, component, kind, detail, recv_wall_s FROM events",
        [&](Query& q) {
          t.add(EventRow{q.i(1), q.i(2), q.i(3), q.d(4), q.s(5), q.s(6), q.s(7), q.d(8)});
        });
  table(6, "SELECT id, step, live_agents, time_s, stop, reason, recv_wall_s FROM clock", [&](Query& q) {
    t.add(ClockRow{q.i(1), q.i(2), q.d(3), q.i(4) != 0, q.s(5), q.d(6)});
  });
  table(7, "SELECT id, target_id, step, x, y, z, recv_wall_s FROM targets", [&](Query& q) {
    t.add(TargetRow{q.i(1), q.i(2), q.d(3), q.d(4), q.d(5), q.d(6)});
  });
  drained_ = finished_ && !more;
  return n;
}

const RunInfo& RunSource::info(const Timeline& t) {
  std::vector<std::pair<double, double>> pts = fixed_points_;
  for (const auto& p : t.pose_points()) pts.push_back(p);
  info_.bounds = bounds_of(pts);
  info_.agents = std::max(info_.agents, static_cast<int>(t.agents().size()));
  // Sample the field again only when the poses left the sampled bounds.
  const Bounds& b = info_.bounds;
  const bool inside = grid_bounds_ && b.x0 >= grid_bounds_->x0 && b.x1 <= grid_bounds_->x1 &&
                      b.y0 >= grid_bounds_->y0 && b.y1 <= grid_bounds_->y1;
  if (field_ && !inside) {
    // A margin, so that a drifting swarm does not resample at every request.
    const double mx = (b.x1 - b.x0) * 0.25, my = (b.y1 - b.y0) * 0.25;
    grid_bounds_ = Bounds{b.x0 - mx, b.x1 + mx, b.y0 - my, b.y1 + my};
    info_.grid = sample_field(*field_, *grid_bounds_, 120, 120);
  }
  return info_;
}

}  // namespace swarm::view
