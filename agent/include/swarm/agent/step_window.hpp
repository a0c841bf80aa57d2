#pragma once
// StepWindow<T, K>: the K most recent values of one source, keyed by step, in fixed storage.
//
// The agent keeps short histories (a peer's poses, the group's measurements and estimates of
// the last few steps). A std::map allocates a node per step and frees one per step; here the
// slots are reused, and copying a message into a reused slot reuses its vectors' capacity, so
// the steady state allocates nothing (a sweep's episodes run millions of steps). Semantics as the map it replaces
// with pruning to the newest K entries: putting a step older than every kept one into a full
// window keeps nothing.
#include <array>
#include <cstddef>
#include <cstdint>

namespace swarm::agent {

template <class T, std::size_t K>
class StepWindow {
 public:
  using Step = std::uint64_t;
  struct Entry {
    Step step = 0;
    T value{};
  };

  bool empty() const { return n_ == 0; }
  std::size_t size() const { return n_; }
  void clear() { n_ = 0; }

  // The slot for `step`: the existing one, a free one, or the oldest one reused (its old value
  // still in it, for the caller to overwrite or clear; *fresh says the slot was not `step`'s).
  // nullptr if the window is full of newer steps.
  T* put(Step step, bool* fresh = nullptr) {
    if (fresh) *fresh = false;
    if (T* v = find(step)) return v;
    if (fresh) *fresh = true;
    if (n_ < K) {
      slots_[n_].step = step;
      return &slots_[n_++].value;
    }
    Entry* oldest = &slots_[0];
    for (std::size_t i = 1; i < n_; ++i)
      if (slots_[i].step < oldest->step) oldest = &slots_[i];
    if (step < oldest->step) return nullptr;
    oldest->step = step;
    return &oldest->value;
  }

  T* find(Step step) {
    for (std::size_t i = 0; i < n_; ++i)
      if (slots_[i].step == step) return &slots_[i].value;
    return nullptr;
  }
  const T* find(Step step) const { return const_cast<StepWindow*>(this)->find(step); }

  // The entry with the largest step <= `step`, if any.
  const Entry* at_or_before(Step step) const {
    const Entry* best = nullptr;
    for (std::size_t i = 0; i < n_; ++i)
      if (slots_[i].step <= step && (!best || slots_[i].step > best->step)) best = &slots_[i];
    return best;
  }
  // The entry with the largest step (nullptr if empty).
  const Entry* newest() const {
    const Entry* best = nullptr;
    for (std::size_t i = 0; i < n_; ++i)
      if (!best || slots_[i].step > best->step) best = &slots_[i];
    return best;
  }
  // The newest entry with step < `below` whose value satisfies `pred`.
  template <class Pred>
  const Entry* newest_where(Step below, Pred pred) const {
    const Entry* best = nullptr;
    for (std::size_t i = 0; i < n_; ++i)
      if (slots_[i].step < below && (!best || slots_[i].step > best->step) && pred(slots_[i].value)) best = &slots_[i];
    return best;
  }

 private:
  std::array<Entry, K> slots_{};
  std::size_t n_ = 0;
};

}  // namespace swarm::agent
