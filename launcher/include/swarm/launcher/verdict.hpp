#pragma once
// What a run lost of its record, for its verdict: a run that lost any of it never exits 0 and
// never says "recorded everything" (docs/RECORDING.md, "The run's verdict").
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

#include "swarm/launcher/supervisor.hpp"

namespace swarm::launcher {

// One line per loss, empty when nothing was lost:
// * every exit of a recorder process other than a clean exit 0 (killed, crashed, its disk full),
//   an injected fault's kill included (`injected` says which; its restart, if any, is another
//   process that is judged by its own exit);
// * no loss check (the recorder wrote no report: it did not finish);
// * the database: none, unreadable, or without its end-of-run marker (recorder::inspect);
// * swarm check could not judge the database.
// `recorded` is report::after_run's object. Samples missing per the loss check are listed in
// recording.missing, not here (docs/RECORDING.md, "The run's verdict": a volatile writer matched
// after the world's first step loses its first samples, a start-up loss the gate does not cover).
std::vector<std::string> recording_losses(const std::vector<ChildExit>& recorder_exits,
                                          const std::function<bool(const ChildExit&)>& injected,
                                          const nlohmann::json& recorded);

// The summary's recording line(s): "recording: recorded everything in DB" only when the loss
// check found everything and `lost` (the summary's recording.lost) is empty.
std::string recording_text(const nlohmann::json& recording);

}  // namespace swarm::launcher
