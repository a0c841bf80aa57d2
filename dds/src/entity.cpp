#include "swarm/dds/entity.hpp"

#include "swarm/dds/topics.hpp"

#include <string>

#include <atomic>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace swarm::dds {

DdsError::DdsError(const std::string& what, dds_return_t rc)
    : std::runtime_error("DDS: " + what + ": " + dds_strretcode(rc)), rc_(rc) {}

dds_entity_t check(dds_entity_t rc, const char* what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

namespace {
std::atomic<dds_domainid_t> g_default_domain{0};
std::atomic<Security> g_default_security{Security::plain};
std::atomic<Naming> g_default_naming{Naming::swarm};
// ROS 2's prefix of a topic's DDS name ("rt/" + the ROS name without its leading slash).
constexpr const char* kRos2TopicPrefix = "rt/";
// The participant QoS property that marks a secure-mode participant, so that writer_identity can
// tell from a reader alone (Cyclone ignores properties outside "dds.sec."; not propagated).
constexpr const char* kSecureProperty = "swarm.security";
constexpr const char* kAgentPrefix = "agent.";
}  // namespace
void set_default_domain(dds_domainid_t domain) { g_default_domain.store(domain); }
dds_domainid_t default_domain() { return g_default_domain.load(); }
void set_default_security(Security s) { g_default_security.store(s); }
Security default_security() { return g_default_security.load(); }
void set_default_naming(Naming n) { g_default_naming.store(n); }
Naming default_naming() { return g_default_naming.load(); }

std::string dds_topic_name(const std::string& name, Naming n) {
  return n == Naming::ros2 ? kRos2TopicPrefix + name : name;
}

std::string swarm_topic_name(const std::string& dds_name) {
  return dds_name.rfind(kRos2TopicPrefix, 0) == 0 ? dds_name.substr(3) : dds_name;
}

std::string process_partition(const std::string& identity) {
  if (identity.rfind("agent-", 0) == 0) return kAgentPrefix + identity.substr(6);
  return identity;
}

std::string partition_identity(const std::string& partition) {
  if (partition_agent(partition)) return "agent-" + partition.substr(6);
  return partition;
}

std::optional<std::uint32_t> partition_agent(const std::string& partition) {
  if (partition.rfind(kAgentPrefix, 0) != 0 || partition.size() == 6 || partition.size() > 16) return std::nullopt;
  if (partition.find_first_not_of("0123456789", 6) != std::string::npos) return std::nullopt;
  const unsigned long long id = std::stoull(partition.substr(6));
  if (id > UINT32_MAX) return std::nullopt;
  return static_cast<std::uint32_t>(id);
}

Participant::Participant(const ParticipantOptions& opts)
    : identity_(opts.identity), security_(opts.security), naming_(opts.naming) {
  if (security_ == Security::secure && identity_.empty())
    throw std::invalid_argument(
        "secure mode: a participant needs the identity of its process (its writers' partition)");
  ingress_->set_run(opts.agents, opts.max_steps);
  if (!opts.config.empty()) {
    // A domain this process already has (another participant of the same run, e.g. a bench's
    // probe beside the run's observer) keeps the configuration it was created with.
    const dds_entity_t d = dds_create_domain(opts.domain, opts.config.c_str());
    if (d != DDS_RETCODE_PRECONDITION_NOT_MET) {
      const std::string what = "create DDS domain " + std::to_string(opts.domain) + " with the run's configuration";
      domain_ = Entity(check(d, what.c_str()));
    }
  }
  dds_qos_t* qos = dds_create_qos();
  if (opts.lease.count() > 0)
    dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(static_cast<std::int64_t>(opts.lease.count())));
  if (security_ == Security::secure) dds_qset_prop(qos, kSecureProperty, "secure");
  const dds_entity_t p = dds_create_participant(opts.domain, qos, nullptr);
  dds_delete_qos(qos);
  p_ = Entity(
      check(p, security_ == Security::secure
                   ? "create participant in secure mode (are the credentials in CYCLONEDDS_URI's <Security> valid? "
                     "Cyclone's log says why not)"
                   : "create participant (is CYCLONEDDS_URI valid?)"));
  guard_ = Entity(check(dds_create_guardcondition(p_.get()), "create guard condition"));
  shared_ = std::make_shared<detail::SharedReaders>();
}

