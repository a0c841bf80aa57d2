#pragma once
// The wire fuzzer's input format, read front to back (so that seeds are easy to write, by
// write_wire_seeds with InputWriter), every field little-endian; a short input reads as zeros.
//   run:    u8 agents (0: unknown) | u8 flags (1: max_steps known, 2: a first clock, 4: lock-step)
//           | u32 max_steps if flag 1 | u64 clock step if flag 2
//   record: u8 topic (Topic, mod kTopics) | u8 slot (mod kSlots) | u8 n, n bytes of identity
//           (the announced identity of the slot's writer; read at the slot's first record)
//           | u32 n, n bytes of serialized data (encapsulation header + CDR)
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace swarm::fuzz {

enum class Topic : std::uint8_t {
  pose,
  presence,
  reading,
  measurement,
  clock,
  group_msg,
  group_state,
  group_estimate,
  switch_request,
  event,
  target,
  report
};
inline constexpr int kTopics = 12;
inline constexpr int kSlots = 4;        // publications (writers) per input
inline constexpr int kMaxRecords = 64;  // samples per input

class InputReader {
 public:
  InputReader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  bool empty() const { return p_ >= end_; }
  template <typename T>
  T get() {
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v = static_cast<T>(v | static_cast<T>(static_cast<T>(byte()) << (8 * i)));
    return v;
  }
  std::vector<std::uint8_t> bytes(std::size_t n) {
    n = std::min<std::size_t>(n, static_cast<std::size_t>(end_ - p_));
    std::vector<std::uint8_t> out(p_, p_ + n);
    p_ += n;
    return out;
  }

 private:
  std::uint8_t byte() { return p_ < end_ ? *p_++ : 0; }
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

class InputWriter {
 public:
  template <typename T>
  void put(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i)
      out_.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i)));
  }
  void bytes(const std::vector<std::uint8_t>& b) { out_.insert(out_.end(), b.begin(), b.end()); }
  const std::vector<std::uint8_t>& data() const { return out_; }

 private:
  std::vector<std::uint8_t> out_;
};

struct RunHeader {
  std::uint32_t agents = 0;
  std::uint64_t max_steps = 0;
  bool clock_known = false;
  bool lockstep = true;
  std::uint64_t clock_step = 0;
};
inline RunHeader read_run(InputReader& in) {
  RunHeader r;
  r.agents = in.get<std::uint8_t>();
  const auto flags = in.get<std::uint8_t>();
  if (flags & 1) r.max_steps = in.get<std::uint32_t>();
  r.clock_known = (flags & 2) != 0;
  r.lockstep = (flags & 4) != 0;
  if (r.clock_known) r.clock_step = in.get<std::uint64_t>();
  return r;
}
inline void write_run(InputWriter& out, const RunHeader& r) {
  out.put<std::uint8_t>(static_cast<std::uint8_t>(r.agents));
  const auto flags = static_cast<std::uint8_t>((r.max_steps ? 1 : 0) | (r.clock_known ? 2 : 0) | (r.lockstep ? 4 : 0));
  out.put(flags);
  if (r.max_steps) out.put(static_cast<std::uint32_t>(r.max_steps));
  if (r.clock_known) out.put(r.clock_step);
}

struct Record {
  Topic topic = Topic::pose;
  int slot = 0;
  std::string identity;
  std::vector<std::uint8_t> cdr;
};
inline Record read_record(InputReader& in) {
  Record r;
  r.topic = static_cast<Topic>(in.get<std::uint8_t>() % kTopics);
  r.slot = in.get<std::uint8_t>() % kSlots;
  const std::vector<std::uint8_t> id = in.bytes(in.get<std::uint8_t>());
  r.identity.assign(id.begin(), id.end());
  r.cdr = in.bytes(in.get<std::uint32_t>());
  return r;
}
inline void write_record(InputWriter& out, const Record& r) {
  out.put(static_cast<std::uint8_t>(r.topic));
  out.put(static_cast<std::uint8_t>(r.slot));
  out.put(static_cast<std::uint8_t>(r.identity.size()));
  out.bytes(std::vector<std::uint8_t>(r.identity.begin(), r.identity.end()));
  out.put(static_cast<std::uint32_t>(r.cdr.size()));
  out.bytes(r.cdr);
}

}  // namespace swarm::fuzz
