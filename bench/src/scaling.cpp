// `swarm bench --scaling`: the start-up of (e) and (h) over a list of swarm sizes, raw DDS's mesh
// beside each unpacked size, with the CPU seconds and UDP datagrams of each run; scaling.csv,
// scaling.png and result["scaling"] (swarm/bench/scaling.hpp).
#include <sys/resource.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "harness.hpp"
#include "swarm/bench/scaling.hpp"
#include "swarm/report/curves.hpp"
#include "swarm/runtime/signals.hpp"

namespace swarm::bench {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// CPU seconds (user + system) of this process's children that have ended and been waited for.
double children_cpu_s() {
  rusage u{};
  ::getrusage(RUSAGE_CHILDREN, &u);
  const auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6; };
  return s(u.ru_utime) + s(u.ru_stime);
}

// /proc/net/snmp's `Udp: OutDatagrams`: the UDP datagrams sent in this network namespace so far.
std::optional<std::uint64_t> udp_out_datagrams() {
  std::ifstream f("/proc/net/snmp");
  std::string header, values;
  while (std::getline(f, header))
    if (header.rfind("Udp: ", 0) == 0 && std::getline(f, values)) {
      std::istringstream h(header), v(values);
      std::string name, value;
      while (h >> name && v >> value)
        if (name == "OutDatagrams") return std::stoull(value);
      return std::nullopt;
    }
  return std::nullopt;
}

// The counters around one run: CPU of the children, datagrams, wall time, load.
struct Counters {
  double cpu_s = children_cpu_s();
  std::optional<std::uint64_t> udp = udp_out_datagrams();
  Clock::time_point t = Clock::now();
  double load = load_average();
};

void add_deltas(json& row, const Counters& before) {
  const Counters after;
  row["cpu_s"] = after.cpu_s - before.cpu_s;
  row["udp_datagrams"] = before.udp && after.udp ? json(*after.udp - *before.udp) : json(nullptr);
  row["wall_s"] = since(before.t);
  row["load_average_before"] = before.load;
}

// Lock-step steps of a swarm run: long enough for every agent to see every other's pose before
// its last step (as (e) and (h) run them).
int steps_for(const ScalingSize& s) {
  if (s.per_process > 1) return 30;
  return s.agents <= 16 ? 100 : s.agents <= 64 ? 60 : s.agents <= 128 ? 40 : 30;
}

std::string key_of(const ScalingSize& s) {
  return std::to_string(s.agents) + (s.per_process > 1 ? "x" + std::to_string(s.per_process) : "");
}

json swarm_row(const Bench& b, const ScalingSize& s, double timeout_s) {
  const std::string name = "scaling-" + key_of(s);
  json row = {{"side", s.per_process > 1 ? "swarm-packed" : "swarm"},
              {"agents", s.agents},
              {"processes", s.processes()},
              {"agents_per_process", s.per_process},
              {"timeout_s", timeout_s},
              {"steps", nullptr}};
  const Counters before;
  try {
    const auto out = b.run(b.scenario(name, s.agents, Bench::kLockstepClock, steps_for(s), 0.0, s.per_process), name,
                           std::nullopt, false, timeout_s);
    add_deltas(row, before);
    const json st = startup_of(out.summary);
    const json& startup = out.summary["startup"];
    row["ready_s"] = st["ready_s"];
    row["all_ready"] = st["ready_s"].is_number();
    row["agents_ready"] = startup.value("agents_ready", json(nullptr));
    row["not_ready_by_s"] = row["all_ready"].get<bool>() ? json(nullptr) : row["wall_s"];
    row["rss_mb"] = st["rss_mb"];
    row["steps"] = out.summary["steps"];
    row["reason"] = out.summary["reason"];
    row["process_failures"] = st["process_failures"];
    row["run_dir"] = (b.dir() / name).string();
  } catch (const std::exception& e) {
    add_deltas(row, before);
    row.update({{"all_ready", false}, {"ready_s", nullptr}, {"agents_ready", nullptr}, {"error", e.what()}});
  }
  return row;
}

json raw_row(const Bench& b, const ScalingSize& s, double timeout_s) {
  json row = {{"side", "raw-dds"}, {"agents", s.agents}, {"processes", s.agents}, {"agents_per_process", 1}};
  const Counters before;
  const json r = b.raw_mesh(s.agents, timeout_s);
  add_deltas(row, before);
  row["all_ready"] = r["ready_s"].is_number();
  row["ready_s"] = r["ready_s"];
  row["agents_ready"] = r["ready"];
  row["not_ready_by_s"] = row["all_ready"].get<bool>() ? json(nullptr) : json(timeout_s);
  row["timeout_s"] = timeout_s;
  row["rss_mb"] = r["rss_mb"];
  row["steps"] = nullptr;
  return row;
}