Participant::Participant(Participant& host, const ParticipantOptions& opts)
    : identity_(opts.identity), security_(host.security_), naming_(host.naming_), host_(&host) {
  if (security_ == Security::secure)
    throw std::invalid_argument("secure mode: one process per identity (a pack of agents needs plain mode)");
  ingress_->set_run(opts.agents, opts.max_steps);
  guard_ = Entity(check(dds_create_guardcondition(host.get()), "create guard condition"));
}

dds_entity_t Participant::topic(const dds_topic_descriptor_t* desc, const char* name) {
  if (host_) return host_->topic(desc, name);
  // (A pack's agents create their endpoints on one host from their own threads.)
  static std::mutex m;
  std::lock_guard lock(m);
  for (const auto& [n, t] : topics_)
    if (n == name) return t;
  const std::string dds_name = dds_topic_name(name, naming_);
  const dds_entity_t t = check(dds_create_topic(p_.get(), desc, dds_name.c_str(), nullptr, nullptr), dds_name.c_str());
  topics_.emplace_back(name, t);
  return t;
}

void Participant::interrupt() { dds_set_guardcondition(guard_.get(), true); }

namespace {
bool secure_reader(dds_entity_t reader) {
  const dds_entity_t p = dds_get_participant(reader);
  if (p < 0) return false;
  dds_qos_t* q = dds_create_qos();
  char* value = nullptr;
  const bool secure = dds_get_qos(p, q) == DDS_RETCODE_OK && dds_qget_prop(q, kSecureProperty, &value);
  dds_free(value);
  dds_delete_qos(q);
  return secure;
}
}  // namespace

std::string writer_partition(dds_entity_t reader, dds_instance_handle_t publication) {
  if (publication == 0) return {};
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (!ep) return {};
  std::string partition;
  uint32_t n = 0;
  char** ps = nullptr;
  if (ep->qos && dds_qget_partition(ep->qos, &n, &ps)) {
    if (n > 0 && ps[0]) partition = ps[0];
    for (uint32_t i = 0; i < n; ++i) dds_free(ps[i]);
    dds_free(ps);
  }
  dds_builtintopic_free_endpoint(ep);
  return partition;
}

std::optional<std::string> secure_identity(dds_entity_t reader, dds_instance_handle_t publication) {
  if (!secure_reader(reader)) return std::nullopt;
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (!ep) return std::nullopt;  // not matched (any more)
  dds_builtintopic_free_endpoint(ep);
  const std::string partition = writer_partition(reader, publication);
  if (partition.empty()) return std::string();
  // Readings travel in the partition of the agent they are for, and only the field service
  // may publish them (its permissions; docs/SECURITY.md).
  char topic[64] = "";
  if (partition_agent(partition) && dds_get_name(dds_get_topic(reader), topic, sizeof topic) >= 0 &&
      swarm_topic_name(topic) == Topic<msg::Reading>::name)
    return std::string("field_service");
  return partition_identity(partition);
}

std::string writer_identity(dds_entity_t reader, dds_instance_handle_t publication) {
  return matched_identity(reader, publication).value_or(std::string());
}

namespace detail {
namespace {
// ROS 2 naming declares XCDR1 (plain CDR), the representation of ROS 2's own endpoints, instead
// of leaving it to the type (swarm's @final types are XCDR1 anyway).
void set_representation(const Participant& p, dds_qos_t* q) {
  if (p.naming() != Naming::ros2) return;
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(q, 1, &xcdr1);
}

dds_entity_t partition_parent(Participant& p, const std::string& partition, bool publisher) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition1(q, partition.c_str());
  const dds_entity_t e =
      publisher ? dds_create_publisher(p.get(), q, nullptr) : dds_create_subscriber(p.get(), q, nullptr);
  dds_delete_qos(q);
  return check(e, publisher ? "create publisher" : "create subscriber");
}
}  // namespace

