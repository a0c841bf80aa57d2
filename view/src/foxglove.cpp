#include "swarm/view/foxglove.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

namespace swarm::view::foxglove {

using json = nlohmann::json;
using ordered_json = nlohmann::ordered_json;

namespace {

ordered_json object_schema(const std::string& title, const ordered_json& props) {
  ordered_json s = {{"$schema", "http://json-schema.org/draft-07/schema#"}, {"title", title}, {"type", "object"}};
  s["properties"] = props;
  return s;
}
const ordered_json kNumber = {{"type", "number"}};
const ordered_json kInteger = {{"type", "integer"}};
const ordered_json kString = {{"type", "string"}};
const ordered_json kBool = {{"type", "boolean"}};
const ordered_json kTime = {{"type", "object"}, {"properties", {{"sec", kInteger}, {"nsec", kInteger}}}};
const ordered_json kVec3 = {{"type", "object"}, {"properties", {{"x", kNumber}, {"y", kNumber}, {"z", kNumber}}}};

std::string schema_text(const std::string& title, ordered_json props) {
  props["timestamp"] = kTime;
  return object_schema(title, props).dump();
}

// A reduced form of foxglove.SceneUpdate's published JSON schema: the fields this server fills.
std::string scene_schema() {
  const ordered_json colour = {{"type", "object"},
                               {"properties", {{"r", kNumber}, {"g", kNumber}, {"b", kNumber}, {"a", kNumber}}}};
  const ordered_json quat = {{"type", "object"},
                             {"properties", {{"x", kNumber}, {"y", kNumber}, {"z", kNumber}, {"w", kNumber}}}};
  const ordered_json pose = {{"type", "object"}, {"properties", {{"position", kVec3}, {"orientation", quat}}}};
  const ordered_json sphere = {{"type", "object"},
                               {"properties", {{"pose", pose}, {"size", kVec3}, {"color", colour}}}};
  const ordered_json line = {{"type", "object"},
                             {"properties",
                              {{"type", kInteger},
                               {"pose", pose},
                               {"thickness", kNumber},
                               {"scale_invariant", kBool},
                               {"points", {{"type", "array"}, {"items", kVec3}}},
                               {"color", colour},
                               {"colors", {{"type", "array"}, {"items", colour}}},
                               {"indices", {{"type", "array"}, {"items", kInteger}}}}}};
  const ordered_json text = {{"type", "object"},
                             {"properties",
                              {{"pose", pose},
                               {"billboard", kBool},
                               {"font_size", kNumber},
                               {"scale_invariant", kBool},
                               {"color", colour},
                               {"text", kString}}}};
  const ordered_json arr_any = {{"type", "array"}};
  const ordered_json entity = {{"type", "object"},
                               {"properties",
                                {{"timestamp", kTime},
                                 {"frame_id", kString},
                                 {"id", kString},
                                 {"lifetime", kTime},
                                 {"frame_locked", kBool},
                                 {"metadata", arr_any},
                                 {"arrows", arr_any},
                                 {"cubes", {{"type", "array"}, {"items", sphere}}},
                                 {"spheres", {{"type", "array"}, {"items", sphere}}},
                                 {"cylinders", arr_any},
                                 {"lines", {{"type", "array"}, {"items", line}}},
                                 {"triangles", arr_any},
                                 {"texts", {{"type", "array"}, {"items", text}}},
                                 {"models", arr_any}}}};
  return object_schema("foxglove.SceneUpdate",
                       {{"deletions", arr_any}, {"entities", {{"type", "array"}, {"items", entity}}}})
      .dump();
}

std::vector<Channel> make_channels() {
  const ordered_json ids = {{"type", "array"}, {"items", kInteger}};
  const ordered_json nullable = {{"type", {"number", "null"}}};
  return {
      {ChannelId::Poses, "/swarm/pose", "swarm.Pose",
       schema_text("swarm.Pose", {{"agent_id", kInteger},
                                  {"incarnation", kInteger},
                                  {"step", kInteger},
                                  {"time_s", kNumber},
                                  {"x", kNumber},
                                  {"y", kNumber},
                                  {"z", kNumber},
                                  {"vx", kNumber},
                                  {"vy", kNumber},
                                  {"vz", kNumber},
                                  {"heading", kNumber},
                                  {"mode", kString},
                                  {"group_id", kInteger}})},
      {ChannelId::Readings, "/swarm/reading", "swarm.Reading",
       schema_text("swarm.Reading", {{"agent_id", kInteger},
                                     {"step", kInteger},
                                     {"deliver_step", kInteger},
                                     {"x", kNumber},
                                     {"y", kNumber},
                                     {"z", kNumber},
                                     {"value", kNumber},
                                     {"latency_ms", kNumber},
                                     {"dropped", kBool}})},
      {ChannelId::Measurements, "/swarm/measurement", "swarm.Measurement",
       schema_text("swarm.Measurement", {{"agent_id", kInteger},
                                         {"step", kInteger},
                                         {"x", kNumber},
                                         {"y", kNumber},
                                         {"z", kNumber},
                                         {"value", kNumber},
                                         {"noise_variance", kNumber},
                                         {"group_id", kInteger}})},
      {ChannelId::Groups, "/swarm/group/state", "swarm.GroupState",
       schema_text("swarm.GroupState", {{"group_id", kInteger},
                                        {"step", kInteger},
                                        {"members", ids},
                                        {"estimator_id", kInteger},
                                        {"n_min", kInteger},
                                        {"dissolved", kBool},
                                        {"change", kString},
                                        {"reason", kString}})},
      {ChannelId::Estimates, "/swarm/group/estimate", "swarm.GroupEstimate",
       schema_text("swarm.GroupEstimate", {{"group_id", kInteger},
                                           {"step", kInteger},
                                           {"estimator_id", kInteger},
                                           {"cx", kNumber},
                                           {"cy", kNumber},
                                           {"cz", kNumber},
                                           {"value", kNumber},
                                           {"snr", kNumber},
                                           {"snr_threshold", nullable},
                                           {"covariance_trace", nullable},
                                           {"filter", kString}})},
      {ChannelId::Events, "/swarm/event", "swarm.Event",
       schema_text("swarm.Event", {{"source_id", kInteger},
                                   {"step", kInteger},
                                   {"time_s", kNumber},
                                   {"component", kString},
                                   {"kind", kString},
                                   {"severity", kInteger},
                                   {"detail", {{"description", "the event's details (JSON)"}}}})},
      {ChannelId::Clock, "/swarm/clock", "swarm.Clock",
       schema_text(
           "swarm.Clock",
           {{"step", kInteger}, {"time_s", kNumber}, {"live_agents", kInteger}, {"stop", kBool}, {"reason", kString}})},
      {ChannelId::Targets, "/swarm/target", "swarm.Target",
       schema_text("swarm.Target",
                   {{"target_id", kInteger}, {"step", kInteger}, {"x", kNumber}, {"y", kNumber}, {"z", kNumber}})},
      {ChannelId::Scene, "/swarm/scene", "foxglove.SceneUpdate", scene_schema()},
  };
}

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json opt(const std::optional<double>& v) { return v ? num(*v) : json(nullptr); }

std::uint64_t ns_of(double s) {
  return s > 0 && std::isfinite(s) ? static_cast<std::uint64_t>(std::llround(s * 1e9)) : 0;
}
json stamp(std::uint64_t ns) { return {{"sec", ns / 1000000000ull}, {"nsec", ns % 1000000000ull}}; }

// A row's log time: when the recorder took it; a row without one, the run's start plus its time.
std::uint64_t log_ns(double log_s, const RunInfo& info, double time_s) {
  if (log_s > 0) return ns_of(log_s);
  return ns_of(info.started_wall_s + std::max(0.0, time_s));
}

json vec(double x, double y, double z) { return {{"x", num(x)}, {"y", num(y)}, {"z", num(z)}}; }
json colour(double r, double g, double b, double a = 1.0) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }
json pose_at(double x, double y, double z) {
  return {{"position", vec(x, y, z)}, {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}};
}
json sphere(double x, double y, double z, double d, const json& c) {
  return {{"pose", pose_at(x, y, z)}, {"size", vec(d, d, d)}, {"color", c}};
}
json entity(const std::string& id, std::uint64_t ns) {
  return {{"timestamp", stamp(ns)},     {"frame_id", "world"},    {"id", id},
          {"lifetime", stamp(0)},       {"frame_locked", false},  {"metadata", json::array()},
          {"arrows", json::array()},    {"cubes", json::array()}, {"spheres", json::array()},
          {"cylinders", json::array()}, {"lines", json::array()}, {"triangles", json::array()},
          {"texts", json::array()},     {"models", json::array()}};
}
json line_strip(const json& points, const json& c, double thickness, bool loop = false) {
  json pts = points;
  if (loop && !pts.empty()) pts.push_back(pts.front());
  return {
      {"type", 0},  {"pose", pose_at(0, 0, 0)}, {"thickness", thickness},  {"scale_invariant", true}, {"points", pts},
      {"color", c}, {"colors", json::array()},  {"indices", json::array()}};
}
// The agent's colour by mode, as the page draws it.
json mode_colour(const std::string& mode) {
  if (mode == "cooperative") return colour(0.05, 0.55, 0.15);
  if (mode == "requesting") return colour(0.9, 0.55, 0.0);
  if (mode == "stopped") return colour(0.4, 0.4, 0.4);
  return colour(0.1, 0.35, 0.85);
}

std::string scene(const Timeline& t, const Frame& f, const RunInfo& info, int trail, std::uint64_t ns) {
  // Sizes in the field's units: a hundredth of the view's larger side.
  const double d = std::max(info.bounds.x1 - info.bounds.x0, info.bounds.y1 - info.bounds.y0) / 60.0;
  json agents = entity("agents", ns), trails = entity("trails", ns), groups = entity("groups", ns),
       sources = entity("sources", ns);
  std::map<std::int64_t, const PoseRow*> last;  // agent -> its newest pose of this step
  for (const auto& p : f.poses) last[p.agent] = &p;
  std::map<std::int64_t, std::vector<const PoseRow*>> members;  // group -> poses
  for (const auto& [a, p] : last) {
    agents["spheres"].push_back(sphere(p->x, p->y, p->z, d, mode_colour(p->mode)));
    agents["texts"].push_back({{"pose", pose_at(p->x, p->y, p->z + d)},
                               {"billboard", true},
                               {"font_size", 12},
                               {"scale_invariant", true},
                               {"color", colour(0, 0, 0)},
                               {"text", std::to_string(a)}});
    if (p->group != 0) members[p->group].push_back(p);
  }
  std::map<std::int64_t, json> paths;
  for (auto it = t.frames().lower_bound(f.step - trail); it != t.frames().end() && it->first <= f.step; ++it)
    for (const auto& p : it->second.poses) paths[p.agent].push_back(vec(p.x, p.y, p.z));
  for (auto& [a, pts] : paths)
    if (pts.size() > 1) trails["lines"].push_back(line_strip(pts, colour(0.1, 0.35, 0.85, 0.5), 1.5));
  for (auto& [g, ps] : members) {
    if (ps.size() < 2) continue;
    double mx = 0, my = 0;
    for (const auto* p : ps) mx += p->x, my += p->y;
    mx /= static_cast<double>(ps.size()), my /= static_cast<double>(ps.size());
    std::sort(ps.begin(), ps.end(), [&](const PoseRow* a, const PoseRow* b) {
      return std::atan2(a->y - my, a->x - mx) < std::atan2(b->y - my, b->x - mx);
    });
    json pts = json::array();
    for (const auto* p : ps) pts.push_back(vec(p->x, p->y, p->z));
    groups["lines"].push_back(line_strip(pts, colour(0.05, 0.55, 0.15, 0.9), 2.0, true));
  }
  for (const auto& e : f.estimates)
    groups["spheres"].push_back(sphere(e.cx, e.cy, e.cz, d * 0.7, colour(0.0, 0.0, 0.0)));
  for (const auto& s : info.sources)
    sources["cubes"].push_back(sphere(s.x, s.y, s.z, d * 1.2, colour(0.85, 0.05, 0.05)));
  for (const auto& tg : f.targets) sources["cubes"].push_back(sphere(tg.x, tg.y, tg.z, d, colour(0.75, 0.1, 0.55)));
  return json{{"deletions", json::array()}, {"entities", {agents, trails, groups, sources}}}.dump();
}

}  // namespace