// scaling.png: the four figures against the number of agents, one curve per side (and pack size).
void draw(const json& rows, const fs::path& dir) {
  report::CurvePanels c;
  c.name = "scaling";
  c.title = "swarm bench --scaling: start-up of a swarm against its size, swarm beside raw Cyclone DDS";
  c.xlabel = "agents";
  c.log_x = true;
  c.footnote =
      "ready: every agent saw every other (hollow: not all by then, how many were beside it). CPU: the run's processes. "
      "Datagrams: the whole network namespace.";
  struct Figure {
    const char* title;
    const char* ylabel;
    const char* key;
    bool log_y;
  };
  const Figure figures[] = {{"ready time", "seconds", "ready_s", true},
                            {"CPU seconds of the run's processes", "CPU seconds", "cpu_s", true},
                            {"UDP datagrams sent during the run", "datagrams", "udp_datagrams", true},
                            {"RSS per agent (median)", "MB", "rss_mb", false}};
  std::set<double> xs;
  for (const Figure& f : figures) {
    report::CurvePanel p{f.title, f.ylabel, f.log_y, {}};
    for (const auto& r : rows) {
      const int k = r.value("agents_per_process", 1);
      const std::string side = r.value("side", "");
      const std::string label = side == "raw-dds"        ? "raw Cyclone DDS, a process per agent"
                                : side == "swarm-packed" ? "swarm, " + std::to_string(k) + " agents per process"
                                                         : "swarm, a process per agent";
      auto it = std::find_if(p.curves.begin(), p.curves.end(), [&](const auto& cv) { return cv.label == label; });
      if (it == p.curves.end()) it = p.curves.insert(p.curves.end(), {label, {}});
      report::CurvePoint pt;
      pt.x = r.value("agents", 0);
      xs.insert(pt.x);
      const bool ready = r.value("all_ready", false);
      const json v = r.value(f.key, json(nullptr));
      if (std::string(f.key) == "ready_s" && !ready) {
        const json by = r.value("not_ready_by_s", json(nullptr));
        if (!by.is_number()) continue;
        pt.y = by.get<double>();
        pt.bound = true;
        const json n = r.value("agents_ready", json(nullptr));
        pt.note = (n.is_number() ? std::to_string(n.get<long>()) : std::string("?")) + " of " +
                  std::to_string(r.value("agents", 0)) + " ready";
      } else {
        if (!v.is_number()) continue;
        pt.y = v.get<double>();
      }
      it->points.push_back(pt);
    }
    c.panels.push_back(std::move(p));
  }
  c.x_ticks.assign(xs.begin(), xs.end());
  report::curve_panels_picture(c, dir.string());
}

}  // namespace

void scaling_bench(const Bench& b, json& result) {
  const BenchOptions& o = b.opts();
  if (!o.scaling) return;
  const double timeout_s = o.scaling_timeout_s > 0 ? o.scaling_timeout_s : o.quick ? 60.0 : 170.0;
  const auto sizes = o.scaling_sizes.value_or(default_scaling_sizes(o.quick, false));
  const auto packed = o.scaling_packed.value_or(default_scaling_sizes(o.quick, true));
  struct Item {
    ScalingSize size;
    bool raw;
  };
  std::vector<Item> items;
  for (const auto& s : sizes) items.push_back({s, false}), items.push_back({s, true});  // swarm, then raw beside it
  for (const auto& s : packed) items.push_back({s, false});
  double left_guess = 0.0, done_guess = 0.0, done_taken = 0.0;
  for (const auto& it : items) left_guess += scaling_guess_s(it.size, it.raw, timeout_s);

  json rows = json::array();
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < items.size() && !runtime::stop_requested(); ++i) {
    const Item& it = items[i];
    const ScalingSize& s = it.size;
    const std::string what = it.raw              ? "raw Cyclone DDS mesh, " + std::to_string(s.agents) + " processes"
                             : s.per_process > 1 ? "swarm run, " + std::to_string(s.agents) + " agents, " +
                                                       std::to_string(s.per_process) + " per process"
                                                 : "swarm run, " + std::to_string(s.agents) + " processes";
    char eta[96];
    std::snprintf(eta, sizeof eta, " (%.0f s so far, about %.0f s left; start timeout %.0f s)", since(t0),
                  scaling_eta_s(done_guess, done_taken, left_guess), timeout_s);
    b.say("scaling " + std::to_string(i + 1) + "/" + std::to_string(items.size()) + ": " + what + " ..." + eta);
    const auto t = Clock::now();
    json row = it.raw ? raw_row(b, s, timeout_s) : swarm_row(b, s, timeout_s);
    const double guess = scaling_guess_s(s, it.raw, timeout_s);
    done_guess += guess, left_guess -= guess, done_taken += since(t);
    char done[96];
    if (row["ready_s"].is_number())
      std::snprintf(done, sizeof done, "  all ready after %.2f s", row["ready_s"].get<double>());
    else
      std::snprintf(done, sizeof done, "  not all ready: %s of %d",
                    row.value("agents_ready", json(nullptr)).dump().c_str(), s.agents);
    b.say(done);
    rows.push_back(std::move(row));
  }
  const fs::path csv = b.dir() / "scaling.csv";
  std::ofstream(csv) << scaling_csv(rows);
  json scaling = {{"rows", rows},
                  {"csv", csv.string()},
                  {"timeout_s", timeout_s},
                  {"udp_datagrams_scope",
                   "/proc/net/snmp Udp OutDatagrams: every UDP datagram sent in the bench's network namespace during "
                   "the run, other programs' included"},
                  {"cpu_s_scope",
                   "user + system CPU of the run's child processes (getrusage RUSAGE_CHILDREN): swarm: agents, field "
                   "service and recorder, start-up and its lock-step steps; raw: the mesh processes until all were "
                   "ready or the timeout"},
                  {"wall_time_s", since(t0)}};
  try {
    draw(rows, b.dir());
    scaling["png"] = (b.dir() / "scaling.png").string();
  } catch (const std::exception& e) {
    scaling["png_error"] = e.what();
  }
  result["scaling"] = scaling;
}

}  // namespace swarm::bench
