#pragma once
// RAII over Cyclone DDS entities, and typed readers and writers of swarm's messages.
#include <dds/dds.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "swarm/dds/fault_gate.hpp"
#include "swarm/dds/ingress.hpp"

namespace swarm::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t rc);
  dds_return_t code() const { return rc_; }

 private:
  dds_return_t rc_;
};

// Throws DdsError when rc (an entity handle or return code) is negative.
dds_entity_t check(dds_entity_t rc, const char* what);

// Owns one dds_entity_t; deleting it deletes its children.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& o) noexcept : e_(std::exchange(o.e_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      e_ = std::exchange(o.e_, 0);
    }
    return *this;
  }
  ~Entity() { reset(); }
  void reset() {
    if (e_ > 0) dds_delete(e_);
    e_ = 0;
  }
  dds_entity_t get() const { return e_; }
  explicit operator bool() const { return e_ > 0; }

 private:
  dds_entity_t e_ = 0;
};

// Which topic a message type travels on, and how (see docs/ARCHITECTURE.md, "Topics and QoS").
// Specialised in topics.hpp: `static constexpr const char* name;` and `static const dds_qos_t* qos();`
template <typename M>
struct Topic;

// The DDS domain this process's participants join unless told otherwise: set once from the
// process's --domain flag (swarm run gives every run its own domain, so that concurrent runs on
// one machine never see each other).
void set_default_domain(dds_domainid_t domain);
dds_domainid_t default_domain();

// Plain: the open wire (no partitions beyond the readings' "agent.N"; outside DDS
// readers read it as is, docs/INTEROP.md). Secure: DDS Security (the domain's configuration holds
// this process's credentials, swarm_security), and because DDS permissions are per topic and
// partition, not per key, every writer goes in its process's own partition (process_partition:
// "agent.3", "field_service", "launcher"), which its signed permissions alone allow it to publish
// in, and every reader reads all partitions ("*"). A reader then knows the writer of a sample from
// the writer's partition (writer_identity), and the ingress check (ingress.hpp) rejects a sample
// whose agent is not that writer's. docs/SECURITY.md, "Secure mode".
enum class Security { plain, secure };
// Set once from the process's --security flag (runtime::apply_process_flags).
void set_default_security(Security s);
Security default_security();
// The partition of a process's writers in secure mode: "agent-3" -> "agent.3", any other
// identity as it is ("field_service").
std::string process_partition(const std::string& identity);
// The identity whose writers use `partition` (process_partition's inverse; "agent.3" -> "agent-3").
std::string partition_identity(const std::string& partition);
// The agent whose writers use `partition` ("agent.3" -> 3), if it is an agent's.
std::optional<std::uint32_t> partition_agent(const std::string& partition);

// Names on the wire. swarm: topics "swarm/pose", types "swarm::msg::Pose" (idl/swarm.idl).
// ros2: ROS 2's conventions, so that ROS 2 tools see the run: topics "rt/swarm/pose" (the ROS
// name /swarm/pose), types "swarm_msgs::msg::dds_::Pose_" (ros2/swarm_msgs), XCDR1 declared, the
// same QoS, and the launcher mirrors poses, readings and estimates into ROS 2's standard messages
// (ros2_mirror.hpp). The samples are the same bytes either way. Every process of a run uses the
// run's naming (`swarm run --ros2`, scenario `dds: {naming: ros2}`; docs/INTEROP.md, "ROS 2").
enum class Naming { swarm, ros2 };
// Set once from the process's --dds-naming flag (runtime::apply_process_flags).
void set_default_naming(Naming n);
Naming default_naming();
// The DDS topic name of swarm topic `name` ("swarm/pose") under naming `n` ("rt/swarm/pose").
std::string dds_topic_name(const std::string& name, Naming n);
// The swarm topic name of a DDS topic name of either naming ("rt/swarm/pose" -> "swarm/pose").
std::string swarm_topic_name(const std::string& dds_name);

