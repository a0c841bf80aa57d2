#pragma once
// CDR bytes <-> swarm messages, the way a Cyclone reader receives them and a Cyclone writer sends
// them: the 4-byte encapsulation header (CDR, either byte order; XCDR2 is skipped: wire_codec.cpp says why), Cyclone's
// own normaliser (dds_stream_normalize_data: bounds, string terminators, enum ranges, byte swap) and deserialiser
// (dds_stream_read) with the type's ops from idlc, then swarm_dds's own conversion to the C++ message
// (dds/src/topics.cpp, compiled into this library). A hostile peer controls exactly these bytes.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "swarm/messages.hpp"

namespace swarm::fuzz {

// The message a reader would take from `size` bytes of serialized data (header included), or
// nothing if Cyclone would drop the data as malformed.
template <typename M>
std::optional<M> from_cdr(const std::uint8_t* data, std::size_t size);
// The serialized data a writer would send for m (little-endian XCDR1, header included).
template <typename M>
std::vector<std::uint8_t> to_cdr(const M& m);

}  // namespace swarm::fuzz
