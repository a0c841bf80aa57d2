#include "swarm/runtime/ingress.hpp"

namespace swarm::runtime {

nlohmann::json rejection_detail(const dds::Rejection& r) {
  nlohmann::json d = {{"topic", r.topic}, {"writer", r.writer}, {"reason", wire::to_string(r.reason)}};
  d["step"] = r.step ? nlohmann::json(*r.step) : nlohmann::json(nullptr);
  return d;
}

std::string dump_wire_json(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

nlohmann::json rejections_json(const std::vector<wire::RejectionCount>& counts) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : counts)
    a.push_back({{"topic", c.topic}, {"writer", c.writer}, {"reason", wire::to_string(c.reason)}, {"count", c.count}});
  // The report is written with dump(): make its strings valid UTF-8 now.
  return nlohmann::json::parse(dump_wire_json(a));
}

nlohmann::json rejection_summary(const dds::Ingress& in) {
  return {{"counts", rejections_json(in.counts())}, {"total", in.rejected()}};
}

void report_rejections(dds::Participant& p, std::shared_ptr<spdlog::logger> log,
                       std::function<void(const std::string& detail, msg::Step step)> publish) {
  p.ingress().on_rejection([log = std::move(log), publish = std::move(publish)](const dds::Rejection& r) {
    const std::string detail = dump_wire_json(rejection_detail(r));
    // The log line carries the escaped JSON, not the raw identity (it may hold any bytes).
    if (log) log->warn("rejected a sample: {} (later ones of this writer and reason are only counted)", detail);
    if (publish) publish(detail, r.step.value_or(0));
  });
}

}  // namespace swarm::runtime
