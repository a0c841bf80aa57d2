#include "swarm/dds/entity.hpp"

#include <string>

#include <atomic>
#include <cstring>

namespace swarm::dds {

DdsError::DdsError(const std::string& what, dds_return_t rc)
    : std::runtime_error("DDS: " + what + ": " + dds_strretcode(rc)), rc_(rc) {}

dds_entity_t check(dds_entity_t rc, const char* what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

namespace {
std::atomic<dds_domainid_t> g_default_domain{0};
}
void set_default_domain(dds_domainid_t domain) { g_default_domain.store(domain); }
dds_domainid_t default_domain() { return g_default_domain.load(); }

Participant::Participant(const ParticipantOptions& opts) : identity_(opts.identity) {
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
  const dds_entity_t p = dds_create_participant(opts.domain, qos, nullptr);
  dds_delete_qos(qos);
  p_ = Entity(check(p, "create participant (is CYCLONEDDS_URI valid?)"));
  guard_ = Entity(check(dds_create_guardcondition(p_.get()), "create guard condition"));
}

dds_entity_t Participant::topic(const dds_topic_descriptor_t* desc, const char* name) {
  for (const auto& [n, t] : topics_)
    if (n == name) return t;
  const dds_entity_t t = check(dds_create_topic(p_.get(), desc, name, nullptr, nullptr), name);
  topics_.emplace_back(name, t);
  return t;
}

void Participant::interrupt() { dds_set_guardcondition(guard_.get(), true); }

std::string writer_identity(dds_entity_t reader, dds_instance_handle_t publication) {
  return matched_identity(reader, publication).value_or(std::string());
}

namespace detail {
namespace {
dds_entity_t partition_parent(Participant& p, const std::string& partition, bool publisher) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_partition1(q, partition.c_str());
  const dds_entity_t e = publisher ? dds_create_publisher(p.get(), q, nullptr)
                                   : dds_create_subscriber(p.get(), q, nullptr);
  dds_delete_qos(q);
  return check(e, publisher ? "create publisher" : "create subscriber");
}
}  // namespace

std::pair<dds_entity_t, dds_entity_t> make_writer(Participant& p, dds_entity_t topic, const dds_qos_t* qos,
                                                  const std::string& partition) {
  dds_qos_t* q = dds_create_qos();
  if (qos) dds_copy_qos(q, qos);
  if (!p.identity().empty()) dds_qset_userdata(q, p.identity().data(), p.identity().size());
  dds_entity_t parent = p.get(), pub = 0;
  if (!partition.empty()) parent = pub = partition_parent(p, partition, true);
  const dds_entity_t w = dds_create_writer(parent, topic, q, nullptr);
  dds_delete_qos(q);
  if (w < 0 && pub) dds_delete(pub);
  check(w, "create writer");
  return {pub ? pub : w, w};
}

std::pair<dds_entity_t, dds_entity_t> make_reader(Participant& p, dds_entity_t topic, const dds_qos_t* qos,
                                                  const std::string& partition) {
  if (partition.empty()) {
    const dds_entity_t r = check(dds_create_reader(p.get(), topic, qos, nullptr), "create reader");
    return {r, r};
  }
  const dds_entity_t sub = partition_parent(p, partition, false);
  const dds_entity_t r = dds_create_reader(sub, topic, qos, nullptr);
  if (r < 0) dds_delete(sub);
  return {sub, check(r, "create reader")};
}
}  // namespace detail

WaitSet::WaitSet(Participant& p) : ws_(check(dds_create_waitset(p.get()), "create waitset")) {
  check(dds_waitset_attach(ws_.get(), p.guard(), 0), "attach guard");
}

void WaitSet::attach_reader(dds_entity_t reader) {
  Entity rc(check(dds_create_readcondition(reader, DDS_ANY_STATE), "create read condition"));
  check(dds_waitset_attach(ws_.get(), rc.get(), 0), "attach read condition");
  conditions_.push_back(std::move(rc));
}

bool WaitSet::wait(std::chrono::nanoseconds timeout) {
  dds_attach_t xs[8];
  const auto n = dds_waitset_wait(ws_.get(), xs, 8, static_cast<dds_duration_t>(timeout.count()));
  check(n, "waitset wait");
  return n > 0;
}

}  // namespace swarm::dds
