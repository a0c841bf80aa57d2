// See wire_codec.hpp. swarm_dds's conversions live in an anonymous namespace of topics.cpp, so that
// file is compiled into this one: the fuzzers test the conversions the processes use, not a copy.
#include "../dds/src/topics.cpp"  // NOLINT(bugprone-suspicious-include)

#include <dds/ddsi/ddsi_cdrstream.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include "wire_codec.hpp"

namespace swarm::fuzz {
namespace {

// Encapsulation identifiers (DDS-XTypes 7.6.3.1.2), big-endian in the first two bytes.
constexpr std::uint16_t kCdrBe = 0x0000, kCdrLe = 0x0001, kCdr2Be = 0x0010, kCdr2Le = 0x0011;

template <typename M, typename W>
std::optional<M> decode(const std::uint8_t* data, std::size_t size, const dds_topic_descriptor_t& desc) {
  if (size < 4 || size > (1u << 24)) return std::nullopt;
  const auto id = static_cast<std::uint16_t>((data[0] << 8) | data[1]);
  bool little = false;
  const std::uint32_t xcdr = 1;
  switch (id) {
    case kCdrBe: break;
    case kCdrLe: little = true; break;
    // XCDR2 is skipped, not because a reader drops it (Cyclone 0.10.2 accepts it for every swarm
    // type), but because its normaliser checks 8-byte values and sequences of them against half
    // their size there (below, and docs/SECURITY.md, "Fuzzing"): a sequence<double> of n
    // elements with 4n bytes of data passes, is byte-swapped in place 4n bytes beyond the data
    // and read from beyond it. That is a known Cyclone bug this fuzzer cannot test around; fuzzing
    // it would only find it again, corrupting this process's heap where ASan cannot see it.
    case kCdr2Be:
    case kCdr2Le: return std::nullopt;
    default: return std::nullopt;  // parameter lists and unknown encodings: not a final type's data
  }
  const std::uint32_t pad = data[3] & 3u;  // the options' padding bits, as Cyclone reads them
  auto n = static_cast<std::uint32_t>(size - 4);
  if (n < pad) return std::nullopt;
  n -= pad;
  // Cyclone normalises in place (byte swap) in the buffer of its serdata, which it allocates for
  // the whole payload, header included (serdata_default_new_size(size), ddsi_serdata_default.c),
  // but fills with the data after the header only: the data (n bytes, then the padding) is
  // followed by 4 bytes that are never written. This buffer has the same layout (the 4 bytes are
  // zeros here, whatever the heap held in a reader), then a guard.
  //
  // Cyclone 0.10.2's normaliser, in XCDR2 (8-byte values 4-aligned), checks that 4 bytes remain
  // for an 8-byte value (check_align_prim in ddsi_cdrstream.c tests 1 << alignment, not the
  // value's size), and 4n bytes for n of them (check_align_prim_many): it then byte-swaps in place
  // and dds_stream_read reads beyond the data. A single value overruns by at most the 4 spare
  // bytes; a sequence overruns by up to 4n. In a buffer of exactly n bytes (as this codec had) the
  // single value alone corrupted the heap. XCDR2 is skipped above; the guard makes any write
  // beyond Cyclone's own buffer in what remains a failure at once.
  constexpr std::size_t kCycloneSlack = 4;
  constexpr std::size_t kGuard = 16;
  constexpr char kGuardByte = 0x5a;
  const std::size_t alloc = n + pad + kCycloneSlack;
  std::vector<char> buf(alloc + kGuard, 0);
  std::memcpy(buf.data(), data + 4, n + pad);
  std::fill(buf.begin() + static_cast<std::ptrdiff_t>(alloc), buf.end(), kGuardByte);
  const auto guard_intact = [&] {
    return std::all_of(buf.begin() + static_cast<std::ptrdiff_t>(alloc), buf.end(),
                       [](char c) { return c == kGuardByte; });
  };
  std::uint32_t off = 0;
  const bool swap = little != (DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN);
  const std::uint32_t* ok = dds_stream_normalize_data(buf.data(), &off, n, swap, xcdr, desc.m_ops);
  // Beyond the 4 bytes, it would corrupt a real reader's heap: that is a finding, not noise.
  if (!guard_intact()) {
    std::fprintf(stderr, "wire fuzzer: %s: Cyclone's normaliser wrote beyond its serdata's buffer\n", desc.m_typename);
    std::abort();
  }
  if (ok == nullptr) return std::nullopt;
  W w;
  std::memset(&w, 0, sizeof w);
  dds_istream_t is;
  // As the reader does: the stream's size is what the normaliser consumed (which may exceed n).
  dds_istream_init(&is, off, buf.data(), xcdr);
  (void)dds_stream_read(&is, reinterpret_cast<char*>(&w), desc.m_ops);
  dds_istream_fini(&is);
  M m;
  dds::conv(w, m);
  dds_stream_free_sample(&w, desc.m_ops);
  return m;
}

template <typename M, typename W>
std::vector<std::uint8_t> encode(const M& m, const dds_topic_descriptor_t& desc) {
  W w;
  std::memset(&w, 0, sizeof w);
  dds::Scratch s;
  dds::conv(m, w, s);
  dds_ostream_t os;
  dds_ostream_init(&os, 0, 1);
  (void)dds_stream_write(&os, reinterpret_cast<const char*>(&w), desc.m_ops);
  std::vector<std::uint8_t> out = {0x00, DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN ? std::uint8_t{0x01} : std::uint8_t{0x00},
                                   0x00, 0x00};
  out.insert(out.end(), os.m_buffer, os.m_buffer + os.m_index);
  dds_ostream_fini(&os);
  return out;
}

}  // namespace

#define SWARM_FUZZ_CODEC(Type)                                                               \
  template <>                                                                                \
  std::optional<msg::Type> from_cdr<msg::Type>(const std::uint8_t* data, std::size_t size) { \
    return decode<msg::Type, swarm_msg_##Type>(data, size, swarm_msg_##Type##_desc);         \
  }                                                                                          \
  template <>                                                                                \
  std::vector<std::uint8_t> to_cdr<msg::Type>(const msg::Type& m) {                          \
    return encode<msg::Type, swarm_msg_##Type>(m, swarm_msg_##Type##_desc);                  \
  }

SWARM_FUZZ_CODEC(Pose)
SWARM_FUZZ_CODEC(Reading)
SWARM_FUZZ_CODEC(Measurement)
SWARM_FUZZ_CODEC(Clock)
SWARM_FUZZ_CODEC(GroupMessage)
SWARM_FUZZ_CODEC(GroupState)
SWARM_FUZZ_CODEC(GroupEstimate)
SWARM_FUZZ_CODEC(SwitchRequest)
SWARM_FUZZ_CODEC(Event)
SWARM_FUZZ_CODEC(TargetState)
SWARM_FUZZ_CODEC(PublisherReport)

#undef SWARM_FUZZ_CODEC

}  // namespace swarm::fuzz
