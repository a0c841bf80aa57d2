// The pure parts of `swarm bench --scaling` (swarm/bench/scaling.hpp): size lists, the table, the
// ETA.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "swarm/bench/scaling.hpp"

namespace swarm::bench {
using nlohmann::json;

namespace {

// A whole number in [lo, hi] for the entry `entry` of `flag`; throws naming both.
int whole(const std::string& flag, const std::string& entry, const std::string& part, int lo, int hi,
          const std::string& what) {
  int v = 0;
  const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
  if (part.empty() || ec != std::errc() || end != part.data() + part.size() || v < lo || v > hi)
    throw std::invalid_argument(flag + ": '" + entry + "' is not " + what + " from " + std::to_string(lo) + " to " +
                                std::to_string(hi));
  return v;
}

std::string cell(const json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number()) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v.get<double>());
    return b;
  }
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string num(const json& v, const char* fmt) {
  if (!v.is_number()) return "-";
  char b[32];
  std::snprintf(b, sizeof b, fmt, v.get<double>());
  return b;
}

}  // namespace

std::vector<ScalingSize> parse_scaling_sizes(const std::string& flag, const std::string& text, bool packed) {
  std::vector<ScalingSize> out;
  if (text == "none") return out;
  if (text.empty())
    throw std::invalid_argument(flag + ": empty list (give sizes separated by commas, e.g. " +
                                (packed ? "100,250x16,1000x40" : "8,16,32") + ", or none)");
  if (text.back() == ',') throw std::invalid_argument(flag + ": '" + text + "' ends with a comma");
  std::istringstream in(text);
  std::string entry;
  while (std::getline(in, entry, ',')) {
    ScalingSize s;
    if (!packed) {
      s.agents = whole(flag, entry, entry, 2, kScalingMaxProcesses, "a process count");
    } else {
      const auto x = entry.find('x');
      s.agents = whole(flag, entry, entry.substr(0, x), 2, 10000, "an agent count (N or NxK)");
      s.per_process = x == std::string::npos
                          ? std::min(kScalingDefaultPerProcess, s.agents)
                          : whole(flag, entry, entry.substr(x + 1), 2, s.agents, "NxK with a pack size K");
      if (s.processes() > kScalingMaxProcesses)
        throw std::invalid_argument(flag + ": '" + entry + "' needs " + std::to_string(s.processes()) +
                                    " processes, more than the " + std::to_string(kScalingMaxProcesses) +
                                    " of one run (give a larger K: NxK)");
    }
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  }
  return out;
}

std::vector<ScalingSize> default_scaling_sizes(bool quick, bool packed) {
  if (packed) {
    if (quick) return {{32, kScalingDefaultPerProcess}};
    return {{100, kScalingDefaultPerProcess},
            {250, kScalingDefaultPerProcess},
            {500, kScalingDefaultPerProcess},
            {1000, kScalingDefaultPerProcess}};
  }
  if (quick) return {{4, 1}, {8, 1}};
  return {{8, 1}, {16, 1}, {32, 1}, {64, 1}, {128, 1}, {200, 1}};
}

const std::vector<std::string>& scaling_columns() {
  static const std::vector<std::string> c = {"side",      "agents",  "processes",          "agents_per_process",
                                             "all_ready", "ready_s", "agents_ready",       "not_ready_by_s",
                                             "timeout_s", "cpu_s",   "udp_datagrams",      "rss_mb",
                                             "steps",     "wall_s",  "load_average_before"};
  return c;
}

std::string scaling_csv(const json& rows) {
  std::string out;
  const auto& cols = scaling_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) out += (i ? "," : "") + cols[i];
  out += "\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < cols.size(); ++i) out += (i ? "," : "") + cell(r.value(cols[i], json(nullptr)));
    out += "\n";
  }
  return out;
}

double scaling_guess_s(const ScalingSize& s, bool raw, double timeout_s) {
  // Start-up on 2 cores: about 1 s at 16 processes, 14 at 64, 57 at 128 (README, (e)); a pack
  // costs about what its processes and its agents' endpoints do. A swarm run adds its steps, its
  // recording and its report (a few seconds).
  const double p = s.processes(), a = s.agents;
  const double startup = s.per_process == 1 ? p * p / 300.0 : p * p / 100.0 + a * a / 5000.0;
  // A swarm size not all present by its start timeout steps on without the missing agents, each
  // step waiting for them up to its step timeout (30 s) once: up to about twice the timeout more.
  return std::min(startup + (raw ? 2.0 : 6.0), raw ? timeout_s + 15.0 : 2.0 * timeout_s + 60.0);
}

double scaling_eta_s(double done_guess_s, double done_taken_s, double left_guess_s) {
  const double f = done_guess_s > 0 && done_taken_s > 0 ? done_taken_s / done_guess_s : 1.0;
  return left_guess_s * std::clamp(f, 0.2, 5.0);
}

std::string format_scaling(const json& scaling) {
  std::ostringstream o;
  char line[256];
  o << "\nscaling (swarm bench --scaling; UDP datagrams: the whole network namespace)\n";
  std::snprintf(line, sizeof line, "%-13s %7s %9s %14s %9s %12s %9s\n", "side", "agents", "processes", "ready_s",
                "cpu_s", "datagrams", "rss_mb");
  o << line;
  for (const auto& r : scaling.value("rows", json::array())) {
    std::string ready;
    if (r.contains("error"))
      ready = "error";
    else if (r.value("all_ready", false))
      ready = num(r["ready_s"], "%.2f");
    else
      ready = "not all (" + cell(r.value("agents_ready", json(nullptr))) + ")";
    std::snprintf(line, sizeof line, "%-13s %7d %9d %14s %9s %12s %9s\n", r.value("side", "").c_str(),
                  r.value("agents", 0), r.value("processes", 0), ready.c_str(),
                  num(r.value("cpu_s", json(nullptr)), "%.1f").c_str(),
                  num(r.value("udp_datagrams", json(nullptr)), "%.0f").c_str(),
                  num(r.value("rss_mb", json(nullptr)), "%.2f").c_str());
    o << line;
  }
  if (scaling.contains("csv")) o << "table: " << scaling["csv"].get<std::string>() << "\n";
  if (scaling.contains("png")) o << "picture: " << scaling["png"].get<std::string>() << "\n";
  return o.str();
}

}  // namespace swarm::bench
