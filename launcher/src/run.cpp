#include "swarm/launcher/run.hpp"
#include "swarm/core/quantile.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <thread>

#include "injector.hpp"
#include "observer.hpp"
#include "swarm/agent/from_scenario.hpp"
#include "swarm/dds/config.hpp"
#include "swarm/field/world.hpp"
#include "swarm/isolation/container.hpp"
#include "swarm/isolation/cyclone_config.hpp"
#include "swarm/isolation/netns.hpp"
#include "swarm/launcher/preflight.hpp"
#include "swarm/launcher/supervisor.hpp"
#include "swarm/launcher/verdict.hpp"
#include "swarm/mission/referee.hpp"
#include "swarm/report/report.hpp"
#include "swarm/runtime/clock.hpp"
#include "swarm/runtime/ingress.hpp"
#include "swarm/runtime/logging.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm/security/credentials.hpp"

namespace swarm::launcher {
namespace fs = std::filesystem;
using nlohmann::json;
using SteadyClock = std::chrono::steady_clock;

namespace {

std::string default_run_dir(const scenario::Scenario& sc) {
  const std::time_t t = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&t));
  std::string base = "runs/" + sc.name + "-" + stamp + "-s" + std::to_string(sc.seed);
  std::string dir = base;
  for (int i = 2; fs::exists(dir); ++i) dir = base + "-" + std::to_string(i);
  return dir;
}

// Live progress: one line rewritten in place on a terminal, a line every few seconds otherwise.
class Progress {
 public:
  Progress(std::FILE* out, bool enabled) : out_(out), enabled_(enabled), tty_(enabled && ::isatty(::fileno(out))) {}
  void update(const std::string& line, bool force = false) {
    if (!enabled_) return;
    const auto now = SteadyClock::now();
    const auto every = tty_ ? std::chrono::milliseconds(150) : std::chrono::milliseconds(2000);
    if (!force && now - last_ < every) return;
    last_ = now;
    if (tty_) {
      std::fprintf(out_, "\r\033[K%s", line.c_str());
    } else {
      std::fprintf(out_, "%s\n", line.c_str());
    }
    std::fflush(out_);
    dirty_ = tty_;
  }
  void message(const std::string& line) {
    if (!enabled_) return;
    if (dirty_) std::fprintf(out_, "\r\033[K");
    std::fprintf(out_, "%s\n", line.c_str());
    std::fflush(out_);
    dirty_ = false;
  }
  void done() {
    if (dirty_) std::fprintf(out_, "\n");
    dirty_ = false;
  }

 private:
  std::FILE* out_;
  bool enabled_;
  bool tty_;
  bool dirty_ = false;
  SteadyClock::time_point last_{};
};

// A tracking run (Sec. 6.4) shows how far the agents' centre is from the target, a level-surface
// run (Ch. VII) the field at the formation's centre against C; the others, the best reading and
// each agent's distance to the source.
std::string progress_line(const Observer& obs, const mission::Referee& ref, const scenario::Scenario& sc,
                          const std::string& agents, double elapsed) {
  std::ostringstream s;
  char buf[64];
  s << "step " << obs.step() << " | " << agents;
  if (sc.strategy.type == scenario::StrategyType::surface_curve) {
    // The formation's centre agent (the last) is r_c: the field there against the level C.
    const auto it = obs.poses().find(static_cast<msg::AgentId>(sc.agents.count - 1));
    if (it != obs.poses().end()) {
      std::snprintf(buf, sizeof buf, " | z at the centre %.3g (level %g)", ref.field().value(it->second.position),
                    sc.strategy.surface.level);
      s << buf;
    }
    std::snprintf(buf, sizeof buf, " | %.1f s", elapsed);
    s << buf;
    return s.str();
  }
  if (!sc.world.targets.empty()) {
    // Per target, the centre of the agents whose groups track it.
    const std::size_t nt = sc.world.targets.size();
    std::vector<Vec2> c(nt, Vec2::Zero());
    std::vector<int> n(nt, 0);
    for (const auto& [id, p] : obs.poses()) {
      const auto t = static_cast<std::size_t>(sc.strategy.track.target_of_agent(static_cast<int>(id)));
      c[t] += p.position.head<2>();
      ++n[t];
    }
    for (std::size_t t = 0; t < nt; ++t) {
      if (n[t] == 0) continue;
      const auto x = field::target_state(sc.world.targets[t], static_cast<double>(obs.step()) * sc.clock.dt);
      if (nt == 1)
        std::snprintf(buf, sizeof buf, " | agents' centre %.2f from the target", (c[t] / n[t] - x.head<2>()).norm());
      else
        std::snprintf(buf, sizeof buf, " | target %zu: centre %.2f away", t, (c[t] / n[t] - x.head<2>()).norm());
      s << buf;
    }
    std::snprintf(buf, sizeof buf, " | %.1f s", elapsed);
    s << buf;
    return s.str();
  }
  if (obs.readings_seen() > 0) {
    std::snprintf(buf, sizeof buf, " | best reading %.3g", obs.best_reading());
    s << buf;
  }
  std::vector<std::pair<msg::AgentId, double>> d;
  for (const auto& [id, p] : obs.poses()) d.emplace_back(id, ref.distance_to_source(p.position));
  if (!d.empty()) {
    s << " | distance to source";
    if (d.size() <= 6) {
      for (const auto& [id, dist] : d) {
        std::snprintf(buf, sizeof buf, " a%u %.2f", id, dist);
        s << buf;
      }
    } else {
      std::vector<double> v;
      for (auto& x : d) v.push_back(x.second);
      const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
      std::snprintf(buf, sizeof buf, " min %.2f median %.2f max %.2f", *lo, core::median(v).value_or(*lo), *hi);
      s << buf;
    }
  }
  std::snprintf(buf, sizeof buf, " | %.1f s", elapsed);
  s << buf;
  return s.str();
}

// How each agent's last process ended (a restarted agent counts once, by its last incarnation;
// a pack, pack_size(name) > 0, for each of its agents).
AgentEnds agent_ends(const std::vector<ChildExit>& exits,
                     const std::function<std::size_t(const std::string&)>& pack_size) {
  std::map<std::string, const ChildExit*> last;
  for (const auto& e : exits)
    if (e.name.rfind("agent-", 0) == 0 || pack_size(e.name) > 0) last[e.name] = &e;
  AgentEnds ends;
  for (const auto& [name, e] : last) {
    const std::size_t agents = name.rfind("agent-", 0) == 0 ? 1 : pack_size(name);
    if (e->code == 0 && e->signal == 0)
      ends.finished += agents;
    else if (e->expected)
      ends.stopped += agents;
    else
      ends.failed += agents;
  }
  return ends;
}

