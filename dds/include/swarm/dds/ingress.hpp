#pragma once
// The validated wire in the dds layer (docs/SECURITY.md, "Plain mode: the validated wire"):
// every sample a Reader takes passes its topic's swarm_wire check before the caller sees it.
// Who wrote a sample is resolved from its publication handle once per publication (the identity
// its process announced in USER_DATA, cached); a rejected sample is dropped and counted per
// topic, writer and reason, and the process's handler hears of the first one of each
// (writer, reason) to log it and publish a `sample_rejected` event.
#include <dds/dds.h>

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "swarm/messages.hpp"
#include "swarm/wire/ingress.hpp"

namespace swarm::dds {

// The first rejected sample of one (writer, reason) in this process.
struct Rejection {
  std::string topic;
  std::string writer;  // the identity as announced, at most kMaxShownIdentity bytes ("" for none)
  wire::Reason reason = wire::Reason::accepted;
  std::optional<msg::Step> step;  // the sample's step, when its type has one
};
inline constexpr std::size_t kMaxShownIdentity = 64;

// One process's ingress state, shared by the readers and writers of a Participant. Thread-safe.
class Ingress {
 public:
  using Handler = std::function<void(const Rejection&)>;
  // What the process knows of its run: agent count and step limit (0: unknown, unchecked).
  void set_run(std::uint32_t agents, msg::Step max_steps);
  // Called (outside any lock, on the thread that took the sample) once per (writer, reason).
  void on_rejection(Handler h);
  std::vector<wire::RejectionCount> counts() const;
  std::uint64_t rejected() const;
  // A clock this process wrote (the field service): later samples are checked against it.
  void clock_written(msg::Step step, bool lockstep);

  // For the readers' gates: runs f(context) under the lock.
  template <typename F>
  auto with_context(F&& f) {
    std::lock_guard<std::mutex> l(mu_);
    return f(ctx_);
  }
  void count(const char* topic, const std::string& writer, wire::Reason r, std::optional<msg::Step> step);

 private:
  mutable std::mutex mu_;
  wire::Context ctx_;
  wire::Rejections rejections_;
  Handler handler_;
};

// The identity (ParticipantOptions::identity) of the writer of `publication` that `reader` has
// matched: nullopt when it is not matched (any more), "" when it announced none.
std::optional<std::string> matched_identity(dds_entity_t reader, dds_instance_handle_t publication);

namespace detail {
// What one reader knows about each publication it has matched.
class PublicationCache {
 public:
  struct Entry {
    wire::Publication pub;
    std::string shown;  // identity for reports (truncated)
  };
  // Who wrote a publication: its identity, nullopt when unknown (matched_identity by default).
  using Resolver = std::function<std::optional<std::string>(dds_instance_handle_t)>;
  explicit PublicationCache(dds_entity_t reader = 0) : reader_(reader) {}
  void set_reader(dds_entity_t reader) { reader_ = reader; }
  // A reader shared by a pack's views (SharedReader) resolves through the shared reader, which
  // learns each writer while it is matched, however late a view takes its sample.
  void set_resolver(Resolver r) { resolver_ = std::move(r); }
  // Resolves newly matched publications (one status call per take; discovery calls only for
  // publications not seen before), so that a writer that has gone since keeps its identity.
  void refresh();
  // The entry of `h`; nullptr when it is neither cached nor matched now.
  Entry* find(dds_instance_handle_t h);

 private:
  Entry* resolve(dds_instance_handle_t h);
  dds_entity_t reader_ = 0;
  Resolver resolver_;
  std::uint32_t seen_total_ = 0;
  dds_instance_handle_t last_h_ = 0;
  Entry* last_ = nullptr;
  std::unordered_map<dds_instance_handle_t, Entry> entries_;
};

template <typename M>
std::optional<msg::Step> sample_step(const M& m) {
  if constexpr (requires { m.step; })
    return static_cast<msg::Step>(m.step);
  else
    return std::nullopt;
}

// The check of topic T for message M (presence poses have their own).
template <typename T, typename M>
wire::Reason admit(const M& m, wire::Publication& pub, wire::Context& ctx) {
  if constexpr (requires { T::presence; })
    return wire::admit_presence(m, pub, ctx);
  else
    return wire::admit(m, pub, ctx);
}
}  // namespace detail

// Applies topic T's check to samples taken from one reader. S: a sample with .valid, .publication
// and .data (dds::Sample<M>).
template <typename M, typename T>
class IngressGate {
 public:
  IngressGate() = default;
  IngressGate(std::shared_ptr<Ingress> in, dds_entity_t reader) : in_(std::move(in)), cache_(reader) {}
  void set_resolver(detail::PublicationCache::Resolver r) { cache_.set_resolver(std::move(r)); }
  // Resolves the publications matched now (see PublicationCache::refresh).
  void refresh() {
    if (in_) cache_.refresh();
  }
  // Drops the samples that fail the check, in place; returns how many it dropped.
  template <typename S>
  std::size_t filter(std::vector<S>& v) {
    if (!in_ || v.empty()) return 0;
    cache_.refresh();
    drops_.clear();
    in_->with_context([&](wire::Context& ctx) {
      std::erase_if(v, [&](S& s) {
        detail::PublicationCache::Entry* e = cache_.find(s.publication);
        if (!s.valid) {
          // An instance state change (a writer that died, a disposed instance) carries no data:
          // it passes unless its writer is known to be an outsider (a forged dispose).
          if (e && e->pub.writer.role == wire::Role::outsider) {
            drops_.push_back({e, wire::Reason::outsider, std::nullopt});
            return true;
          }
          return false;
        }
        if (!e) {
          drops_.push_back({nullptr, wire::Reason::outsider, detail::sample_step(s.data)});
          return true;
        }
        const wire::Reason r = detail::admit<T>(s.data, e->pub, ctx);
        if (r == wire::Reason::accepted) return false;
        drops_.push_back({e, r, detail::sample_step(s.data)});
        return true;
      });
    });
    static const std::string none;
    for (const auto& d : drops_) in_->count(T::name, d.e ? d.e->shown : none, d.r, d.step);
    rejected_ += drops_.size();
    return drops_.size();
  }
  std::uint64_t rejected() const { return rejected_; }

 private:
  struct DropRec {
    const detail::PublicationCache::Entry* e;
    wire::Reason r;
    std::optional<msg::Step> step;
  };
  std::shared_ptr<Ingress> in_;
  detail::PublicationCache cache_;
  std::vector<DropRec> drops_;
  std::uint64_t rejected_ = 0;
};

}  // namespace swarm::dds
