#pragma once
// Which faults fire at world step k / run time t: deterministic, in plan order, each once. A
// fault that lasts (a pause with a duration, a restart, a drop/delay/partition window) queues its
// follow-up when it fires: the resume, the new incarnation's start, the window's end.
#include <cstddef>
#include <optional>
#include <vector>

#include "swarm/faults/fault.hpp"

namespace swarm::faults {

struct Firing {
  std::size_t index = 0;   // into Schedule::faults(): planned faults first, then added ones
  Fault fault;             // follow_up = true for the end of a pause / restart / window
  std::size_t origin = 0;  // the fault a follow-up belongs to (its own index otherwise)
};

// Lock-step: the world steps at which planned faults fire when each fires on time (its `step`;
// a window given in `steps` also ends at step + steps), one entry per firing. The world waits at
// each until the launcher says it acted (WorldDriver holds; docs/FAULTS.md). Faults planned by
// `time_s` have none.
std::vector<msg::Step> step_holds(const std::vector<Fault>& planned);

// The launcher's fault events whose detail says "held": the firings of step_holds(), which
// release the world's hold at the event's step.
constexpr const char* kHeldKey = "held";

class Schedule {
 public:
  explicit Schedule(std::vector<Fault> planned = {});
  // A fault to fire as soon as due() is next called at or after its step/time; returns its index.
  std::size_t add(Fault f);
  // Everything due at world step `step` and run time `t_s` (seconds since the run started) that
  // has not fired yet, in index order; follow-ups are queued relative to (step, t_s).
  std::vector<Firing> due(msg::Step step, double t_s);
  // Moves a fault that has not fired to run time `at_time_s` (its step, if any, is dropped): the
  // launcher holds planned `time_s` faults at +infinity until the world's step 1 fixes their
  // origin. Throws std::out_of_range for an index that does not exist or has fired.
  void set_time(std::size_t index, double at_time_s);
  // The follow-up queued when fault `index` fired (its resume, new start or window end), if any.
  std::optional<std::size_t> follow_up_of(std::size_t index) const;
  // A fault that will not fire (its target never resolved): never due, not pending.
  void cancel(std::size_t index);
  // Faults not fired yet (planned, added and follow-ups).
  std::size_t pending() const;
  const std::vector<Fault>& faults() const { return faults_; }

 private:
  std::vector<Fault> faults_;
  std::vector<std::size_t> origin_;
  std::vector<bool> fired_;
};

}  // namespace swarm::faults
