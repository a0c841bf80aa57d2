#include "swarm/faults/schedule.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace swarm::faults {

Schedule::Schedule(std::vector<Fault> planned) {
  for (auto& f : planned) add(std::move(f));
}

std::size_t Schedule::add(Fault f) {
  faults_.push_back(std::move(f));
  origin_.push_back(faults_.size() - 1);
  fired_.push_back(false);
  return faults_.size() - 1;
}

std::vector<msg::Step> step_holds(const std::vector<Fault>& planned) {
  std::vector<msg::Step> out;
  for (const Fault& f : planned) {
    if (!f.at_step || f.follow_up) continue;
    out.push_back(*f.at_step);
    const bool window = f.kind == Kind::Drop || f.kind == Kind::Delay || f.kind == Kind::Partition;
    if (window && f.steps) out.push_back(*f.at_step + *f.steps);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Firing> Schedule::due(msg::Step step, double t_s) {
  std::vector<Firing> out;
  // Follow-ups queued here can be due at once (a zero-length restart gap): loop until stable.
  for (bool again = true; again;) {
    again = false;
    for (std::size_t i = 0; i < faults_.size(); ++i) {
      if (fired_[i]) continue;
      const Fault& f = faults_[i];
      const bool now = f.at_step ? step >= *f.at_step : (f.at_time_s ? t_s >= *f.at_time_s : true);
      if (!now) continue;
      fired_[i] = true;
      out.push_back({i, f, origin_[i]});
      if (f.follow_up) continue;
      Fault end = f;
      end.follow_up = true;
      end.at_step.reset();
      end.at_time_s.reset();
      bool queue = true;
      switch (f.kind) {
        case Kind::Pause:
          queue = f.duration_s > 0;
          end.kind = Kind::Resume;
          end.at_time_s = t_s + f.duration_s;
          break;
        case Kind::Restart: end.at_time_s = t_s + f.after_s; break;
        case Kind::Drop:
        case Kind::Delay:
        case Kind::Partition:
          if (f.steps)
            end.at_step = step + *f.steps;
          else
            end.at_time_s = t_s + f.duration_s;
          break;
        default: queue = false; break;
      }
      if (!queue) continue;
      faults_.push_back(end);
      origin_.push_back(i);
      fired_.push_back(false);
      again = true;
    }
  }
  std::sort(out.begin(), out.end(), [](const Firing& a, const Firing& b) { return a.index < b.index; });
  return out;
}

void Schedule::set_time(std::size_t index, double at_time_s) {
  if (index >= faults_.size() || fired_[index])
    throw std::out_of_range("fault " + std::to_string(index) +
                            (index >= faults_.size() ? " does not exist" : " has fired"));
  faults_[index].at_step.reset();
  faults_[index].at_time_s = at_time_s;
}

std::optional<std::size_t> Schedule::follow_up_of(std::size_t index) const {
  for (std::size_t i = index + 1; i < faults_.size(); ++i)
    if (faults_[i].follow_up && origin_[i] == index) return i;
  return std::nullopt;
}

void Schedule::cancel(std::size_t index) {
  if (index >= faults_.size()) throw std::out_of_range("fault " + std::to_string(index) + " does not exist");
  fired_[index] = true;
}

std::size_t Schedule::pending() const {
  return static_cast<std::size_t>(std::count(fired_.begin(), fired_.end(), false));
}

}  // namespace swarm::faults