json read_json_file(const fs::path& p) {
  std::ifstream f(p);
  if (!f) return nullptr;
  json j = json::parse(f, nullptr, false);
  return j.is_discarded() ? json(nullptr) : j;
}

// "ids 0, 3-499" from sorted ids.
std::string id_ranges(const std::vector<int>& ids) {
  std::string out = ids.size() == 1 ? "id " : "ids ";
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    out += (i ? ", " : "") + std::to_string(ids[i]) + (j > i ? "-" + std::to_string(ids[j]) : "");
    i = j + 1;
  }
  return out;
}

// What an isolated run cannot do, refused before anything starts.
void check_isolation(const RunOptions& opts, const scenario::Scenario& sc, const std::string& path) {
  if (opts.isolation != "none" && opts.isolation != "netns" && opts.isolation != "container")
    throw std::invalid_argument("--isolation must be none, netns or container, not '" + opts.isolation + "'");
  if (opts.isolation != "none" && opts.dds_config)
    throw std::invalid_argument("--isolation " + opts.isolation +
                                " generates every process's DDS config; it cannot be combined with --dds-config");
  if (opts.isolation != "container") return;
  // The run's network is internal: nothing outside it reaches the processes.
  if (!sc.agents.external.empty())
    throw scenario::ScenarioError(
        path, 0, "agents.external",
        "external agents cannot reach a container run's internal network: run without --isolation container");
  if (sc.observers.count > 0)
    throw scenario::ScenarioError(
        path, 0, "observers.count",
        "outside observers cannot reach a container run's internal network: run without --isolation container");
  const std::string why =
      isolation::container_unavailable_reason(opts.image, runtime::share_path("deploy/podman/containers.conf"));
  if (!why.empty()) throw scenario::ScenarioError("swarm run", 0, "--isolation", "container: " + why);
}

// RUN_DIR/isolation.json of a container run: the network, each member's container and address.
void write_container_isolation_json(const isolation::ContainerRun& c, const std::string& image,
                                    const std::string& run_dir) {
  json m = json::array();
  for (const auto& x : c.members()) m.push_back({{"name", x.name}, {"container", x.netns}, {"address", x.address}});
  const json j = {{"mode", "container"},  {"prefix", c.prefix()}, {"network", c.network()},
                  {"subnet", c.subnet()}, {"image", image},       {"state_file", c.state_file()},
                  {"members", m}};
  std::ofstream f(fs::path(run_dir) / "isolation.json");
  f << j.dump(2) << '\n';
}

}  // namespace