const std::vector<Channel>& channels() {
  static const std::vector<Channel> cs = make_channels();
  return cs;
}

std::string server_info(const std::string& name, const std::string& session_id, const json& metadata) {
  json m = json::object();
  for (const auto& [k, v] : metadata.items())
    m[k] = v.is_string() ? v.get<std::string>() : v.dump();  // map<string, string>
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"supportedEncodings", json::array()},
              {"metadata", m},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise(const std::vector<Channel>& cs) {
  json list = json::array();
  for (const auto& c : cs)
    list.push_back({{"id", static_cast<std::uint32_t>(c.id)},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "jsonschema"}});
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status(int level, const std::string& message) {
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump();
}

ClientMessage parse_client(std::string_view text) {
  const json j = json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("op") || !j["op"].is_string()) return Malformed{"not a JSON object with an \"op\""};
  const std::string op = j["op"].get<std::string>();
  const auto u32 = [](const json& v) { return v.is_number_unsigned() && v.get<std::uint64_t>() <= 0xFFFFFFFFull; };
  if (op == "subscribe") {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array())
      return Malformed{"subscribe: no \"subscriptions\" array"};
    Subscribe s;
    for (const auto& e : j["subscriptions"]) {
      if (!e.is_object() || !e.contains("id") || !e.contains("channelId") || !u32(e["id"]) || !u32(e["channelId"]))
        return Malformed{"subscribe: a subscription without an unsigned \"id\" and \"channelId\""};
      s.subscriptions.emplace_back(e["id"].get<std::uint32_t>(), e["channelId"].get<std::uint32_t>());
    }
    return s;
  }
  if (op == "unsubscribe") {
    if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array())
      return Malformed{"unsubscribe: no \"subscriptionIds\" array"};
    Unsubscribe u;
    for (const auto& e : j["subscriptionIds"]) {
      if (!u32(e)) return Malformed{"unsubscribe: a subscription id that is not an unsigned 32-bit number"};
      u.subscription_ids.push_back(e.get<std::uint32_t>());
    }
    return u;
  }
  return Other{op};
}

