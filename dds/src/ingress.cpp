#include "swarm/dds/ingress.hpp"

#include "swarm/dds/entity.hpp"  // secure_identity

#include <utility>

namespace swarm::dds {

void Ingress::set_run(std::uint32_t agents, msg::Step max_steps) {
  std::lock_guard<std::mutex> l(mu_);
  const wire::Limits limits = ctx_.limits;
  const bool known = ctx_.step_known, lockstep = ctx_.lockstep;
  const msg::Step step = ctx_.step;
  ctx_ = wire::Context(agents, max_steps);
  ctx_.limits = limits;
  ctx_.step_known = known;
  ctx_.lockstep = lockstep;
  ctx_.step = step;
}

void Ingress::on_rejection(Handler h) {
  std::lock_guard<std::mutex> l(mu_);
  handler_ = std::move(h);
}

std::vector<wire::RejectionCount> Ingress::counts() const {
  std::lock_guard<std::mutex> l(mu_);
  return rejections_.counts();
}

std::uint64_t Ingress::rejected() const {
  std::lock_guard<std::mutex> l(mu_);
  return rejections_.total();
}

void Ingress::clock_written(msg::Step step, bool lockstep) {
  std::lock_guard<std::mutex> l(mu_);
  ctx_.advance(step, lockstep);
}

void Ingress::count(const char* topic, const std::string& writer, wire::Reason r, std::optional<msg::Step> step) {
  Handler h;
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!rejections_.add(topic, writer, r)) return;
    h = handler_;
  }
  if (h) h(Rejection{topic, writer, r, step});
}

std::optional<std::string> matched_identity(dds_entity_t reader, dds_instance_handle_t publication) {
  if (publication == 0) return std::nullopt;
  // Secure mode: who the writer's signed permissions say it is, not what it announced.
  if (auto id = secure_identity(reader, publication)) return id;
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (!ep) return std::nullopt;
  std::string id;
  void* data = nullptr;
  std::size_t size = 0;
  if (ep->qos && dds_qget_userdata(ep->qos, &data, &size) && data) {
    id.assign(static_cast<const char*>(data), size);
    dds_free(data);
  }
  dds_builtintopic_free_endpoint(ep);
  return id;
}

namespace detail {

void PublicationCache::refresh() {
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(reader_, &st) < 0 || st.total_count == seen_total_) return;
  seen_total_ = st.total_count;
  std::vector<dds_instance_handle_t> hs(std::max<std::uint32_t>(st.current_count, 1) + 16);
  const dds_return_t n = dds_get_matched_publications(reader_, hs.data(), hs.size());
  if (n < 0) return;
  for (dds_return_t i = 0; i < n && static_cast<std::size_t>(i) < hs.size(); ++i)
    if (!entries_.count(hs[i])) resolve(hs[i]);
}

PublicationCache::Entry* PublicationCache::resolve(dds_instance_handle_t h) {
  const std::optional<std::string> id = resolver_ ? resolver_(h) : matched_identity(reader_, h);
  if (!id) return nullptr;
  Entry e;
  e.pub.writer = wire::parse_identity(*id);
  e.shown = id->substr(0, kMaxShownIdentity);
  return &entries_.emplace(h, std::move(e)).first->second;
}

PublicationCache::Entry* PublicationCache::find(dds_instance_handle_t h) {
  if (h == last_h_ && last_) return last_;
  auto it = entries_.find(h);
  Entry* e = it != entries_.end() ? &it->second : resolve(h);
  if (e) {
    last_h_ = h;
    last_ = e;
  }
  return e;
}

}  // namespace detail
}  // namespace swarm::dds