RunOutcome run_scenario(const RunOptions& opts) {
  const std::string scenarios_dir = runtime::share_path("scenarios");
  const std::string path = scenario::resolve_scenario(opts.scenario, scenarios_dir);
  scenario::Scenario sc = load_run_scenario(opts, path);
  (void)agent::config_from_scenario(sc, 0);  // what the agents will refuse, refused here before anything starts
  const field::World world(sc.world, sc.seed);
  const mission::Referee referee(sc.stop, world.field());
  const int n = sc.agents.count;
  // Pack mode (agents.per_process K > 1): one process per pack of K agents, "pack-FIRST".
  const int per_process = sc.agents.per_process;
  const std::vector<std::vector<int>> packs = agent_packs(sc);
  const int agent_processes = per_process > 1 ? static_cast<int>(packs.size()) : n;
  std::map<std::string, std::size_t> pack_sizes;
  for (const auto& p : packs)
    if (per_process > 1) pack_sizes["pack-" + std::to_string(p.front())] = p.size();
  const auto pack_size = [&pack_sizes](const std::string& name) -> std::size_t {
    const auto it = pack_sizes.find(name);
    return it == pack_sizes.end() ? 0 : it->second;
  };
  check_isolation(opts, sc, path);  // before the run folder: a refused run leaves nothing

  // (a container run: absolute, the path under which the run folder is mounted in every container)
  const std::string run_dir = [&] {
    const std::string d = opts.out_dir.empty() ? default_run_dir(sc) : opts.out_dir;
    return opts.isolation == "container" ? fs::absolute(d).lexically_normal().string() : d;
  }();
  // A second run would be appended to the first one's database (the recorder appends, for its own
  // restarts) and mix two runs' steps: refuse before anything starts.
  if (fs::exists(fs::path(run_dir) / "run.db"))
    throw scenario::ScenarioError("swarm run", 0, "--out",
                                  run_dir + " already holds a run (run.db): choose another folder or remove this one");
  // Writable, and room for the run's estimated size (preflight.hpp): refused before anything starts.
  prepare_out_dir(run_dir, estimated_run_bytes(n, sc.stop.max_steps));
  const std::string scenario_copy = (fs::path(run_dir) / "scenario.yaml").string();
  {
    std::ofstream f(scenario_copy);
    f << sc.text;
  }
  // Every run gets a DDS domain of its own, so concurrent runs on one machine stay apart
  // (unless the user names one with --domain).
  std::optional<runtime::DomainLease> lease;
  if (!opts.domain) lease.emplace();
  const int domain = opts.domain ? *opts.domain : lease->domain();
  // This run's DDS configuration: given to every child (CYCLONEDDS_URI in its environment) and to
  // the observer's participant explicitly, never through this process's environment, so that
  // runs started one after another in one process (swarm sweep --mode dds) each get their own.
  const bool shipped_config = !opts.dds_config && !std::getenv("CYCLONEDDS_URI");
  std::string dds_uri = dds::resolve_config(opts.dds_config, runtime::share_path("deploy/cyclonedds.xml"));
  if (shipped_config) {
    // Size the config to this run (its processes are alone in their domain): the index range,
    // and for large runs the lease and heartbeats (dds::sizing_fragment).
    // agents, field service, recorder, launcher, and the outside observers the world waits for
    dds_uri += "," + dds::sizing_fragment(agent_processes + 3 + sc.observers.count);
  }
  // Secure mode: the run's CA, every process's identity and permissions, before anything starts
  // (a folder where they cannot be written, or an OpenSSL failure, stops the run here).
  const bool secure = opts.secure || sc.security == scenario::Security::secure;
  // External agents (agents.external): their programs are not ours to start, and need ids the
  // run has (after --agents) and the plain wire (they hold no credentials of the run's CA).
  for (const int id : sc.agents.external)
    if (id >= n)
      throw scenario::ScenarioError(
          path, 0, "agents.external",
          "agent " + std::to_string(id) + " is not one of the run's " + std::to_string(n) + " agents");
  if (secure && !sc.agents.external.empty())
    throw scenario::ScenarioError(path, 0, "agents.external", "external agents need plain mode (no --secure)");
  // ROS 2 naming (`dds: {naming: ros2}`, swarm run --ros2): every process, the launcher's observer
  // among them, names topics and types as ROS 2 does (dds::Naming).
  const dds::Naming naming = sc.dds.naming == scenario::DdsNaming::ros2 ? dds::Naming::ros2 : dds::Naming::swarm;
  if (secure && naming == dds::Naming::ros2)
    throw scenario::ScenarioError(path, 0, "dds.naming",
                                  "ros2 naming needs plain mode (no --secure): the run's signed "
                                  "permissions name swarm's topics");
  std::optional<security::RunCredentials> credentials;
  const auto t_credentials = SteadyClock::now();
  if (secure) {
    std::vector<std::string> processes = {"field_service", "recorder", "launcher"};
    for (int i = 0; i < n; ++i) processes.push_back("agent-" + std::to_string(i));
    credentials.emplace(security::RunCredentials::create(fs::path(run_dir) / "security", domain, processes));
  }
  const double credentials_s = std::chrono::duration<double>(SteadyClock::now() - t_credentials).count();
  // A process's DDS config in secure mode: the run's, then its own <Security> (RUN_DIR/security/NAME.xml).
  const auto secured = [&credentials](std::string uri, const std::string& process) {
    if (credentials) uri += ",file://" + credentials->config_file(process).string();
    return uri;
  };
  auto log = runtime::setup_logging({"launcher", run_dir + "/launcher.log", opts.log_level, !opts.quiet});
  if (credentials)
    log->info("secure mode: credentials of {} processes in {} ({:.3f} s)", n + 3, credentials->dir().string(),
              credentials_s);
  log->info("run {} of scenario {} ({} agents, seed {}), DDS domain {}, config {}", run_dir, path, n, sc.seed, domain,
            dds_uri);

  std::FILE* progress_out = opts.json ? stderr : stdout;
  Progress progress(progress_out, !opts.quiet);
  runtime::install_stop_handlers();  // (already done by a main that calls this first)

  // A crashed launcher's namespaces (see `swarm clean`) go first.
  if (::geteuid() == 0) {
    const isolation::CleanResult cleaned = isolation::clean_leftovers();
    if (!cleaned.removed_namespaces.empty())
      log->warn("removed {} network namespaces left by a launcher that died", cleaned.removed_namespaces.size());
    for (const auto& e : cleaned.errors) log->warn("leftover: {}", e);
  }
  // --isolation netns: one network namespace per process (isolation/netns.hpp). The launcher stays
  // in the host's namespace; only its DDS observer joins one of its own ("observer").
  // --isolation container: one podman container per process (isolation/container.hpp), the
  // observer in a container of its own that only holds its namespace.
  std::optional<isolation::RunNetwork> netns;
  std::unique_ptr<isolation::ContainerRun> containers;
  std::vector<std::pair<std::string, std::string>> member_configs;  // member -> its Cyclone config (isolated runs)
  std::optional<isolation::NetnsGuard> in_observer_netns;
  // A member's generated config (one participant index per namespace), and the run's heartbeat
  // (and a large run's lease).
  const auto netns_uri = [&member_configs, timing = dds::timing_fragment(n + 3)](const std::string& member) {
    for (const auto& [name, uri] : member_configs)
      if (name == member) return uri + "," + timing;
    throw std::out_of_range("no Cyclone config for '" + member + "'");
  };
  if (opts.isolation == "netns") {
    netns.emplace(
        isolation::create_run_network(run_dir, n, std::max(1, domain), runtime::share_path("deploy/cyclonedds.xml")));
    member_configs = netns->config_uri;
    log->info("isolation netns: prefix {}, {} namespaces set up in {:.3f} s (state {})", netns->net->prefix(),
              netns->net->members().size() + 1, netns->net->setup_seconds(), netns->net->state_file());
    in_observer_netns.emplace(netns->net->netns_path("observer"));
  }
  const std::string containers_conf = runtime::share_path("deploy/podman/containers.conf");
  if (opts.isolation == "container") {
    const isolation::ContainerCleanResult cleaned = isolation::clean_container_leftovers(containers_conf);
    if (!cleaned.removed_containers.empty() || !cleaned.removed_networks.empty())
      log->warn("removed {} containers and {} podman networks left by a launcher that died",
                cleaned.removed_containers.size(), cleaned.removed_networks.size());
    for (const auto& e : cleaned.errors) log->warn("leftover: {}", e);
    isolation::ContainerOptions co;
    co.image = opts.image;
    co.containers_conf = containers_conf;
    co.run_dir = run_dir;
    co.workdir = run_dir;
    containers = isolation::ContainerRun::create(isolation::run_members(n), co);
    member_configs = isolation::write_member_configs(
        run_dir, containers->members(), isolation::read_text_file(runtime::share_path("deploy/cyclonedds.xml")));
    write_container_isolation_json(*containers, opts.image, run_dir);
    log->info("isolation container: network {} ({}), image {}, the observer's container up in {:.3f} s (state {})",
              containers->network(), containers->subnet(), opts.image, containers->setup_seconds(),
              containers->state_file());
    // An image built from other programs than this launcher's runs other code (other trajectories).
    const std::string built_from =
        containers
            ->podman({"image", "inspect", "--format",
                      std::string("{{index .Labels \"") + isolation::kProgramsLabel + "\"}}", opts.image})
            .output;
    if (built_from.substr(0, built_from.find('\n')) != isolation::programs_fingerprint(runtime::executable_dir())) {
      log->warn("the image {} was not built from the programs in {}", opts.image, runtime::executable_dir());
      progress.message("! the image " + opts.image + " was not built from the programs in " +
                       runtime::executable_dir() + ": rebuild it with deploy/podman/build-image.sh --tag " +
                       opts.image);
    }
    in_observer_netns.emplace(containers->observer_netns());
  }
  // The observer (and the injector's writers on its participant) must go before the namespaces:
  // Cyclone wakes its receive threads through the participant's own interface, and a participant
  // whose namespace has lost its veth never finishes dds_delete (a hang at the end and on Ctrl-C).
  std::optional<Observer> observer_holder;
  // "launcher": the identity of the observer's participant, on which the injector writes its
  // events (fault_injected, ...): the other processes' ingress checks accept them by it.
  {
    dds::ParticipantOptions po{static_cast<dds_domainid_t>(domain),
                               {},
                               secured(!member_configs.empty() ? netns_uri("observer") : dds_uri, "launcher"),
                               "launcher",
                               static_cast<std::uint32_t>(n),
                               sc.stop.max_steps};
    po.security = secure ? dds::Security::secure : dds::Security::plain;
    po.naming = naming;
    observer_holder.emplace(po);
  }
  Observer& observer = *observer_holder;
  // ROS 2 mirrors (docs/INTEROP.md, "ROS 2"): each reading's variance is the world's noise model's
  // at its true value, where and when it was taken.
  if (naming == dds::Naming::ros2)
    observer.mirror_ros2(static_cast<std::uint32_t>(n), sc.clock.dt, [&world](const msg::Reading& r) {
      return world.noise().variance(world.field().value(r.position), r.step, &r.position);
    });
  in_observer_netns.reset();
  observer.expect_agents(static_cast<std::size_t>(n));
  // Faults (scenario `faults:`, live `swarm fault`): each process watches RUN_DIR/faults/NAME.json.
  for (std::size_t i = 0; i < sc.faults.size(); ++i)
    if (const auto e = faults::validate(sc.faults[i], n))
      throw scenario::ScenarioError(path, 0, "faults[" + std::to_string(i) + "]" + (e->key.empty() ? "" : "." + e->key),
                                    e->message);
    else if (sc.faults[i].layer == "network" && !netns && !containers)
      throw scenario::ScenarioError(
          path, 0, "faults[" + std::to_string(i) + "].layer",
          "a network-layer fault drops packets in the processes' network namespaces: run with --isolation "
          "netns or --isolation container");
  std::map<std::string, pid_t> fault_pids;  // the running pid of each process, for the injector
  // Pack mode: the pack process of each agent ("agent-17" -> "pack-16"), until it is restarted
  // in a process of its own.
  std::map<std::string, std::string> pack_of;
  std::optional<FaultInjector> injector_holder;
  injector_holder.emplace(
      sc.faults, n, sc.seed, run_dir, observer.participant(), log,
      FaultInjector::Hooks{[&](const std::string& name) -> std::optional<pid_t> {
                             const auto it = fault_pids.find(name);
                             return it == fault_pids.end() ? std::nullopt : std::optional<pid_t>(it->second);
                           },
                           nullptr, nullptr, nullptr, nullptr, nullptr,
                           per_process > 1 ? std::function([&](const std::string& name) -> std::optional<std::string> {
                             const auto it = pack_of.find(name);
                             return it == pack_of.end() ? std::nullopt : std::optional<std::string>(it->second);
                           })
                                           : nullptr,
                           nullptr, nullptr});
  FaultInjector& injector = *injector_holder;
  runtime::report_rejections(observer.participant(), log, [&](const std::string& detail, msg::Step) {
    injector.report_rejection(json::parse(detail), observer.step());
  });
  if (netns || containers) {
    // nft in the members' namespaces: the run's own, or its containers' (looked up each time: a
    // restarted container has a new one).
    const auto net = [&]() -> isolation::Network& { return netns ? *netns->net : containers->fault_network(); };
    injector.set_network_hooks(
        [net, &containers](const std::vector<std::string>& a, const std::vector<std::string>& b) {
          isolation::Network& nw = net();
          if (!containers) return nw.partition(a, b);
          // A container that is not running (a restart in progress) has nothing to cut.
          const auto running = [&](std::vector<std::string> v) {
            std::erase_if(v, [&](const std::string& m) { return !containers->in_fault_network(m); });
            return v;
          };
          nw.partition(running(a), running(b));
        },
        [net]() -> std::uint64_t {
          isolation::Network& nw = net();
          std::uint64_t dropped = 0;
          for (const auto& m : nw.members()) dropped += nw.dropped_packets(m.name);
          nw.heal();
          return dropped;
        },
        [net](const std::string& process, double fraction) { return net().drop(process, fraction); },
        [net](const std::string& process, int handle) -> std::uint64_t {
          isolation::Network& nw = net();
          const std::uint64_t dropped = nw.dropped_packets(process);
          nw.remove_drop(process, handle);
          return dropped;
        });
  }
  if (containers)  // kill, pause, resume, restart: podman kill, pause, unpause of the process's container
    injector.set_container_hooks([&](const std::string& process, int sig) { return containers->signal(process, sig); },
                                 [&](const std::string& process) { return containers->current_container(process); });
  Supervisor sup;
  const std::string bin = runtime::executable_dir();
  const auto common = [&](std::vector<std::string> argv) {
    for (const std::string& a :
         {std::string("--scenario"), scenario_copy, std::string("--agents"), std::to_string(n), std::string("--seed"),
          std::to_string(sc.seed), std::string("--run-dir"), run_dir, std::string("--log-level"), opts.log_level,
          std::string("--domain"), std::to_string(domain)})
      argv.push_back(a);
    if (secure) argv.insert(argv.end(), {"--security", "secure"});
    if (naming == dds::Naming::ros2) argv.insert(argv.end(), {"--dds-naming", "ros2"});
    return argv;
  };
  const auto child = [&](const std::string& name, std::vector<std::string> argv, std::uint32_t incarnation = 0) {
    ChildSpec c;
    c.name = name;
    c.argv = common(std::move(argv));
    c.stdout_path = run_dir + "/" + name + ".out";
    c.stderr_path = opts.quiet || opts.json ? run_dir + "/" + name + ".err" : "";
    c.log_path = run_dir + "/" + name + ".log";
    if (name != "recorder" && name.rfind("pack-", 0) != 0)
      c.argv.insert(c.argv.end(), {"--faults", injector.fault_file(name)});
    if (containers) {
      // A foreground `podman run` of the program in the image: it ends with the container.
      const std::string program = fs::path(c.argv.front()).filename().string();
      const std::vector<std::string> args(c.argv.begin() + 1, c.argv.end());
      c.argv =
          containers->run_argv(name, incarnation, program, args, {"CYCLONEDDS_URI=" + secured(netns_uri(name), name)});
      c.env = containers->podman_env();
    } else if (netns) {
      c.netns_path = netns->net->netns_path(name);
      c.env.push_back("CYCLONEDDS_URI=" + secured(netns_uri(name), name));
    } else {
      c.env.push_back("CYCLONEDDS_URI=" + secured(dds_uri, name));
    }
    return c;
  };

  const auto t0 = SteadyClock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(SteadyClock::now() - t0).count(); };
  std::map<std::string, std::string> logs;
  std::map<std::string, pid_t> pids;
  auto start = [&](const ChildSpec& c) {
    pids[c.name] = fault_pids[c.name] = sup.start(c);
    logs[c.name] = c.log_path;
  };
  progress.message("swarm run: " + sc.name + " with " + std::to_string(n) + " agents" +
                   (per_process > 1
                        ? " in " + std::to_string(packs.size()) + " processes of up to " + std::to_string(per_process)
                        : "") +
                   ", seed " + std::to_string(sc.seed) + " -> " + run_dir);
  // The recorder first, in a supervisor of its own (sup.wait_all waits for the mission's
  // processes only), and the world once its readers exist (RUN_DIR/recorder.ready).
  Supervisor recorder_sup;
  {
    const ChildSpec rc = child("recorder", {bin + "/swarm-recorder", "--command-line", "swarm run " + opts.scenario});
    logs[rc.name] = rc.log_path;
    fault_pids[rc.name] = recorder_sup.start(rc);
    // (a container's start takes a podman run, longer on a loaded machine)
    const auto ready_deadline = SteadyClock::now() + std::chrono::seconds(containers ? 30 : 10);
    while (!fs::exists(fs::path(run_dir) / "recorder.ready") && SteadyClock::now() < ready_deadline &&
           !runtime::stop_requested() && recorder_sup.running() > 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!fs::exists(fs::path(run_dir) / "recorder.ready"))
      progress.message("! the recorder is not ready (see " + rc.log_path + "); the run goes on");
  }
  {
    ChildSpec world =
        child("field_service", {bin + "/swarm-field-service", "--start-timeout", std::to_string(opts.start_timeout_s)});
    // The world's first step waits (at most 10 s) until the recorder has every agent.
    if (fs::exists(fs::path(run_dir) / "recorder.ready"))
      world.argv.insert(world.argv.end(), {"--wait-for-recorder", "10"});
    start(world);
  }
  std::vector<ChildExit> exits, recorder_exits;
  std::vector<std::string> failures;
  bool interrupted = false, aborted = false, field_done = false, none_started = false;
  std::set<std::string> alive;
  injector.set_start_again([&](const std::string& name, std::uint32_t incarnation) -> pid_t {
    if (containers) containers->remove_current(name);  // the killed container (its address is free then)
    if (name == "recorder") {                          // reopens run.db and appends
      const ChildSpec rc =
          child("recorder", {bin + "/swarm-recorder", "--command-line", "swarm run " + opts.scenario}, incarnation);
      return fault_pids[name] = recorder_sup.start(rc);
    }
    const std::string id = name.substr(name.find('-') + 1);
    pack_of.erase(name);  // a restarted agent of a pack runs in a process of its own
    ChildSpec c =
        child(name, {bin + "/swarm-agent", "--id", id, "--incarnation", std::to_string(incarnation)}, incarnation);
    // A restarted process, not a new robot: it resumes where its last pose put it.
    if (const auto it = observer.poses().find(static_cast<msg::AgentId>(std::stoul(id)));
        it != observer.poses().end()) {
      const Vec3& p = it->second.position;
      c.argv.push_back(fmt::format("--start-at={:.17g},{:.17g},{:.17g}", p.x(), p.y(), p.z()));
    }
    for (const auto& [who, arg] : opts.agent_args)
      if (std::to_string(who) == id) c.argv.push_back(arg);
    start(c);
    alive.insert(name);
    return pids[name];
  });
  // Start the agents in waves: each wave is discovered (its poses seen by the launcher) before
  // the next starts. Starting dozens of DDS participants at once on 2 cores makes discovery
  // traffic (every announcement to every participant index) and CPU contention grow together;
  // waves keep each discovery round small.
  const int wave = std::max(1, opts.launch_wave);
  if (!sc.agents.external.empty()) {
    std::string ids;
    for (const int id : sc.agents.external) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
    log->info("external agent(s) {}: not started here; the world waits for their poses (docs/INTEROP.md)", ids);
    progress.message("external agent(s) " + ids + ": start them in DDS domain " + std::to_string(domain) +
                     "; the world waits for their poses (docs/INTEROP.md)");
  }
  if (sc.observers.count > 0)
    progress.message("the world waits for " + std::to_string(sc.observers.count) +
                     " outside observer(s) in DDS domain " + std::to_string(domain) + " (docs/INTEROP.md)");
  // The poses the launcher has seen of the agents it started (external agents come when they come).
  const auto started_seen = [&](int last) {
    int seen = 0;
    for (const auto& [id, p] : observer.poses())
      if (static_cast<int>(id) < last && !sc.agents.is_external(static_cast<int>(id))) ++seen;
    return seen;
  };
  const auto started_below = [&](int last) {
    int c = 0;
    for (int i = 0; i < last; ++i) c += sc.agents.is_external(i) ? 0 : 1;
    return c;
  };
  // Pack mode: waves of `wave` pack processes.
  for (std::size_t first = 0; per_process > 1 && first < packs.size() && !runtime::stop_requested();
       first += static_cast<std::size_t>(wave)) {
    const std::size_t last = std::min(packs.size(), first + static_cast<std::size_t>(wave));
    for (std::size_t p = first; p < last; ++p) {
      const std::string name = "pack-" + std::to_string(packs[p].front());
      std::string ids;
      for (const int i : packs[p]) ids += (ids.empty() ? "" : ",") + std::to_string(i);
      start(child(name, {bin + "/swarm-agent", "--ids", ids}));
      for (const int i : packs[p]) {
        pack_of["agent-" + std::to_string(i)] = name;
        fault_pids["agent-" + std::to_string(i)] = pids[name];
      }
    }
    const int below = packs[last - 1].back() + 1;
    const auto wave_deadline = SteadyClock::now() + std::chrono::seconds(10 + 2 * per_process);
    while (started_seen(below) < started_below(below) && SteadyClock::now() < wave_deadline &&
           !runtime::stop_requested()) {
      observer.poll(std::chrono::milliseconds(20));
      injector.poll(observer, false);
      progress.update(startup_progress(observer.poses().size(), static_cast<std::size_t>(n), elapsed()));
    }
  }
  for (int first = 0; per_process == 1 && first < n && !runtime::stop_requested(); first += wave) {
    const int last = std::min(n, first + wave);
    for (int i = first; i < last; ++i) {
      if (sc.agents.is_external(i)) continue;
      ChildSpec c = child("agent-" + std::to_string(i), {bin + "/swarm-agent", "--id", std::to_string(i)});
      for (const auto& [who, arg] : opts.agent_args)
        if (who == i) c.argv.push_back(arg);
      for (const auto& h : sc.script)  // scenario `script:` requests for help
        if (h.agent == static_cast<msg::AgentId>(i))
          c.argv.push_back("--request-help=" + std::to_string(h.step) + ":" + std::to_string(h.n_min));
      start(c);
    }
    const auto wave_deadline = SteadyClock::now() + std::chrono::seconds(10);
    while (started_seen(last) < started_below(last) && SteadyClock::now() < wave_deadline &&
           !runtime::stop_requested()) {
      observer.poll(std::chrono::milliseconds(20));
      // The world may already be stepping (it waits for the recorder, not for us): a planned fault
      // at step k must fire at k, not once the last wave is seen. Live commands still wait for
      // the whole swarm: a pause of an agent that is still being discovered holds its discovery
      // up, and the run crawls.
      injector.poll(observer, false);
      progress.update(startup_progress(observer.poses().size(), static_cast<std::size_t>(n), elapsed()));
    }
  }

  for (const auto& [name, pid] : pids) alive.insert(name);
  // Supervise until the field service has ended the mission, or we are told to stop.
  while (true) {
    observer.poll(std::chrono::milliseconds(50));
    injector.poll(observer);
    for (auto& e : sup.poll()) {
      if (fault_pids[e.name] == e.pid) alive.erase(e.name);  // (not a restarted agent's old incarnation)
      exits.push_back(e);
      const bool is_field = e.name == "field_service";
      if (is_field) field_done = true;
      const bool clean = e.code == 0 && e.signal == 0;  // agents exit 0 only on the world's stop
      if (!clean && injector.caused(e)) {
        log->info("{} (pid {}) {}: an injected fault", e.name, e.pid, e.describe());
      } else if (!clean) {
        const std::string what = e.name + " (pid " + std::to_string(e.pid) + ") " + e.describe();
        failures.push_back(what);
        log->warn("{}; last lines of its log:\n{}", what, Supervisor::tail(logs[e.name], 5));
        progress.message("! " + what + "; last lines of " + logs[e.name] + ":\n" + Supervisor::tail(logs[e.name], 5));
        if (!is_field && sc.on_agent_exit == scenario::OnAgentExit::abort) aborted = true;
      }
    }
    for (auto& e : recorder_sup.poll()) {  // the record of the rest of the run is lost (verdict.hpp)
      recorder_exits.push_back(e);
      if (!injector.caused(e)) {
        log->error("the recorder (pid {}) {}: the run is no longer recorded", e.pid, e.describe());
        progress.message("! the recorder (pid " + std::to_string(e.pid) + ") " + e.describe() +
                         ": the run is no longer recorded; it will exit 1");
      }
    }
    if (runtime::stop_requested()) {
      interrupted = true;
      break;
    }
    if (aborted || field_done) break;
    std::size_t agents_alive = 0;  // (a pack counts its agents)
    for (const std::string& s : alive)
      if (s.rfind("agent-", 0) == 0)
        ++agents_alive;
      else if (s.rfind("pack-", 0) == 0)
        agents_alive += pack_size(s);
    if (agents_alive == 0 && started_below(n) > 0 && observer.step() == 0 && !observer.stopped()) {
      // Every agent process died before the world's first step (a binary that does not start, a
      // bad flag): the world would wait out its start timeout for nobody.
      none_started = true;
      break;
    }
    progress.update(progress_line(observer, referee, sc,
                                  "agents " + std::to_string(agents_alive) + "/" + std::to_string(n), elapsed()));
  }
  if (observer.participant().ingress().rejected() > 0)
    injector.report_rejection_counts(runtime::rejection_summary(observer.participant().ingress()), observer.step());
  injector.finish();  // continue what a fault paused, so that it can stop
  // Let the agents finish on the world's stop; then make sure nothing is left.
  if (!interrupted && !aborted && !none_started) {
    for (auto& e : sup.wait_all(std::chrono::milliseconds(10000))) {
      exits.push_back(e);
      if ((e.code != 0 || e.signal != 0) && !injector.caused(e))
        failures.push_back(e.name + " (pid " + std::to_string(e.pid) + ") " + e.describe());
    }
  }
  for (auto& e : sup.stop_all(std::chrono::milliseconds(3000))) exits.push_back(e);
  for (int i = 0; i < 5; ++i) observer.poll(std::chrono::milliseconds(20));  // the last events
  progress.update(
      progress_line(observer, referee, sc,
                    final_agents_text(agent_ends(exits, pack_size), static_cast<std::size_t>(started_below(n))),
                    elapsed()),
      true);
  progress.done();
  // Everything that publishes has ended: the recorder drains, checks what it lost, and exits.
  for (auto& e : recorder_sup.stop_all(std::chrono::milliseconds(15000))) recorder_exits.push_back(e);
  json isolation_summary = {{"mode", opts.isolation}};
  const json recorded = report::after_run(run_dir);
  const std::vector<std::string> lost = recording_losses(
      recorder_exits, [&](const ChildExit& e) { return injector.caused(e); }, recorded);
  for (const auto& l : lost) log->error("lost: {}", l);
  json recording = recorded["recording"];
  recording["lost"] = lost;
  recording["complete"] = lost.empty();
  std::vector<std::string> violations = observer.violations();
  if (!recorded["invariant_violations"].is_null()) {
    violations.clear();  // the recorded run's check is the complete one
    for (const auto& v : recorded["violations"]) violations.push_back(v.get<std::string>());
  }

  // ---- summary ---------------------------------------------------------------------------------
  const json field_rep = read_json_file(fs::path(run_dir) / "field_service.report.json");
  json agents = json::array();
  std::vector<msg::Pose> final_poses;
  std::uint64_t sent = 0, received = 0, dropped = 0;
  std::uint64_t group_sent = 0, group_received = 0;  // group-formation protocol (swarm/group/msg)
  std::vector<double> rss;
  const auto add_counts = [&](const json& rep) {
    if (!rep.is_object() || !rep.contains("topics")) return;
    for (const auto& [topic, c] : rep["topics"].items()) {
      sent += c.value("written", 0ULL);
      received += c.value("received", 0ULL);
      dropped += c.value("dropped", 0ULL);
    }
  };
  add_counts(field_rep);
  for (int i = 0; i < n; ++i) {
    const std::string name = "agent-" + std::to_string(i);
    const json rep = read_json_file(fs::path(run_dir) / (name + ".report.json"));
    json a = {{"id", i}, {"pid", pids.count(name) ? pids[name] : fault_pids[name]}};
    if (const auto it = pack_of.find(name); it != pack_of.end()) a["process"] = it->second;
    if (containers) a["container"] = containers->current_container(name);
    msg::Pose p;
    p.agent_id = static_cast<msg::AgentId>(i);
    bool have = false;
    if (auto it = observer.poses().find(p.agent_id); it != observer.poses().end()) {
      p = it->second;
      have = true;
    }
    if (rep.is_object()) {
      const auto& fp = rep["final_position"];
      p.position = Vec3(fp[0].get<double>(), fp[1].get<double>(), fp[2].get<double>());
      have = true;
      a["mode"] = rep.value("mode", "unknown");
      a["steps"] = rep.value("steps", 0);
      a["end"] = rep.value("reason", "");
      a["rss_mb"] = rep.value("rss_mb", 0.0);
      rss.push_back(rep.value("rss_mb", 0.0));
      add_counts(rep);
      if (rep.contains("topics") && rep["topics"].contains("swarm/group/msg")) {
        group_sent += rep["topics"]["swarm/group/msg"].value("written", 0ULL);
        group_received += rep["topics"]["swarm/group/msg"].value("received", 0ULL);
      }
    } else {
      a["mode"] = have ? msg::to_string(p.mode) : "unknown";
      a["end"] = sc.agents.is_external(i) ? "external (not started by swarm run)"
                                          : "no report (the process did not finish cleanly)";
    }
    if (sc.agents.is_external(i)) a["external"] = true;
    a["final_position"] = have ? json::array({p.position.x(), p.position.y(), p.position.z()}) : json(nullptr);
    a["distance_to_source"] =
        have && sc.world.targets.empty() && sc.strategy.type != scenario::StrategyType::surface_curve
            ? json(referee.distance_to_source(p.position))
            : json(nullptr);
    if (have) final_poses.push_back(p);
    agents.push_back(a);
  }
  const msg::Step steps = field_rep.is_object() ? field_rep.value("steps", observer.step()) : observer.step();
  const mission::Verdict v = referee.judge(steps, final_poses);
  const std::string reason = interrupted    ? "interrupted"
                             : none_started ? "aborted: every agent process exited before the world's first step"
                             : aborted      ? "aborted: an agent exited and the scenario says on_agent_exit: abort"
                             : field_rep.is_object()
                                 ? field_rep.value("reason", std::string("unknown"))
                                 : (observer.stopped() ? observer.stop_reason() : "field service failed");
  const bool converged = reason == "converged";
  // A mission without a source to reach (tracking, Sec. 6.4; a level surface, Ch. VII) succeeds
  // by running its course.
  const bool tracking = !sc.world.targets.empty();
  const bool surface = sc.strategy.type == scenario::StrategyType::surface_curve;
  const bool succeeded = converged || ((tracking || surface) && reason == "max_steps");

  json switches = json::array();
  for (const auto& s : observer.switches())
    switches.push_back({{"step", s.step},
                        {"agent", s.agent_id},
                        {"from", msg::to_string(s.from)},
                        {"to", msg::to_string(s.to)},
                        {"reason", s.reason}});
  json groups = json::array();
  for (const auto& [id, g] : observer.groups())
    groups.push_back(
        {{"id", id},
         {"name", report::readable_group_name(static_cast<std::int64_t>(id), static_cast<std::int64_t>(g.formed_step))},
         {"members", g.members},
         {"n_min", g.n_min},
         {"formed_step", g.formed_step},
         {"dissolved_step", g.dissolved_step ? json(*g.dissolved_step) : json(nullptr)},
         {"changes", g.changes}});
  json faults = json::array();
  for (const auto& e : observer.events())
    if (e.kind.rfind("fault", 0) == 0)
      faults.push_back({{"step", e.step}, {"kind", e.kind}, {"detail", json::parse(e.detail, nullptr, false)}});

  // Samples the processes' ingress checks rejected (docs/SECURITY.md), from their reports.
  json rejected = {{"total", 0}, {"by", json::array()}};
  const auto add_rejected = [&](const std::string& process, const json& list) {
    if (!list.is_array()) return;
    for (const auto& r : list) {
      json row = r;
      row["process"] = process;
      rejected["total"] = rejected["total"].get<std::uint64_t>() + r.value("count", 0ULL);
      rejected["by"].push_back(row);
    }
  };
  add_rejected("field_service", field_rep.is_object() ? field_rep.value("rejected", json()) : json());
  for (int i = 0; i < n; ++i) {
    const std::string name = "agent-" + std::to_string(i);
    const json rep = read_json_file(fs::path(run_dir) / (name + ".report.json"));
    if (rep.is_object()) add_rejected(name, rep.value("rejected", json()));
  }
  {
    const json rec = read_json_file(fs::path(run_dir) / "recorder.report.json");
    if (rec.is_object()) add_rejected("recorder", rec.value("rejected", json()));
  }
  add_rejected("launcher", runtime::rejections_json(observer.participant().ingress().counts()));

  json summary = {
      {"scenario", sc.name},
      {"scenario_path", path},
      {"seed", sc.seed},
      {"steps", steps},
      {"converged", converged},
      {"reason", reason},
      {"final_distance", final_poses.empty() || tracking || surface ? json(nullptr) : json(v.min_distance)},
      {"wall_time_s", elapsed()},
      {"agents", agents},
      {"switches", switches},
      {"groups", groups},
      {"faults", faults},
      {"invariant_violations", recorded["invariant_violations"].is_null() ? json(observer.violations().size())
                                                                          : recorded["invariant_violations"]},
      {"violations", violations},
      {"recording", recording},
      {"report_dir", recorded["report_dir"]},
      {"pictures", recorded["pictures"]},
      {"process_failures", failures},
      {"rejected", rejected},
      {"messages",
       {{"sent", sent},
        {"received", received},
        {"dropped", dropped},
        {"group_protocol", {{"sent", group_sent}, {"received", group_received}}}}},
      {"processes", {{"agent_processes", agent_processes}, {"agents_per_process", per_process}}},
      {"startup",
       {{"all_agents_ready_s", observer.all_ready_at() ? json(*observer.all_ready_at()) : json(nullptr)},
        {"rss_mb_per_agent_median", rss.empty() ? json(nullptr) : json(*core::median(rss))},
        {"rss_mb_per_agent_max", rss.empty() ? json(nullptr) : json(*std::max_element(rss.begin(), rss.end()))}}},
      {"isolation", isolation_summary},
      {"security", secure ? json{{"mode", "secure"},
                                 {"credentials_dir", credentials->dir().string()},
                                 {"credentials_s", credentials_s}}
                          : json{{"mode", "plain"}}},
      {"dds_domain", domain},
      {"dds_naming", naming == dds::Naming::ros2 ? json{{"naming", "ros2"},
                                                        {"mirrored",
                                                         {{"poses", observer.mirror()->written().poses},
                                                          {"readings", observer.mirror()->written().readings},
                                                          {"estimates", observer.mirror()->written().estimates}}}}
                                                 : json{{"naming", "swarm"}}},
      {"run_dir", run_dir},
  };
  if (tracking) summary["tracking"] = recorded.contains("tracking") ? recorded["tracking"] : json(nullptr);
  if (surface) summary["surface"] = recorded.contains("surface") ? recorded["surface"] : json(nullptr);
  observer.participant().ingress().on_rejection({});
  injector_holder.reset();
  observer_holder.reset();
  if (netns) {  // every process and participant has ended: remove the namespaces now (and measure it)
    const std::vector<std::string> left = netns->net->teardown();
    for (const auto& ns : left)
      summary["process_failures"].push_back("network namespace " + ns + " could not be removed (swarm clean)");
    summary["isolation"].update({{"prefix", netns->net->prefix()},
                                 {"namespaces", netns->net->members().size() + 1},
                                 {"setup_s", netns->net->setup_seconds()},
                                 {"teardown_s", netns->net->teardown_seconds()}});
    log->info("isolation netns: torn down in {:.3f} s", netns->net->teardown_seconds());
  }
  if (containers) {  // every container has ended (the observer's last, after its participant)
    const std::vector<std::string> left = containers->teardown();
    for (const auto& what : left) summary["process_failures"].push_back(what + " (swarm clean)");
    summary["isolation"].update({{"prefix", containers->prefix()},
                                 {"network", containers->network()},
                                 {"subnet", containers->subnet()},
                                 {"image", opts.image},
                                 {"containers", containers->members().size()},
                                 {"setup_s", containers->setup_seconds()},
                                 {"teardown_s", containers->teardown_seconds()}});
    log->info("isolation container: torn down in {:.3f} s", containers->teardown_seconds());
  }
  {
    std::ofstream f(fs::path(run_dir) / "summary.json");
    f << summary.dump(2, ' ', false, json::error_handler_t::replace) << '\n';
  }
  log->info("run ended: {} after {} steps", reason, steps);
  log->flush();

  RunOutcome out;
  out.summary = std::move(summary);
  // A run whose record lost data is not a success, whatever the mission did (verdict.hpp).
  out.exit_code =
      interrupted ? runtime::kExitInterrupted : (succeeded && lost.empty() ? runtime::kExitOk : runtime::kExitFailure);
  return out;
}