struct ParticipantOptions {
  dds_domainid_t domain = default_domain();
  // Liveliness lease of the participant: a process that dies or is paused for longer is
  // declared gone by every peer (its instances become NOT_ALIVE). 0: the config's
  // Discovery/LeaseDuration (5 s in the shipped deploy/cyclonedds.xml).
  std::chrono::milliseconds lease{0};
  // The Cyclone configuration of this participant's domain (a file:// URI, inline XML, or a
  // comma-separated list of them, as CYCLONEDDS_URI takes), instead of the process's
  // CYCLONEDDS_URI: a process that runs several runs one after another (swarm sweep --mode dds)
  // passes each run's own. Empty: the environment's. (A domain that this process has already
  // created keeps its configuration.)
  std::string config;
  // The process this participant speaks for ("agent-3", "field_service", ...), carried in the
  // USER_DATA of every writer it creates, so that a reader can tell who wrote a sample from its
  // publication handle (writer_identity) instead of trusting the sample's own fields.
  std::string identity;
  // The run, for the ingress checks of this participant's readers (ingress.hpp): its agent count
  // and step limit. 0: unknown (agent ids and steps are then only bounded by what is seen).
  std::uint32_t agents = 0;
  std::uint64_t max_steps = 0;
  // Secure: every writer in process_partition(identity), readers in "*" (see Security).
  Security security = default_security();
  // The names of every topic and type this participant creates (Participant::topic).
  Naming naming = default_naming();
};

namespace detail {
class SharedReaders;
}

class Participant {
 public:
  explicit Participant(const ParticipantOptions& opts = {});
  // Pack mode (swarm-agent --ids): a view of `host`'s DDS participant that speaks for another
  // process identity (opts.identity, e.g. "agent-5"): the writers and readers created on it carry
  // that identity in their USER_DATA, it has its own guard condition and ingress state (opts'
  // agents and max_steps), and it shares the host's DDS participant (and so its lease), domain
  // and topics. Deleting the view deletes only what was created on it. The host must outlive it.
  Participant(Participant& host, const ParticipantOptions& opts);
  dds_entity_t get() const { return host_ ? host_->get() : p_.get(); }
  // Topic entity of swarm topic `name` ("swarm/pose") with type `desc`, created once per
  // participant, under the DDS name of the participant's naming (dds_topic_name). `desc` must be
  // of that naming too (Wire<M>::descriptor(naming())).
  dds_entity_t topic(const dds_topic_descriptor_t* desc, const char* name);
  Naming naming() const { return naming_; }
  // Wake up every WaitSet::wait of this participant's wait sets (e.g. from a signal handler
  // thread). Thread-safe.
  void interrupt();
  dds_entity_t guard() const { return guard_.get(); }
  const std::string& identity() const { return identity_; }
  Security security() const { return security_; }
  // The ingress state of this participant's readers: rejections counted so far, the handler that
  // hears of each new (writer, reason), the run's agent count.
  Ingress& ingress() { return *ingress_; }
  const std::shared_ptr<Ingress>& ingress_ptr() const { return ingress_; }
  // Pack mode: a view's host (nullptr: this participant is its process's own), and the readers
  // its views share (Reader with Sharing::pack).
  Participant* host() const { return host_; }
  detail::SharedReaders& shared_readers() { return host_ ? host_->shared_readers() : *shared_; }

 private:
  std::string identity_;
  Security security_ = Security::plain;
  Naming naming_ = Naming::swarm;
  std::shared_ptr<Ingress> ingress_ = std::make_shared<Ingress>();
  Participant* host_ = nullptr;  // a view's host (its topics, its DDS participant)
  // A view's own entities (its endpoints' publishers and subscribers are their owners'); a host's
  // are its participant's children.
  Entity domain_;  // with ParticipantOptions::config: the domain created with it (deleted last)
  Entity p_;
  Entity guard_;
  std::vector<std::pair<std::string, dds_entity_t>> topics_;
  std::shared_ptr<detail::SharedReaders> shared_;  // a host's (not a view's)
};

