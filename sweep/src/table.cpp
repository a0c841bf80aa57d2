// A sweep's per-episode table as JSON and CSV (sweep/table.hpp).
#include "swarm/sweep/table.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace swarm::sweep {
namespace {

template <class T>
std::string joined(const std::vector<T>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + std::to_string(x);
  return s;
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

nlohmann::json episode_json(const EpisodeSummary& r) {
  return {{"seed", r.seed},
          {"converged", r.converged},
          {"steps", r.steps},
          {"final_distance", r.final_distance},
          {"to_cooperative", r.to_cooperative},
          {"to_individual", r.to_individual},
          {"group_sizes", r.group_sizes},
          {"error", r.error}};
}

std::string episodes_csv(const std::vector<EpisodeSummary>& episodes) {
  std::ostringstream out;
  out.precision(17);
  out << "seed,converged,steps,final_distance,first_to_cooperative,first_to_individual,to_cooperative,"
         "to_individual,group_sizes,error\n";
  for (const auto& r : episodes) {
    out << r.seed << ',' << (r.converged ? "true" : "false") << ',' << r.steps << ',' << r.final_distance << ',';
    if (!r.to_cooperative.empty()) out << r.to_cooperative.front();
    out << ',';
    if (!r.to_individual.empty()) out << r.to_individual.front();
    out << ',' << joined(r.to_cooperative) << ',' << joined(r.to_individual) << ',' << joined(r.group_sizes) << ','
        << quoted(r.error) << '\n';
  }
  return out.str();
}

nlohmann::json mission_episode_json(const MissionSummary& r, bool track) {
  nlohmann::json e = {{"seed", r.seed}, {"error", r.error}};
  if (track) {
    e["final_distance"] = r.final_distance;
    e["estimate_error"] = r.estimate_error;
    e["final_estimate_error"] = r.final_estimate_error;
    e["merge_steps"] = r.merge_steps;
    if (r.targets.size() > 1) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& t : r.targets)
        a.push_back({{"target", t.target}, {"final_distance", t.final_distance}, {"estimate_error", t.estimate_error}});
      e["targets"] = a;
    }
  } else {
    e["level_error"] = r.level_error;
    e["max_level_error"] = r.max_level_error;
    e["direction_error_deg"] = r.direction_error;
    e["fraction_within_20deg"] = r.within20;
  }
  return e;
}

std::string missions_csv(const std::vector<MissionSummary>& episodes, bool track) {
  std::ostringstream out;
  out.precision(17);
  out << (track ? "seed,final_distance,estimate_error,final_estimate_error,first_merge_step,merge_steps,error\n"
                : "seed,level_error,max_level_error,direction_error_deg,fraction_within_20deg,error\n");
  for (const auto& r : episodes) {
    out << r.seed << ',';
    if (track) {
      out << r.final_distance << ',' << r.estimate_error << ',' << r.final_estimate_error << ',';
      if (!r.merge_steps.empty()) out << r.merge_steps.front();
      out << ',' << joined(r.merge_steps) << ',';
    } else {
      out << r.level_error << ',' << r.max_level_error << ',' << r.direction_error << ',' << r.within20 << ',';
    }
    out << quoted(r.error) << '\n';
  }
  return out.str();
}

std::string prepare_out_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) return "--out is empty";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "cannot create " + dir + ": " + ec.message();
  if (!fs::is_directory(dir, ec)) return dir + " is not a directory";
  const fs::path probe = fs::path(dir) / ".swarm-sweep-write-test";
  {
    std::ofstream f(probe);
    if (!(f << "x") || !(f.flush())) return "cannot write in " + dir + ": " + std::strerror(errno);
  }
  fs::remove(probe, ec);
  return "";
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  f << text;
  f.flush();
  if (!f) throw std::runtime_error("writing " + path + " failed: " + std::strerror(errno));
}

}  // namespace swarm::sweep