std::string message_data(std::uint32_t subscription_id, std::uint64_t log_time_ns, std::string_view payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back(static_cast<char>(kMessageDataOpcode));
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((subscription_id >> (8 * i)) & 0xFF));
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((log_time_ns >> (8 * i)) & 0xFF));
  out.append(payload.data(), payload.size());
  return out;
}

std::vector<Message> messages_at(const Timeline& t, std::int64_t step, const RunInfo& info, int trail) {
  std::vector<Message> out;
  const auto it = t.frames().find(step);
  if (it == t.frames().end()) return out;
  const Frame& f = it->second;
  std::uint64_t latest = 0;
  const auto add = [&](ChannelId c, std::uint64_t ns, json j) {
    j["timestamp"] = stamp(ns);
    latest = std::max(latest, ns);
    out.push_back({c, ns, j.dump(-1, ' ', false, json::error_handler_t::replace)});
  };
  for (const auto& p : f.poses)
    add(ChannelId::Poses, log_ns(p.log_s, info, p.time_s),
        {{"agent_id", p.agent},
         {"incarnation", p.incarnation},
         {"step", p.step},
         {"time_s", num(p.time_s)},
         {"x", num(p.x)},
         {"y", num(p.y)},
         {"z", num(p.z)},
         {"vx", num(p.vx)},
         {"vy", num(p.vy)},
         {"vz", num(p.vz)},
         {"heading", num(p.heading)},
         {"mode", p.mode},
         {"group_id", p.group}});
  for (const auto& r : f.readings)
    add(ChannelId::Readings, log_ns(r.log_s, info, 0),
        {{"agent_id", r.agent},
         {"step", r.step},
         {"deliver_step", r.deliver_step},
         {"x", num(r.x)},
         {"y", num(r.y)},
         {"z", num(r.z)},
         {"value", num(r.value)},
         {"latency_ms", num(r.latency_ms)},
         {"dropped", r.dropped}});
  for (const auto& m : f.measurements)
    add(ChannelId::Measurements, log_ns(m.log_s, info, 0),
        {{"agent_id", m.agent},
         {"step", m.step},
         {"x", num(m.x)},
         {"y", num(m.y)},
         {"z", num(m.z)},
         {"value", num(m.value)},
         {"noise_variance", num(m.noise_variance)},
         {"group_id", m.group}});
  for (const auto& g : f.groups)
    add(ChannelId::Groups, log_ns(g.log_s, info, 0),
        {{"group_id", g.group},
         {"step", g.step},
         {"members", g.members},
         {"estimator_id", g.estimator},
         {"n_min", g.n_min},
         {"dissolved", g.dissolved},
         {"change", g.change},
         {"reason", g.reason}});
  for (const auto& e : f.estimates)
    add(ChannelId::Estimates, log_ns(e.log_s, info, 0),
        {{"group_id", e.group},
         {"step", e.step},
         {"estimator_id", e.estimator},
         {"cx", num(e.cx)},
         {"cy", num(e.cy)},
         {"cz", num(e.cz)},
         {"value", num(e.value)},
         {"snr", num(e.snr)},
         {"snr_threshold", opt(e.threshold)},
         {"covariance_trace", opt(e.covariance_trace)},
         {"filter", e.filter}});
  for (const auto& e : f.events) {
    json detail = json::parse(e.detail, nullptr, false);
    if (detail.is_discarded()) detail = e.detail;
    add(ChannelId::Events, log_ns(e.log_s, info, e.time_s),
        {{"source_id", e.source},
         {"step", e.step},
         {"time_s", num(e.time_s)},
         {"component", e.component},
         {"kind", e.kind},
         {"severity", e.severity},
         {"detail", detail}});
  }
  for (const auto& c : f.clock)
    add(ChannelId::Clock, log_ns(c.log_s, info, c.time_s),
        {{"step", c.step},
         {"time_s", num(c.time_s)},
         {"live_agents", c.live_agents},
         {"stop", c.stop},
         {"reason", c.reason}});
  for (const auto& g : f.targets)
    add(ChannelId::Targets, log_ns(g.log_s, info, 0),
        {{"target_id", g.target}, {"step", g.step}, {"x", num(g.x)}, {"y", num(g.y)}, {"z", num(g.z)}});
  if (!f.poses.empty()) {
    const std::uint64_t ns = latest;
    out.push_back({ChannelId::Scene, ns, scene(t, f, info, trail, ns)});
  }
  return out;
}

std::string choose_subprotocol(std::string_view offered) {
  while (!offered.empty()) {
    const std::size_t comma = offered.find(',');
    std::string_view token = offered.substr(0, comma);
    offered = comma == std::string_view::npos ? std::string_view{} : offered.substr(comma + 1);
    while (!token.empty() && (token.front() == ' ' || token.front() == '\t')) token.remove_prefix(1);
    while (!token.empty() && (token.back() == ' ' || token.back() == '\t')) token.remove_suffix(1);
    if (token == kSubprotocol || token == kSdkSubprotocol) return std::string(token);
  }
  return {};
}

}  // namespace swarm::view::foxglove
