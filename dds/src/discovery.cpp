#include "swarm/dds/discovery.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "swarm/dds/entity.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/wire/ingress.hpp"

namespace swarm::dds {
namespace {

std::string hex(const dds_guid_t& g) {
  std::string out;
  char b[3];
  for (unsigned char v : g.v) {
    std::snprintf(b, sizeof b, "%02x", v);
    out += b;
  }
  return out;
}

DiscoveredEndpoint endpoint_of(const dds_builtintopic_endpoint_t& e) {
  DiscoveredEndpoint d;
  d.participant = hex(e.participant_key);
  d.guid = hex(e.key);
  d.topic = e.topic_name ? e.topic_name : "";
  // A run of ROS 2 naming: "rt/swarm/pose" is swarm/pose (the world's checks compare swarm names).
  if (dds::default_naming() == dds::Naming::ros2) d.topic = dds::swarm_topic_name(d.topic);
  if (e.qos) {
    void* data = nullptr;
    size_t size = 0;
    if (dds_qget_userdata(e.qos, &data, &size) && data) d.identity.assign(static_cast<const char*>(data), size);
    dds_free(data);
    uint32_t n = 0;
    char** ps = nullptr;
    if (dds_qget_partition(e.qos, &n, &ps)) {
      for (uint32_t i = 0; i < n; ++i) {
        if (ps[i]) d.partitions.emplace_back(ps[i]);
        dds_free(ps[i]);
      }
      dds_free(ps);
    }
    dds_reliability_kind_t kind = DDS_RELIABILITY_BEST_EFFORT;
    dds_duration_t blocking = 0;
    d.reliable = dds_qget_reliability(e.qos, &kind, &blocking) && kind == DDS_RELIABILITY_RELIABLE;
  }
  return d;
}

void take_into(dds_entity_t reader, std::map<dds_instance_handle_t, DiscoveredEndpoint>& out) {
  constexpr int kBatch = 64;
  for (;;) {
    void* samples[kBatch] = {nullptr};
    dds_sample_info_t info[kBatch];
    const dds_return_t n = dds_take(reader, samples, info, kBatch, kBatch);
    if (n <= 0) return;
    for (dds_return_t i = 0; i < n; ++i) {
      if (info[i].instance_state != DDS_IST_ALIVE) {
        out.erase(info[i].instance_handle);
      } else if (info[i].valid_data) {
        out[info[i].instance_handle] = endpoint_of(*static_cast<const dds_builtintopic_endpoint_t*>(samples[i]));
      }
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) return;
  }
}

}  // namespace

DomainDiscovery::DomainDiscovery(dds_entity_t participant)
    : sub_reader_(dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr)),
      pub_reader_(dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr)) {}

DomainDiscovery::~DomainDiscovery() {
  if (sub_reader_ > 0) dds_delete(sub_reader_);
  if (pub_reader_ > 0) dds_delete(pub_reader_);
}

void DomainDiscovery::update() {
  if (sub_reader_ > 0) take_into(sub_reader_, readers_);
  if (pub_reader_ > 0) take_into(pub_reader_, writers_);
}

bool is_run_identity(const std::string& identity) {
  const wire::Role r = wire::parse_identity(identity).role;
  return r != wire::Role::outsider && r != wire::Role::tool;  // a tool (bench, check) may observe
}

bool partitions_match(const std::vector<std::string>& partitions, const std::string& partition) {
  if (partitions.empty()) return partition.empty();
  for (const auto& p : partitions)
    if (p == partition || fnmatch(p.c_str(), partition.c_str(), 0) == 0) return true;
  return false;
}

namespace {
// Calls f with the endpoint data of every reader `writer` has matched, however many there are.
template <class F>
void for_each_matched_reader(dds_entity_t writer, F&& f) {
  const dds_return_t count = dds_get_matched_subscriptions(writer, nullptr, 0);
  if (count <= 0) return;
  std::vector<dds_instance_handle_t> handles(static_cast<std::size_t>(count) + 16);  // room for new matches
  const dds_return_t n = dds_get_matched_subscriptions(writer, handles.data(), handles.size());
  for (dds_return_t i = 0; i < n && static_cast<std::size_t>(i) < handles.size(); ++i) {
    dds_builtintopic_endpoint_t* e = dds_get_matched_subscription_data(writer, handles[static_cast<std::size_t>(i)]);
    if (!e) continue;
    f(*e);
    dds_builtintopic_free_endpoint(e);
  }
}
}  // namespace

std::set<std::string> matched_reader_guids(dds_entity_t writer) {
  std::set<std::string> out;
  for_each_matched_reader(writer, [&](const dds_builtintopic_endpoint_t& e) { out.insert(hex(e.key)); });
  return out;
}

std::set<std::string> matched_reader_identities(dds_entity_t writer) {
  std::set<std::string> out;
  for_each_matched_reader(writer, [&](const dds_builtintopic_endpoint_t& e) {
    void* data = nullptr;
    size_t size = 0;
    std::string identity;
    if (e.qos && dds_qget_userdata(e.qos, &data, &size) && data) identity.assign(static_cast<const char*>(data), size);
    dds_free(data);
    out.insert(identity);
  });
  return out;
}

ObserversStatus observers_status(const DomainDiscovery& d, const std::vector<ObservedWriter>& ours,
                                 const std::string& whose) {
  ObserversStatus st;
  std::set<std::string> own;
  for (const auto* m : {&d.readers(), &d.writers()})
    for (const auto& [h, e] : *m)
      if (is_run_identity(e.identity)) own.insert(e.participant);
  std::vector<std::set<std::string>> matched;
  matched.reserve(ours.size());
  for (const auto& w : ours) matched.push_back(matched_reader_guids(w.writer));
  std::map<std::string, std::vector<const DiscoveredEndpoint*>> outside;
  for (const auto& [h, e] : d.readers())
    if (!own.count(e.participant)) outside[e.participant].push_back(&e);
  for (const auto& [p, readers] : outside) {
    std::string lack;
    const bool reads_poses = std::any_of(readers.begin(), readers.end(), [](const DiscoveredEndpoint* r) {
      return r->topic == Topic<msg::Pose>::name && r->reliable && partitions_match(r->partitions, "");
    });
    if (!reads_poses) lack = "no reliable reader of swarm/pose in the default partition";
    for (const DiscoveredEndpoint* r : readers)
      for (std::size_t i = 0; i < ours.size(); ++i)
        if (r->topic == ours[i].topic && partitions_match(r->partitions, ours[i].partition) &&
            !matched[i].count(r->guid)) {
          lack += std::string(lack.empty() ? "" : ", ") + "its reader of " + ours[i].topic +
                  (ours[i].partition.empty() ? "" : " (" + ours[i].partition + ")") + " is not matched by " + whose +
                  "'s writer";
          break;
        }
    if (lack.empty())
      st.ready.push_back(p);
    else
      st.not_ready[p] = lack;
  }
  return st;
}

}  // namespace swarm::dds