std::string format_summary(const json& s) {
  std::ostringstream o;
  char buf[160];
  const bool tracking = s.contains("tracking"), surface = s.contains("surface");
  o << "\nscenario " << s["scenario"].get<std::string>() << ", seed " << s["seed"] << ": "
    << (tracking                     ? "tracked the target for "
        : surface                    ? "tracked the level surface for "
        : s["converged"].get<bool>() ? "converged after "
                                     : "did not converge after ")
    << s["steps"] << " steps (" << s["reason"].get<std::string>() << ")";
  if (!s["final_distance"].is_null()) {
    std::snprintf(buf, sizeof buf, ", closest agent %.3f from the source", s["final_distance"].get<double>());
    o << buf;
  }
  std::snprintf(buf, sizeof buf, ", %.1f s wall time\n", s["wall_time_s"].get<double>());
  o << buf;
  o << "  agent    pid   mode         steps  final position              distance\n";
  // Agents with nothing to show (no pose seen, no report) are counted, not listed: an interrupted
  // start of 500 agents is two lines, not 500 rows of "unknown".
  std::vector<int> never_started, silent;
  for (const auto& a : s["agents"]) {
    if (!a["final_position"].is_null() || a.value("mode", std::string()) != "unknown") continue;
    (a.value("pid", 0) == 0 ? never_started : silent).push_back(a["id"].get<int>());
  }
  for (const auto& a : s["agents"]) {
    if (a["final_position"].is_null() && a.value("mode", std::string()) == "unknown") continue;
    std::string pos = "-";
    if (!a["final_position"].is_null()) {
      std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", a["final_position"][0].get<double>(),
                    a["final_position"][1].get<double>(), a["final_position"][2].get<double>());
      pos = buf;
    }
    std::snprintf(
        buf, sizeof buf, "  %-5d %7d  %-12s %5d  %-26s %s\n", a["id"].get<int>(), a["pid"].get<int>(),
        a.value("mode", std::string("?")).c_str(), a.value("steps", 0), pos.c_str(),
        a["distance_to_source"].is_null() ? "-" : std::to_string(a["distance_to_source"].get<double>()).c_str());
    o << buf;
  }
  if (!never_started.empty())
    o << "  " << never_started.size() << (never_started.size() == 1 ? " agent" : " agents") << " never started ("
      << id_ranges(never_started) << ")\n";
  if (!silent.empty())
    o << "  " << silent.size() << (silent.size() == 1 ? " agent" : " agents")
      << " started but sent no pose and wrote no report (" << id_ranges(silent) << ")\n";
  if (s.contains("processes")) {
    const auto& pr = s["processes"];
    o << "  processes: " << pr.value("agent_processes", 0) << " agent processes, " << pr.value("agents_per_process", 1)
      << (pr.value("agents_per_process", 1) > 1 ? " agents each (pack mode)\n" : " agent each\n");
  }
  const auto& m = s["messages"];
  o << "  messages: " << m["sent"] << " sent, " << m["received"] << " received, " << m["dropped"]
    << " dropped readings\n";
  const auto& st = s["startup"];
  if (!st["all_agents_ready_s"].is_null()) {
    std::snprintf(buf, sizeof buf,
                  "  startup: every agent saw every other after %.3f s; RSS per agent %.1f MB (median)\n",
                  st["all_agents_ready_s"].get<double>(),
                  st["rss_mb_per_agent_median"].is_null() ? 0.0 : st["rss_mb_per_agent_median"].get<double>());
    o << buf;
  }
  o << "  groups: " << s["groups"].size() << ", switches: " << s["switches"].size()
    << ", faults: " << s["faults"].size() << ", invariant violations: " << s["invariant_violations"] << "\n";
  for (const auto& v : s["violations"]) o << "    ! " << v.get<std::string>() << "\n";
  for (const auto& f : s["process_failures"]) o << "    ! " << f.get<std::string>() << "\n";
  if (s.contains("rejected") && s["rejected"].value("total", 0ULL) > 0) {
    const auto& r = s["rejected"];
    o << "  rejected samples: " << r["total"] << " (the ingress checks, docs/SECURITY.md)\n";
    std::size_t shown = 0;
    for (const auto& row : r["by"]) {
      if (++shown > 10) {
        o << "    ... " << (r["by"].size() - 10) << " more in summary.json\n";
        break;
      }
      o << "    " << row.value("count", 0ULL) << " " << row.value("topic", std::string()) << " by "
        << json(row.value("writer", std::string())).dump(-1, ' ', false, json::error_handler_t::replace) << ": "
        << row.value("reason", std::string()) << " (at " << row.value("process", std::string()) << ")\n";
    }
  }
  if (s.contains("recording")) o << recording_text(s["recording"]);
  o << report::mission_text(s);
  if (s.contains("pictures") && !s["pictures"].empty()) {
    o << "  pictures:";
    for (const auto& p : s["pictures"]) o << " " << fs::path(p.get<std::string>()).filename().string();
    o << " in " << s["report_dir"].get<std::string>() << "\n";
  }
  o << "  run folder: " << s["run_dir"].get<std::string>() << "\n";
  return o.str();
}

}  // namespace swarm::launcher
