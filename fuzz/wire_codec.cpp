// See wire_codec.hpp. swarm_dds's conversions live in an anonymous namespace of topics.cpp, so that
// file is compiled into this one: the fuzzers test the conversions the processes use, not a copy.
#include "../dds/src/topics.cpp"  // NOLINT(bugprone-suspicious-include)

#include <dds/ddsi/ddsi_cdrstream.h>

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
  std::uint32_t xcdr = 1;
  switch (id) {
    case kCdrBe: break;
    case kCdrLe: little = true; break;
    case kCdr2Be: xcdr = 2; break;
    case kCdr2Le: little = true; xcdr = 2; break;
    default: return std::nullopt;  // parameter lists and unknown encodings: not a final type's data
  }
  const std::uint32_t pad = data[3] & 3u;  // the options' padding bits, as Cyclone reads them
  auto n = static_cast<std::uint32_t>(size - 4);
  if (n < pad) return std::nullopt;
  n -= pad;
  // Cyclone normalises in place (byte swap); its own buffer has the received size (and is never
  // null, not even for no bytes).
  std::vector<char> buf(std::max<std::uint32_t>(n, 1));
  std::memcpy(buf.data(), data + 4, n);
  std::uint32_t off = 0;
  const bool swap = little != (DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN);
  if (dds_stream_normalize_data(buf.data(), &off, n, swap, xcdr, desc.m_ops) == nullptr) return std::nullopt;
  W w;
  std::memset(&w, 0, sizeof w);
  dds_istream_t is;
  dds_istream_init(&is, n, buf.data(), xcdr);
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
  std::vector<std::uint8_t> out = {0x00, DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN ? std::uint8_t{0x01} : std::uint8_t{0x00}, 0x00, 0x00};
  out.insert(out.end(), os.m_buffer, os.m_buffer + os.m_index);
  dds_ostream_fini(&os);
  return out;
}

}  // namespace

#define SWARM_FUZZ_CODEC(Type)                                                             \
  template <>                                                                              \
  std::optional<msg::Type> from_cdr<msg::Type>(const std::uint8_t* data, std::size_t size) { \
    return decode<msg::Type, swarm_msg_##Type>(data, size, swarm_msg_##Type##_desc);       \
  }                                                                                        \
  template <>                                                                              \
  std::vector<std::uint8_t> to_cdr<msg::Type>(const msg::Type& m) {                         \
    return encode<msg::Type, swarm_msg_##Type>(m, swarm_msg_##Type##_desc);                \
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