// A sample as read, with the parts of its sample info that callers use.
template <typename M>
struct Sample {
  M data;
  bool valid = true;  // false: instance state change only (no data)
  bool alive = true;  // instance is ALIVE
  dds_instance_handle_t publication = 0;
  dds_instance_handle_t instance = 0;
  std::int64_t source_timestamp_ns = 0;
};

// The identity (ParticipantOptions::identity) of the writer of publication `publication` that
// `reader` has matched; empty when the writer announced none or is not matched (any more). In
// secure mode it is the identity of the writer's partition (partition_identity), which the
// writer's signed permissions vouch for, not the USER_DATA it announced.
std::string writer_identity(dds_entity_t reader, dds_instance_handle_t publication);
// The partition of a matched publication (its first; empty: the default partition or unknown).
std::string writer_partition(dds_entity_t reader, dds_instance_handle_t publication);

// Secure mode: the identity of the writer of `publication` from its partition, which its signed
// permissions alone allow it to publish in (the readings' "agent.N" partition: "field_service");
// nullopt when `reader`'s participant is not a secure one, or the publication is not matched.
std::optional<std::string> secure_identity(dds_entity_t reader, dds_instance_handle_t publication);

namespace detail {
// With a non-empty partition, the endpoint lives in its own publisher/subscriber of that
// partition (e.g. "agent.7" for one agent's readings; "*" matches every partition). The
// returned pair is {owned entity (endpoint or its publisher/subscriber), endpoint}.
std::pair<dds_entity_t, dds_entity_t> make_writer(Participant& p, dds_entity_t topic, const dds_qos_t* qos,
                                                  const std::string& partition);
std::pair<dds_entity_t, dds_entity_t> make_reader(Participant& p, dds_entity_t topic, const dds_qos_t* qos,
                                                  const std::string& partition, bool keep_all = false);

}  // namespace detail

// A reader's history: the topic's (its KEEP_LAST depth, for a consumer that wants the newest), or
// KEEP_ALL, for one that takes on a period and must see every sample (the launcher's observer).
enum class History { Topic, KeepAll };

// The generated-C side of topic M, implemented in topics.cpp (swarm.h stays private). The
// descriptor is swarm.idl's or, for Naming::ros2, its ROS 2 layout's (binary-identical C types,
// so write and take are the same code for both).
template <typename M>
struct Wire {
  static const dds_topic_descriptor_t* descriptor(Naming n);
  static dds_return_t write(dds_entity_t writer, const M& m);
  static dds_return_t dispose(dds_entity_t writer, const M& m);
  static dds_return_t take(dds_entity_t reader, std::vector<Sample<M>>& out, std::size_t max);
};

// T: the topic (name and QoS); by default M's own (topics.hpp). Another T carries the same type
// under another name (PresenceTopic).
template <typename M, typename T = Topic<M>>
class Writer {
 public:
  explicit Writer(Participant& p, const std::string& partition = {}) {
    auto [owned, w] = detail::make_writer(p, p.topic(Wire<M>::descriptor(p.naming()), T::name), T::qos(), partition);
    owned_ = Entity(owned);
    w_ = w;
    if constexpr (std::is_same_v<M, msg::Clock>) ingress_ = p.ingress_ptr();
  }
  // Publishes m; throws DdsError on failure. The fault layer (fault_gate.hpp) may drop or delay it.
  void write(const M& m) {
    if constexpr (std::is_same_v<M, msg::Clock>) ingress_->clock_written(m.step, m.lockstep);
    if (detail::faults_active()) [[unlikely]] {
      const faults::Decision d =
          detail::decide_write(T::name, detail::sender_of(m), detail::step_of(m), detail::seq_of(m));
      if (d.drop) {
        ++fault_dropped_;
        if constexpr (!detail::has_drop_marker<M>)
          return;  // not sent: not counted as written
        else {
          M marker = m;
          marker.dropped = true;
          check(Wire<M>::write(w_, marker), T::name);
          ++written_;
          return;
        }
      }
      if (d.delay_ms > 0) {
        detail::defer(d.delay_ms, [w = w_, copy = m] { (void)Wire<M>::write(w, copy); });
        ++written_;
        ++fault_delayed_;
        return;
      }
    }
    check(Wire<M>::write(w_, m), T::name);
    ++written_;
  }
  // Samples the fault layer dropped / delayed.
  std::uint64_t fault_dropped() const { return fault_dropped_; }
  std::uint64_t fault_delayed() const { return fault_delayed_; }
  // Disposes the instance of m (its key), e.g. a group that ended.
  void dispose(const M& m) { check(Wire<M>::dispose(w_, m), T::name); }
  std::uint64_t written() const { return written_; }
  std::uint32_t matched_readers() const {
    dds_publication_matched_status_t st{};
    dds_get_publication_matched_status(w_, &st);
    return st.current_count;
  }
  dds_entity_t get() const { return w_; }

