// The group timeline: who was in which group from when to when, and why each group formed and
// dissolved.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "run_figures.hpp"

namespace swarm::report {
namespace {

// A group change's label: "formed: REASON" / "dissolved: REASON", at most max_chars long.
std::string change_label(const GroupChange& c, std::size_t max_chars) {
  std::string s = (c.formed ? (c.change == "formed_below_n_min" ? "formed below N_min" : "formed") : "dissolved") +
                  std::string(c.reason.empty() ? "" : ": ") + c.reason;
  if (s.size() > max_chars) s = s.substr(0, max_chars > 3 ? max_chars - 3 : 0) + "...";
  return s;
}

}  // namespace

std::vector<Membership> memberships(const RunData& r) {
  std::vector<Membership> out;
  for (const auto& [agent, ps] : r.poses) {
    std::vector<PosePoint> by_step(ps.begin(), ps.end());
    std::stable_sort(by_step.begin(), by_step.end(),
                     [](const PosePoint& a, const PosePoint& b) { return a.step < b.step; });
    std::optional<Membership> open;
    for (const auto& p : by_step) {
      if (open && p.group == open->group) {
        open->to = p.step;
        continue;
      }
      if (open) out.push_back(*open);
      open.reset();
      if (p.group != 0) open = Membership{agent, p.group, p.step, p.step};
    }
    if (open) out.push_back(*open);
  }
  return out;
}

void draw_group_timeline(cairo_t* cr, int w, int h, const RunData& r) {
  const std::vector<Membership> ms = memberships(r);
  const std::map<std::int64_t, Rgb> colour = group_colours(r);
  std::int64_t s0 = std::numeric_limits<std::int64_t>::max(), s1 = 0, a0 = std::numeric_limits<std::int64_t>::max(),
               a1 = 0;
  for (const auto& [agent, ps] : r.poses) {
    a0 = std::min(a0, agent), a1 = std::max(a1, agent);
    for (const auto& p : ps) s0 = std::min(s0, p.step), s1 = std::max(s1, p.step);
  }
  if (s0 > s1) s0 = 0, s1 = 1;
  if (a0 > a1) a0 = 0, a1 = 0;
  Shapes data;
  for (const auto& m : ms)
    data.line({static_cast<double>(m.from) - 0.5, static_cast<double>(m.to) + 0.5},
              {static_cast<double>(m.agent), static_cast<double>(m.agent)});
  Legend items;
  for (const auto& [g, c] : colour)
    if (std::any_of(ms.begin(), ms.end(), [g = g](const Membership& m) { return m.group == g; }))
      items.push_back({c, r.group_name(g)});
  event_items(r, items);
  const Placement pl = place_legend(cr, plot_area(w, h), items, data, [&](const Box& b) {
    return Axes(b.x, b.y, b.w, b.h, static_cast<double>(s0) - 0.5, static_cast<double>(s1) + 0.5,
                static_cast<double>(a0) - 0.6, static_cast<double>(a1) + 0.6);
  });
  const Axes& ax = pl.axes;
  ax.grid(cr);
  event_marks(cr, ax, r);
  cairo_save(cr);
  ax.clip(cr);
  for (const auto& m : ms) {
    set_color(cr, colour.at(m.group));
    const double x0 = ax.X(static_cast<double>(m.from) - 0.5), x1 = ax.X(static_cast<double>(m.to) + 0.5);
    const double y0 = ax.Y(static_cast<double>(m.agent) + 0.3), y1 = ax.Y(static_cast<double>(m.agent) - 0.3);
    cairo_rectangle(cr, x0, std::min(y0, y1), std::max(1.0, x1 - x0), std::abs(y1 - y0));
    cairo_fill(cr);
  }
  cairo_restore(cr);
  // The reasons, kept inside the plot (a label that would run off its right edge ends there).
  std::map<std::int64_t, std::int64_t> lowest;  // group -> its lowest member
  for (const auto& m : ms) {
    auto [it, fresh] = lowest.emplace(m.group, m.agent);
    if (!fresh) it->second = std::min(it->second, m.agent);
  }
  const double size = 9, left = ax.px(), right = ax.px() + ax.pw();
  const auto max_chars = static_cast<std::size_t>(std::max(8.0, ax.pw() / (0.55 * size)));
  for (const auto& c : r.group_changes) {
    const auto row = lowest.find(c.group);
    if (row == lowest.end()) continue;
    const std::string label = change_label(c, max_chars);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, label.c_str(), &e);
    const double agent = static_cast<double>(row->second);
    double x =
        c.formed ? ax.X(static_cast<double>(c.step) - 0.5) : ax.X(static_cast<double>(c.step) + 0.5) - e.x_advance;
    x = std::clamp(x, left + 2, std::max(left + 2, right - 2 - e.x_advance));
    const double y = c.formed ? ax.Y(agent + 0.32) - 1 : ax.Y(agent - 0.32) + size;
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, x, y, label, size);
  }
  legend(cr, pl, items);
  ax.frame(cr, "Who was in which group, from when to when: " + r.scenario_name, "step", "agent");
}

}  // namespace swarm::report