std::pair<dds_entity_t, dds_entity_t> make_writer(Participant& p, dds_entity_t topic, const dds_qos_t* qos,
                                                  const std::string& partition) {
  dds_qos_t* q = dds_create_qos();
  if (qos) dds_copy_qos(q, qos);
  if (!p.identity().empty()) dds_qset_userdata(q, p.identity().data(), p.identity().size());
  set_representation(p, q);
  dds_entity_t parent = p.get(), pub = 0;
  const std::string in =
      partition.empty() && p.security() == Security::secure ? process_partition(p.identity()) : partition;
  if (!in.empty()) parent = pub = partition_parent(p, in, true);
  const dds_entity_t w = dds_create_writer(parent, topic, q, nullptr);
  dds_delete_qos(q);
  if (w < 0 && pub) dds_delete(pub);
  if (w < 0 && p.security() == Security::secure) {
    char name[256] = "";
    dds_get_name(topic, name, sizeof name);
    const std::string what = std::string("create writer of ") + name + " in partition '" + in +
                             "' (secure mode: this process's permissions do not allow it?)";
    check(w, what.c_str());
  }
  check(w, "create writer");
  return {pub ? pub : w, w};
}

std::pair<dds_entity_t, dds_entity_t> make_reader(Participant& p, dds_entity_t topic, const dds_qos_t* qos,
                                                  const std::string& partition, bool keep_all) {
  const std::string in = partition.empty() && p.security() == Security::secure ? std::string("*") : partition;
  // A reader announces its process too, so that the world can tell the run's readers from an
  // outside observer's (swarm run --observers; docs/INTEROP.md).
  dds_qos_t* q = dds_create_qos();
  if (qos) dds_copy_qos(q, qos);
  if (keep_all) dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  if (!p.identity().empty()) dds_qset_userdata(q, p.identity().data(), p.identity().size());
  set_representation(p, q);
  if (in.empty()) {
    const dds_entity_t r = dds_create_reader(p.get(), topic, q, nullptr);
    dds_delete_qos(q);
    check(r, "create reader");
    return {r, r};
  }
  const dds_entity_t sub = partition_parent(p, in, false);
  const dds_entity_t r = dds_create_reader(sub, topic, q, nullptr);
  dds_delete_qos(q);
  if (r < 0) dds_delete(sub);
  return {sub, check(r, "create reader")};
}
}  // namespace detail

WaitSet::WaitSet(Participant& p) : ws_(check(dds_create_waitset(p.get()), "create waitset")) {
  check(dds_waitset_attach(ws_.get(), p.guard(), 0), "attach guard");
}

GuardCondition::GuardCondition(Participant& p)
    : g_(check(dds_create_guardcondition(p.get()), "create guard condition")) {}

void GuardCondition::set() { check(dds_set_guardcondition(g_.get(), true), "set guard condition"); }

bool GuardCondition::take() {
  bool was = false;
  check(dds_take_guardcondition(g_.get(), &was), "take guard condition");
  return was;
}

void WaitSet::attach(GuardCondition& g) { check(dds_waitset_attach(ws_.get(), g.get(), 0), "attach guard condition"); }

void WaitSet::attach_reader(dds_entity_t reader) {
  Entity rc(check(dds_create_readcondition(reader, DDS_ANY_STATE), "create read condition"));
  check(dds_waitset_attach(ws_.get(), rc.get(), 0), "attach read condition");
  conditions_.push_back(std::move(rc));
}

void WaitSet::attach_guard(dds_entity_t guard) {
  check(dds_waitset_attach(ws_.get(), guard, 0), "attach shared reader guard");
}

void WaitSet::attach_matches(dds_entity_t reader) {
  check(dds_set_status_mask(reader, DDS_SUBSCRIPTION_MATCHED_STATUS), "set status mask");
  check(dds_waitset_attach(ws_.get(), reader, 0), "attach reader status");
}

bool WaitSet::wait(std::chrono::nanoseconds timeout) {
  dds_attach_t xs[8];
  const auto n = dds_waitset_wait(ws_.get(), xs, 8, static_cast<dds_duration_t>(timeout.count()));
  check(n, "waitset wait");
  return n > 0;
}

}  // namespace swarm::dds
