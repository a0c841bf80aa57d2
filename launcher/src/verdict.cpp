#include "swarm/launcher/verdict.hpp"

namespace swarm::launcher {
using nlohmann::json;

std::vector<std::string> recording_losses(const std::vector<ChildExit>& recorder_exits,
                                          const std::function<bool(const ChildExit&)>& injected, const json& recorded) {
  std::vector<std::string> lost;
  for (const auto& e : recorder_exits) {
    if (e.code == 0 && e.signal == 0) continue;
    lost.push_back("the recorder (pid " + std::to_string(e.pid) + ") " + e.describe() +
                   (injected && injected(e) ? " (an injected fault)" : "") +
                   ": what was published after its last commit, and while no recorder ran, is not in run.db");
  }
  const json rec = recorded.value("recording", json::object());
  bool unreadable = false;
  if (!rec.contains("recorded_everything") || rec["recorded_everything"].is_null())
    lost.push_back("no loss check: the recorder wrote no recorder.report.json (it did not finish)");
  if (rec.contains("integrity") && rec["integrity"].is_object()) {
    const json& in = rec["integrity"];
    const bool readable = in.value("readable", true), finished = in.value("finished", true);
    unreadable = !readable;
    if (!readable || !finished)
      for (const auto& p : in.value("problems", json::array())) lost.push_back("run.db: " + p.get<std::string>());
  }
  for (const auto& e : recorded.value("errors", json::array())) {
    const std::string s = e.get<std::string>();
    // swarm report's own failures (a picture not drawn) lose nothing of the record.
    // swarm check's "cannot be judged" repeats the problems above.
    if (s.rfind("swarm report:", 0) == 0 || s.rfind("no recorder.report.json", 0) == 0) continue;
    if (unreadable && s.rfind("swarm check:", 0) == 0) continue;
    lost.push_back(s);
  }
  return lost;
}

std::string recording_text(const json& rec) {
  const json lost = rec.value("lost", json::array());
  std::string o = "  recording: ";
  if (!lost.empty())
    o += "INCOMPLETE, the run's record lost data";
  else if (!rec.contains("recorded_everything") || !rec["recorded_everything"].is_boolean())
    o += "not checked";
  else
    o += rec["recorded_everything"].get<bool>() ? "recorded everything" : "samples missing";
  if (rec.contains("database") && !rec["database"].is_null()) o += " in " + rec["database"].get<std::string>();
  o += "\n";
  for (const auto& l : lost) o += "    ! lost: " + l.get<std::string>() + "\n";
  for (const auto& m : rec.value("missing", json::array())) o += "    ! missing " + m.get<std::string>() + "\n";
  return o;
}

}  // namespace swarm::launcher