 private:
  Entity owned_;
  dds_entity_t w_ = 0;
  std::uint64_t written_ = 0;
  std::uint64_t fault_dropped_ = 0, fault_delayed_ = 0;
  std::shared_ptr<Ingress> ingress_;  // Clock only: the step this process's checks compare with
};

// Pack mode: may a reader created on a view of a pack's participant share one DDS reader with
// the pack's other views? Sharing::pack: yes, for a reader of the default partition with the
// topic's history that the views take from wait sets (not a DataListener). Each view's reader
// then gets every sample of the one DDS reader (its own copy, kept to the topic's depth per
// instance, as a reader of its own would), checked by its own ingress gate: the view cannot tell
// the difference, and a peer's writer of a topic every agent reads is matched by one reader per
// pack instead of one per agent (K-fold fewer matches, acknowledgements and heartbeats; README
// "Performance" (h)). Ignored on a participant of its own. docs/ARCHITECTURE.md, "Pack mode".
enum class Sharing { own, pack };

namespace detail {
// The host's shared readers, one per topic, kept while a view's reader uses it.
class SharedReaders {
 public:
  template <typename S, typename Make>
  std::shared_ptr<S> get(const std::string& key, Make make) {
    std::lock_guard lock(mu_);
    std::weak_ptr<void>& slot = readers_[key];
    if (auto s = slot.lock()) return std::static_pointer_cast<S>(s);
    std::shared_ptr<S> s = make();
    slot = s;
    return s;
  }

 private:
  std::mutex mu_;
  std::map<std::string, std::weak_ptr<void>> readers_;
};

// One DDS reader of topic T on a pack's host, whose samples every view's reader (a tap) gets.
// Cyclone's listener takes them as they arrive, in whichever thread delivers them, and hands a
// copy to each tap, whose guard condition wakes the view's wait sets. Nothing here writes or
// blocks on anything but its own short locks, so a delivery inside a pack member's own write
// (Cyclone delivers a local sample in the writer's thread) cannot wait for itself.
template <typename M, typename T>
class SharedReader {
 public:
  struct Tap {
    std::mutex mu;
    std::deque<Sample<M>> queue;
    std::unordered_map<dds_instance_handle_t, std::uint32_t> per_instance;  // valid samples queued
    Entity guard;                                                           // set while queue has samples
    std::uint64_t overflowed = 0;
  };
  // At most this many samples wait for a view that does not take (a paused agent of a keep-all
  // topic); the oldest go first.
  static constexpr std::size_t kMaxQueued = 65536;
  static constexpr std::size_t kBatch = 256;  // taken from the DDS reader at a time

