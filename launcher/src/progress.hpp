#pragma once
// `swarm run`'s live progress: one line rewritten in place on a terminal, a line every few
// seconds otherwise, and the messages between.
#include <chrono>
#include <cstdio>
#include <string>

#include "observer.hpp"
#include "swarm/mission/referee.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::launcher {

class Progress {
 public:
  Progress(std::FILE* out, bool enabled);
  void update(const std::string& line, bool force = false);
  void message(const std::string& line);
  void done();

 private:
  std::FILE* out_;
  bool enabled_;
  bool tty_;
  bool dirty_ = false;
  std::chrono::steady_clock::time_point last_{};
};

// "step 33 | AGENTS | ... | 2.1 s": a tracking run (Sec. 6.4) shows how far the agents' centre is
// from the target, a level-surface run (Ch. VII) the field at the formation's centre against C;
// the others, the best reading and each agent's distance to the source.
std::string progress_line(const Observer& obs, const mission::Referee& ref, const scenario::Scenario& sc,
                          const std::string& agents, double elapsed);

}  // namespace swarm::launcher
