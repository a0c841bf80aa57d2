#pragma once
// The Foxglove WebSocket protocol, server side (https://github.com/foxglove/ws-protocol,
// docs/spec.md, subprotocol "foxglove.websocket.v1"): the JSON text messages a server sends
// (serverInfo, advertise, status), the client's subscribe and unsubscribe, and the binary Message
// Data frame. And the channels `swarm view` advertises, with JSON schemas, and their messages for
// a frame of the run. Pure: bytes in, bytes out; the socket is server.cpp's.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "swarm/view/model.hpp"

namespace swarm::view::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
// The same protocol under the name Foxglove's SDK (foxglove_bridge 3.x) uses; today it is
// identical to foxglove.websocket.v1 but for its name (foxglove/ws-protocol's own stance).
inline constexpr const char* kSdkSubprotocol = "foxglove.sdk.v1";

// The subprotocol the server answers to a client's Sec-WebSocket-Protocol header (a comma
// separated list, RFC 6455 sec. 4.2.2): the first one it offers that this server speaks, compared
// token by token (so "xfoxglove.websocket.v1" is not taken for it); "" when it offers none.
std::string choose_subprotocol(std::string_view offered);
inline constexpr std::uint8_t kMessageDataOpcode = 0x01;

// The channels, with ids 1..9 in this order.
enum class ChannelId : std::uint32_t {
  Poses = 1,
  Readings,
  Measurements,
  Groups,
  Estimates,
  Events,
  Clock,
  Targets,
  Scene,  // foxglove.SceneUpdate: agents, trails, groups' centres and formations, sources, targets
};
struct Channel {
  ChannelId id;
  std::string topic;        // "/swarm/pose", ...
  std::string schema_name;  // "swarm.Pose", ..., "foxglove.SceneUpdate"
  std::string schema;       // a JSON schema (draft-07) of the payloads
};
const std::vector<Channel>& channels();

// {"op": "serverInfo", "name", "capabilities": [], "supportedEncodings": [], "metadata", "sessionId"}
std::string server_info(const std::string& name, const std::string& session_id, const nlohmann::json& metadata);
// {"op": "advertise", "channels": [{"id", "topic", "encoding": "json", "schemaName", "schema",
// "schemaEncoding": "jsonschema"}, ...]}
std::string advertise(const std::vector<Channel>& cs);
// {"op": "status", "level": 0 info | 1 warning | 2 error, "message"}
std::string status(int level, const std::string& message);

// What a client sent.
struct Subscribe {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  // (subscription id, channel id)
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
struct Other {
  std::string op;  // an op this server does not offer (it advertises no capability)
};
struct Malformed {
  std::string why;
};
using ClientMessage = std::variant<Subscribe, Unsubscribe, Other, Malformed>;
ClientMessage parse_client(std::string_view text);

// Message Data: opcode 0x01, uint32 subscription id, uint64 log time (ns), payload; little endian.
std::string message_data(std::uint32_t subscription_id, std::uint64_t log_time_ns, std::string_view payload);

struct Message {
  ChannelId channel;
  std::uint64_t log_time_ns = 0;
  std::string payload;  // JSON
};
// The messages of step `step` of the timeline (none if it has no frame), every channel's in the
// frame's order, the scene last. The scene draws every agent's trail over the last `trail` steps.
std::vector<Message> messages_at(const Timeline& t, std::int64_t step, const RunInfo& info, int trail = 30);

}  // namespace swarm::view::foxglove