  SharedReader(Participant& host, dds_entity_t topic) {
    auto [owned, r] = make_reader(host, topic, T::qos(), {}, false);
    owned_ = Entity(owned);
    r_ = r;
    dds_history_kind_t kind = DDS_HISTORY_KEEP_LAST;
    int32_t depth = 1;
    if (dds_qget_history(T::qos(), &kind, &depth) && kind == DDS_HISTORY_KEEP_LAST && depth > 0)
      depth_ = static_cast<std::uint32_t>(depth);
    dds_durability_kind_t dur = DDS_DURABILITY_VOLATILE;
    // A view that comes after the shared reader has taken a transient-local topic's history gets
    // it from here, as a reader of its own would from the writers.
    replay_ = depth_ > 0 && dds_qget_durability(T::qos(), &dur) && dur != DDS_DURABILITY_VOLATILE;
    listener_ = dds_create_listener(this);
    dds_lset_data_available(listener_, &SharedReader::on_data_available);
    check(dds_set_listener(r_, listener_), "set shared reader listener");
    pump();  // what arrived before the listener was set
  }
  SharedReader(const SharedReader&) = delete;
  SharedReader& operator=(const SharedReader&) = delete;
  ~SharedReader() {
    (void)dds_set_listener(r_, nullptr);  // returns once a running callback has returned
    dds_delete_listener(listener_);
  }
  dds_entity_t get() const { return r_; }

  // A new view's tap, with the history a late reader of its own would get.
  std::shared_ptr<Tap> add(Participant& view) {
    auto t = std::make_shared<Tap>();
    t->guard = Entity(check(dds_create_guardcondition(view.get()), "create shared reader guard"));
    std::lock_guard lock(mu_);
    if (replay_) {
      std::vector<std::pair<std::uint64_t, const Sample<M>*>> kept;
      for (const auto& [h, v] : history_)
        for (const auto& [seq, s] : v) kept.emplace_back(seq, &s);
      std::sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      for (const auto& k : kept) push(*t, *k.second);
      if (!t->queue.empty()) dds_set_guardcondition(t->guard.get(), true);
    }
    taps_.push_back(t);
    return t;
  }
  // Moves up to `max` of the tap's samples to `out`, oldest first.
  void take(Tap& t, std::vector<Sample<M>>& out, std::size_t max) {
    bool was = false;
    (void)dds_take_guardcondition(t.guard.get(), &was);
    std::lock_guard lock(t.mu);
    while (!t.queue.empty() && out.size() < max) {
      Sample<M>& s = t.queue.front();
      if (s.valid) unqueue(t, s.instance);
      out.push_back(std::move(s));
      t.queue.pop_front();
    }
    if (!t.queue.empty()) dds_set_guardcondition(t.guard.get(), true);
  }
  // The identity of the writer of `publication`, learnt while it was matched.
  std::optional<std::string> identity(dds_instance_handle_t publication) {
    std::lock_guard lock(ids_mu_);
    learn_writers();
    if (const auto it = ids_.find(publication); it != ids_.end()) return it->second;
    return matched_identity(r_, publication);
  }

