#pragma once
// How a process shell reports the samples its readers rejected (dds/ingress.hpp): a warning in
// its log and a `sample_rejected` event once per (writer, reason), and the counts in its report.
#include <spdlog/logger.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "swarm/dds/entity.hpp"

namespace swarm::runtime {

// The detail of a `sample_rejected` event: {"topic", "writer", "reason", "step"}. Built with
// nlohmann::json (the writer's identity came from the wire: it is escaped, never formatted in).
nlohmann::json rejection_detail(const dds::Rejection& r);
// JSON of every value from the wire: invalid UTF-8 is replaced, never thrown on.
std::string dump_wire_json(const nlohmann::json& j);
// [{"topic", "writer", "reason", "count"}, ...]: the "rejected" section of a process report.
nlohmann::json rejections_json(const std::vector<wire::RejectionCount>& counts);

// The detail of a process's final `samples_rejected` event: {"counts": rejections_json, "total"}.
nlohmann::json rejection_summary(const dds::Ingress& in);

// Installs the participant's rejection handler: logs a warning and calls `publish` with the
// event detail (dump_wire_json of rejection_detail), once per (writer, reason). `publish` may be
// empty (a process without an event writer).
void report_rejections(dds::Participant& p, std::shared_ptr<spdlog::logger> log,
                       std::function<void(const std::string& detail, msg::Step sample_step)> publish);

}  // namespace swarm::runtime
