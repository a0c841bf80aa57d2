#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <sstream>
#include <vector>

#include "swarm/core/quantile.hpp"
#include "swarm/field/world.hpp"

namespace swarm::launcher {

using SteadyClock = std::chrono::steady_clock;

Progress::Progress(std::FILE* out, bool enabled)
    : out_(out), enabled_(enabled), tty_(enabled && ::isatty(::fileno(out))) {}

void Progress::update(const std::string& line, bool force) {
  if (!enabled_) return;
  const auto now = SteadyClock::now();
  const auto every = tty_ ? std::chrono::milliseconds(150) : std::chrono::milliseconds(2000);
  if (!force && now - last_ < every) return;
  last_ = now;
  if (tty_) {
    std::fprintf(out_, "\r\033[K%s", line.c_str());
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
  dirty_ = tty_;
}

void Progress::message(const std::string& line) {
  if (!enabled_) return;
  if (dirty_) std::fprintf(out_, "\r\033[K");
  std::fprintf(out_, "%s\n", line.c_str());
  std::fflush(out_);
  dirty_ = false;
}

void Progress::done() {
  if (dirty_) std::fprintf(out_, "\n");
  dirty_ = false;
}

std::string progress_line(const Observer& obs, const mission::Referee& ref, const scenario::Scenario& sc,
                          const std::string& agents, double elapsed) {
  std::ostringstream s;
  char buf[64];
  s << "step " << obs.step() << " | " << agents;
  if (sc.strategy.type == scenario::StrategyType::surface_curve) {
    // The formation's centre agent (the last) is r_c: the field there against the level C.
    const auto it = obs.poses().find(static_cast<msg::AgentId>(sc.agents.count - 1));
    if (it != obs.poses().end()) {
      std::snprintf(buf, sizeof buf, " | z at the centre %.3g (level %g)", ref.field().value(it->second.position),
                    sc.strategy.surface.level);
      s << buf;
    }
    std::snprintf(buf, sizeof buf, " | %.1f s", elapsed);
    s << buf;
    return s.str();
  }
  if (!sc.world.targets.empty()) {
    // Per target, the centre of the agents whose groups track it.
    const std::size_t nt = sc.world.targets.size();
    std::vector<Vec2> c(nt, Vec2::Zero());
    std::vector<int> n(nt, 0);
    for (const auto& [id, p] : obs.poses()) {
      const auto t = static_cast<std::size_t>(sc.strategy.track.target_of_agent(static_cast<int>(id)));
      c[t] += p.position.head<2>();
      ++n[t];
    }
    for (std::size_t t = 0; t < nt; ++t) {
      if (n[t] == 0) continue;
      const auto x = field::target_state(sc.world.targets[t], static_cast<double>(obs.step()) * sc.clock.dt);
      if (nt == 1)
        std::snprintf(buf, sizeof buf, " | agents' centre %.2f from the target", (c[t] / n[t] - x.head<2>()).norm());
      else
        std::snprintf(buf, sizeof buf, " | target %zu: centre %.2f away", t, (c[t] / n[t] - x.head<2>()).norm());
      s << buf;
    }
    std::snprintf(buf, sizeof buf, " | %.1f s", elapsed);
    s << buf;
    return s.str();
  }
  if (obs.readings_seen() > 0) {
    std::snprintf(buf, sizeof buf, " | best reading %.3g", obs.best_reading());
    s << buf;
  }
  std::vector<std::pair<msg::AgentId, double>> d;
  for (const auto& [id, p] : obs.poses()) d.emplace_back(id, ref.distance_to_source(p.position));
  if (!d.empty()) {
    s << " | distance to source";
    if (d.size() <= 6) {
      for (const auto& [id, dist] : d) {
        std::snprintf(buf, sizeof buf, " a%u %.2f", id, dist);
        s << buf;
      }
    } else {
      std::vector<double> v;
      for (auto& x : d) v.push_back(x.second);
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      std::snprintf(buf, sizeof buf, " min %.2f median %.2f max %.2f", *lo, core::median(v).value_or(*lo), *hi);
      s << buf;
    }
  }
  std::snprintf(buf, sizeof buf, " | %.1f s", elapsed);
  s << buf;
  return s.str();
}

}  // namespace swarm::launcher