 private:
  static void on_data_available(dds_entity_t, void* arg) { static_cast<SharedReader*>(arg)->pump(); }
  void pump() {
    {
      std::lock_guard lock(ids_mu_);
      learn_writers();  // before the samples are taken, while their writers are matched
    }
    std::lock_guard lock(mu_);
    for (;;) {
      batch_.clear();
      if (Wire<M>::take(r_, batch_, kBatch) < 0 || batch_.empty()) break;
      if (replay_)
        for (const auto& s : batch_) keep(s);
      std::erase_if(taps_, [](const std::weak_ptr<Tap>& w) { return w.expired(); });
      for (const auto& w : taps_) {
        const auto t = w.lock();
        if (!t) continue;
        {
          std::lock_guard tl(t->mu);
          for (const auto& s : batch_) push(*t, s);
        }
        dds_set_guardcondition(t->guard.get(), true);
      }
      if (batch_.size() < kBatch) break;
    }
  }
  // (under ids_mu_) the identities of writers matched since the last call.
  void learn_writers() {
    dds_subscription_matched_status_t st{};
    if (dds_get_subscription_matched_status(r_, &st) < 0 || st.total_count == seen_total_) return;
    seen_total_ = st.total_count;
    std::vector<dds_instance_handle_t> hs(std::max<std::uint32_t>(st.current_count, 1) + 16);
    const dds_return_t n = dds_get_matched_publications(r_, hs.data(), hs.size());
    for (dds_return_t i = 0; i < n && static_cast<std::size_t>(i) < hs.size(); ++i)
      if (!ids_.count(hs[i]))
        if (auto id = matched_identity(r_, hs[i])) ids_.emplace(hs[i], std::move(*id));
  }
  // (under mu_) the newest `depth_` samples of each instance, for views that come later.
  void keep(const Sample<M>& s) {
    if (!s.valid) {
      if (!s.alive) history_.erase(s.instance);
      return;
    }
    auto& v = history_[s.instance];
    v.emplace_back(++seq_, s);
    if (v.size() > depth_) v.pop_front();
  }
  // (under the tap's lock) the topic's KEEP_LAST depth per instance, as a reader's history keeps.
  void push(Tap& t, const Sample<M>& s) {
    if (s.valid && depth_ > 0 && t.per_instance[s.instance] >= depth_) {
      const auto it = std::find_if(t.queue.begin(), t.queue.end(),
                                   [&](const Sample<M>& q) { return q.valid && q.instance == s.instance; });
      if (it != t.queue.end()) {
        t.queue.erase(it);
        unqueue(t, s.instance);
      }
    }
    if (t.queue.size() >= kMaxQueued) {
      if (t.queue.front().valid) unqueue(t, t.queue.front().instance);
      t.queue.pop_front();
      ++t.overflowed;
    }
    t.queue.push_back(s);
    if (s.valid) ++t.per_instance[s.instance];
  }
  static void unqueue(Tap& t, dds_instance_handle_t h) {
    const auto it = t.per_instance.find(h);
    if (it != t.per_instance.end() && --it->second == 0) t.per_instance.erase(it);
  }

  Entity owned_;
  dds_entity_t r_ = 0;
  dds_listener_t* listener_ = nullptr;
  std::uint32_t depth_ = 0;  // 0: keep all
  bool replay_ = false;
  std::mutex mu_;  // taps_, batch_, history_ (a tap's queue: its own lock, taken after this one)
  std::vector<std::weak_ptr<Tap>> taps_;
  std::vector<Sample<M>> batch_;
  std::unordered_map<dds_instance_handle_t, std::deque<std::pair<std::uint64_t, Sample<M>>>> history_;
  std::uint64_t seq_ = 0;
  std::mutex ids_mu_;
  std::uint32_t seen_total_ = 0;
  std::unordered_map<dds_instance_handle_t, std::string> ids_;
};
}  // namespace detail

