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

// The first numbered reason's baseline below the plot: under the x axis's ticks (16) and label (36).
constexpr double kListOffset = 54;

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
  // Why each group formed and dissolved, on the row of its lowest member: above the bar's start,
  // below its end. When two reasons would overlap there, each gets a number there instead, and
  // the reasons are listed under the plot in that order (step order).
  std::map<std::int64_t, std::int64_t> lowest;  // group -> its lowest member
  for (const auto& m : ms) {
    auto [it, fresh] = lowest.emplace(m.group, m.agent);
    if (!fresh) it->second = std::min(it->second, m.agent);
  }
  struct Note {
    const GroupChange* change;
    double agent;
  };
  std::vector<Note> notes;
  for (const auto& c : r.group_changes)
    if (const auto row = lowest.find(c.group); row != lowest.end())
      notes.push_back({&c, static_cast<double>(row->second)});
  const double size = 9, line = size + 4;
  const auto layout = [&](double footer) {
    const Box full = plot_area(w, h);
    return place_legend(cr, Box{full.x, full.y, full.w, full.h - footer}, items, data, [&](const Box& b) {
      return Axes(b.x, b.y, b.w, b.h, static_cast<double>(s0) - 0.5, static_cast<double>(s1) + 0.5,
                  static_cast<double>(a0) - 0.6, static_cast<double>(a1) + 0.6);
    });
  };
  struct Placed {
    std::string label;
    double x, y;
    bool inline_text;
  };
  // Where each note goes with these axes: its text if it fits beside those placed before it.
  const auto place_notes = [&](const Axes& ax) {
    const double left = ax.px(), right = ax.px() + ax.pw();
    const auto max_chars = static_cast<std::size_t>(std::max(8.0, ax.pw() / (0.55 * size)));
    std::vector<Placed> out;
    std::vector<Box> taken;
    for (const auto& n : notes) {
      const GroupChange& c = *n.change;
      const std::string label = change_label(c, max_chars);
      const double width = text_width(cr, label, size);
      double x = c.formed ? ax.X(static_cast<double>(c.step) - 0.5) : ax.X(static_cast<double>(c.step) + 0.5) - width;
      x = std::clamp(x, left + 2, std::max(left + 2, right - 2 - width));
      const double y = c.formed ? ax.Y(n.agent + 0.32) - 1 : ax.Y(n.agent - 0.32) + size;
      const Box box{x, y - size, width, size + 2};
      const bool fits = std::none_of(taken.begin(), taken.end(), [&](const Box& t) {
        return box.x < t.x + t.w && t.x < box.x + box.w && box.y < t.y + t.h && t.y < box.y + box.h;
      });
      if (fits) taken.push_back(box);
      out.push_back(
          {label,
           fits ? x : (c.formed ? ax.X(static_cast<double>(c.step) - 0.5) : ax.X(static_cast<double>(c.step) + 0.5)), y,
           fits});
    }
    return out;
  };
  const auto numbered = [](const std::vector<Placed>& ps) {
    return static_cast<std::size_t>(
        std::count_if(ps.begin(), ps.end(), [](const Placed& p) { return !p.inline_text; }));
  };
  // At most a third of the picture for the list; what does not fit is counted in its last line.
  const auto max_lines = static_cast<std::size_t>(std::max(1.0, (h / 3.0) / line));
  Placement pl = layout(0);
  std::vector<Placed> placed = place_notes(pl.axes);
  std::size_t listed = numbered(placed);
  if (listed > 0) {  // then every reason goes to the list, so that none is split from its kind
    listed = placed.size();
    pl = layout(static_cast<double>(std::min(listed, max_lines)) * line + 8);
    placed = place_notes(pl.axes);
    for (auto& p : placed) p.inline_text = false;
  }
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
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  const double list_top = ax.py() + ax.ph() + kListOffset;
  std::size_t number = 0;
  const std::size_t width = std::to_string(listed).size() + 2;
  for (const auto& p : placed) {
    if (p.inline_text) {
      text(cr, p.x, p.y, p.label, size);
      continue;
    }
    ++number;
    const std::string mark = "[" + std::to_string(number) + "]";
    text(cr, std::clamp(p.x, ax.px() + 1, ax.px() + ax.pw() - text_width(cr, mark, 8) - 1), p.y, mark, 8);
    if (number < max_lines || (number == max_lines && listed == max_lines)) {
      std::string entry = mark + std::string(width - mark.size() + 1, ' ') + p.label;
      text(cr, ax.px(), list_top + static_cast<double>(number - 1) * line, entry, size);
    } else if (number == max_lines) {
      text(cr, ax.px(), list_top + static_cast<double>(number - 1) * line,
           "[" + std::to_string(number) + "-" + std::to_string(listed) + "] see group_changes in summary.json", size);
    }
  }
  legend(cr, pl, items);
  ax.frame(cr, "Who was in which group, from when to when: " + r.scenario_name, "step", "agent");
}

}  // namespace swarm::report
