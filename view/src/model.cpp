#include "swarm/view/model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "swarm/field/field.hpp"

namespace swarm::view {

using json = nlohmann::json;

FieldGrid sample_field(const field::Field& f, const Bounds& b, int nx, int ny) {
  FieldGrid g;
  g.nx = std::max(2, nx);
  g.ny = std::max(2, ny);
  g.bounds = b;
  g.values.resize(static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny));
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const double x = b.x0 + (b.x1 - b.x0) * i / (g.nx - 1), y = b.y0 + (b.y1 - b.y0) * j / (g.ny - 1);
      double v = f.value(Vec3(x, y, 0.0));
      if (!std::isfinite(v))
        v = std::nan("");
      else
        lo = std::min(lo, v), hi = std::max(hi, v);
      g.values[static_cast<std::size_t>(j) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(i)] = v;
    }
  g.lo = std::isfinite(lo) ? lo : 0.0;
  g.hi = std::isfinite(hi) ? hi : 0.0;
  return g;
}

Bounds bounds_of(const std::vector<std::pair<double, double>>& points, double pad) {
  if (points.empty()) return Bounds{};
  Bounds b{points.front().first, points.front().first, points.front().second, points.front().second};
  for (const auto& [x, y] : points) {
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x);
    b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
  }
  const double side = std::max({b.x1 - b.x0, b.y1 - b.y0, 1.0});
  const double cx = (b.x0 + b.x1) / 2, cy = (b.y0 + b.y1) / 2;
  const double hx = std::max(b.x1 - b.x0, 1.0) / 2 + pad * side, hy = std::max(b.y1 - b.y0, 1.0) / 2 + pad * side;
  return Bounds{cx - hx, cx + hx, cy - hy, cy + hy};
}

Frame& Timeline::at(std::int64_t step) {
  Frame& f = frames_[step];
  f.step = step;
  ++rows_;
  return f;
}

void Timeline::add(PoseRow r) {
  ++agent_poses_[r.agent];
  if (std::isfinite(r.x) && std::isfinite(r.y)) {
    if (x1_ < x0_) x0_ = x1_ = r.x, y0_ = y1_ = r.y;
    x0_ = std::min(x0_, r.x), x1_ = std::max(x1_, r.x), y0_ = std::min(y0_, r.y), y1_ = std::max(y1_, r.y);
  }
  at(r.step).poses.push_back(std::move(r));
}
void Timeline::add(ReadingRow r) { at(r.step).readings.push_back(std::move(r)); }
void Timeline::add(MeasurementRow r) { at(r.step).measurements.push_back(std::move(r)); }
void Timeline::add(EstimateRow r) {
  // Alg. 6.2.1: the reference is the SNR at T_s + r_c, T_s the group's first cooperative step.
  const auto first = first_estimate_step_.try_emplace(r.group, r.step).first;
  first->second = std::min(first->second, r.step);
  if (mu_) {
    if (auto t = threshold_.find(r.group); t != threshold_.end())
      r.threshold = t->second;
    else if (r.step >= first->second + r_c_ && std::isfinite(r.snr))
      r.threshold = threshold_[r.group] = *mu_ * r.snr;
  }
  at(r.step).estimates.push_back(std::move(r));
}
void Timeline::add(GroupRow r) { at(r.step).groups.push_back(std::move(r)); }
void Timeline::add(EventRow r) { at(r.step).events.push_back(std::move(r)); }
void Timeline::add(ClockRow r) { at(r.step).clock.push_back(std::move(r)); }
void Timeline::add(TargetRow r) { at(r.step).targets.push_back(std::move(r)); }

std::vector<std::pair<double, double>> Timeline::pose_points() const {
  if (x1_ < x0_) return {};
  return {{x0_, y0_}, {x1_, y1_}};
}

namespace {

// JSON has no NaN or infinity: such numbers go as null.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

json info_json(const RunInfo& i) {
  json sources = json::array();
  for (const auto& s : i.sources)
    sources.push_back({{"x", num(s.x)}, {"y", num(s.y)}, {"z", num(s.z)}, {"value", num(s.value)}});
  json j = {{"name", i.name},
            {"strategy", i.strategy},
            {"field", i.field_kind},
            {"dims", i.dims},
            {"agents", i.agents},
            {"seed", i.seed},
            {"max_steps", i.max_steps},
            {"dt", i.dt},
            {"started_wall_s", i.started_wall_s},
            {"sources", sources},
            {"bounds", {{"x0", i.bounds.x0}, {"x1", i.bounds.x1}, {"y0", i.bounds.y0}, {"y1", i.bounds.y1}}},
            {"mu", i.mu ? json(*i.mu) : json(nullptr)},
            {"r_c", i.r_c},
            {"problem", i.problem},
            {"grid", nullptr}};
  if (i.grid) {
    json values = json::array();
    for (double v : i.grid->values) values.push_back(num(v));
    j["grid"] = {
        {"nx", i.grid->nx},
        {"ny", i.grid->ny},
        {"bounds",
         {{"x0", i.grid->bounds.x0}, {"x1", i.grid->bounds.x1}, {"y0", i.grid->bounds.y0}, {"y1", i.grid->bounds.y1}}},
        {"lo", i.grid->lo},
        {"hi", i.grid->hi},
        {"values", std::move(values)}};
  }
  return j;
}

json frame_json(const Frame& f) {
  json p = json::array(), r = json::array(), m = json::array(), e = json::array(), g = json::array(),
       ev = json::array(), tg = json::array();
  for (const auto& x : f.poses) p.push_back({x.agent, num(x.x), num(x.y), num(x.z), x.mode, x.group});
  for (const auto& x : f.readings)
    if (!x.dropped) r.push_back({x.agent, num(x.value)});
  for (const auto& x : f.measurements) m.push_back({x.agent, num(x.value)});
  for (const auto& x : f.estimates)
    e.push_back({x.group, num(x.cx), num(x.cy), num(x.cz), num(x.value), num(x.snr),
                 x.threshold ? num(*x.threshold) : json(nullptr), x.estimator});
  for (const auto& x : f.groups) g.push_back({x.group, x.members, x.dissolved, x.change});
  for (const auto& x : f.events) ev.push_back({x.kind, x.component, x.severity, x.detail});
  for (const auto& x : f.targets) tg.push_back({x.target, num(x.x), num(x.y), num(x.z)});
  json c = nullptr;
  if (!f.clock.empty()) c = {num(f.clock.back().time_s), f.clock.back().live_agents, f.clock.back().stop};
  return {{"s", f.step}, {"p", p}, {"r", r}, {"m", m}, {"e", e}, {"g", g}, {"ev", ev}, {"tg", tg}, {"c", c}};
}

json frames_json(const Timeline& t, std::int64_t from, std::size_t max, bool finished) {
  json frames = json::array();
  std::int64_t next = from;
  // While the run records, its newest steps may still be missing rows: they wait.
  const std::int64_t until = finished ? t.last_step() : t.last_step() - kSettleSteps;
  for (auto it = t.frames().lower_bound(from); it != t.frames().end() && it->first <= until && frames.size() < max;
       ++it) {
    frames.push_back(frame_json(it->second));
    next = it->first + 1;
  }
  return {{"frames", std::move(frames)}, {"next", next}, {"last_step", t.last_step()}, {"finished", finished}};
}

}  // namespace swarm::view