template <typename M, typename T = Topic<M>>
class Reader {
 public:
  explicit Reader(Participant& p, const std::string& partition = {}, History h = History::Topic,
                  Sharing sharing = Sharing::own) {
    const dds_entity_t topic = p.topic(Wire<M>::descriptor(p.naming()), T::name);
    if (sharing == Sharing::pack && p.host() && partition.empty() && h == History::Topic) {
      shared_ = p.shared_readers().get<detail::SharedReader<M, T>>(
          T::name, [&] { return std::make_shared<detail::SharedReader<M, T>>(*p.host(), topic); });
      tap_ = shared_->add(p);
      r_ = shared_->get();
      gate_ = IngressGate<M, T>(p.ingress_ptr(), r_);
      gate_.set_resolver([s = shared_.get()](dds_instance_handle_t pub) { return s->identity(pub); });
      return;
    }
    auto [owned, r] = detail::make_reader(p, topic, T::qos(), partition, h == History::KeepAll);
    owned_ = Entity(owned);
    r_ = r;
    gate_ = IngressGate<M, T>(p.ingress_ptr(), r_);
  }
  // Takes up to `max` samples (data and instance-state notifications, e.g. a writer that died)
  // that pass the topic's ingress check (ingress.hpp); the others are dropped and counted.
  std::vector<Sample<M>> take(std::size_t max = 1024) {
    std::vector<Sample<M>> out;
    if (tap_)
      shared_->take(*tap_, out, max);
    else
      check(Wire<M>::take(r_, out, max), T::name);
    gate_.filter(out);
    if (detail::faults_active()) [[unlikely]] {
      // A partition: samples from agents on the other side never reach this process.
      std::erase_if(out, [this](const Sample<M>& s) {
        const bool hide = s.valid && detail::ignore_read(T::name, detail::sender_of(s.data), detail::step_of(s.data));
        fault_ignored_ += hide ? 1 : 0;
        return hide;
      });
    }
    for (const auto& s : out) received_ += s.valid ? 1 : 0;
    return out;
  }
  // Learns the identities of the writers matched now (take does it too, when it has samples): a
  // sample whose writer is gone before it is taken keeps its writer's identity.
  void resolve_publications() { gate_.refresh(); }
  // Samples the fault layer hid (a partition).
  std::uint64_t fault_ignored() const { return fault_ignored_; }
  // Samples the ingress check rejected.
  std::uint64_t rejected() const { return gate_.rejected(); }
  std::uint64_t received() const { return received_; }
  std::uint32_t matched_writers() const {
    dds_subscription_matched_status_t st{};
    dds_get_subscription_matched_status(r_, &st);
    return st.current_count;
  }
  // The DDS reader (a pack's shared one, for a reader with Sharing::pack on a view).
  dds_entity_t get() const { return r_; }
  // A shared reader's view: the guard condition set while it has samples, which wait sets
  // attach instead of the reader (0: a reader of its own).
  dds_entity_t shared_guard() const { return tap_ ? tap_->guard.get() : 0; }
  // Samples a view that did not take lost to SharedReader::kMaxQueued (a shared reader's only).
  std::uint64_t overflowed() const {
    if (!tap_) return 0;
    std::lock_guard lock(tap_->mu);
    return tap_->overflowed;
  }

 private:
  std::shared_ptr<detail::SharedReader<M, T>> shared_;  // (before tap_: goes after it)
  std::shared_ptr<typename detail::SharedReader<M, T>::Tap> tap_;
  Entity owned_;
  dds_entity_t r_ = 0;
  std::uint64_t received_ = 0;
  std::uint64_t fault_ignored_ = 0;
  IngressGate<M, T> gate_;
};

// A condition one thread sets to wake another's WaitSet::wait (a listener's callback telling the
// main thread to look now). Thread-safe.
class GuardCondition {
 public:
  explicit GuardCondition(Participant& p);
  void set();
  // Resets it; true when it was set.
  bool take();
  dds_entity_t get() const { return g_.get(); }

 private:
  Entity g_;
};

// Blocks until data arrives on any attached reader, an attached guard condition is set, the
// participant is interrupted, or a timeout.
class WaitSet {
 public:
  explicit WaitSet(Participant& p);
  template <typename M, typename T>
  void attach(Reader<M, T>& r) {
    if (r.shared_guard())
      attach_guard(r.shared_guard());
    else
      attach_reader(r.get());
  }
  void attach(GuardCondition& g);
  // Wakes when a writer matches or leaves reader `r`, not for its data: for a reader taken on a
  // period, whose ingress check must learn a writer's identity while the writer is still matched
  // (Reader::resolve_publications), even if the writer is gone by the next take.
  template <typename M, typename T>
  void attach_matches(Reader<M, T>& r) {
    attach_matches(r.get());
  }
  void attach_matches(dds_entity_t reader);
  // Returns true if woken by data or an interrupt, false on timeout.
  bool wait(std::chrono::nanoseconds timeout);

 private:
  void attach_reader(dds_entity_t reader);
  void attach_guard(dds_entity_t guard);
  Entity ws_;
  std::vector<Entity> conditions_;
};

}  // namespace swarm::dds
