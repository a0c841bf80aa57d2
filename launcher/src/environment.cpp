#include "environment.hpp"

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "swarm/dds/config.hpp"
#include "swarm/isolation/cyclone_config.hpp"
#include "swarm/launcher/preflight.hpp"
#include "swarm/runtime/ingress.hpp"
#include "swarm/runtime/logging.hpp"
#include "swarm/runtime/signals.hpp"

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

RunEnvironment::RunEnvironment(const RunOptions& opts, const LaunchPlan& plan, const field::World& world,
                               Progress& progress)
    : opts_(opts), plan_(plan), world_(world), bin_(runtime::executable_dir()) {
  make_run_folder();
  configure_dds();
  log_ = runtime::setup_logging({"launcher", run_dir_ + "/launcher.log", opts_.log_level, !opts_.quiet});
  if (credentials_)
    log_->info("secure mode: credentials of {} processes in {} ({:.3f} s)", plan_.agents + 3,
               credentials_->dir().string(), credentials_s_);
  log_->info("run {} of scenario {} ({} agents, seed {}), DDS domain {}, config {}", run_dir_, plan_.path, plan_.agents,
             plan_.sc.seed, domain_, dds_uri_);
  runtime::install_stop_handlers();  // (already done by a main that calls this first)
  isolate(progress);
  observe();
  inject();
}

RunEnvironment::~RunEnvironment() {
  if (torn_down_) return;
  if (observer_) observer_->participant().ingress().on_rejection({});
  injector_.reset();
  observer_.reset();
}

void RunEnvironment::make_run_folder() {
  // (a container run: absolute, the path under which the run folder is mounted in every container)
  const std::string d = opts_.out_dir.empty() ? default_run_dir(plan_.sc) : opts_.out_dir;
  run_dir_ = opts_.isolation == "container" ? fs::absolute(d).lexically_normal().string() : d;
  // A second run would be appended to the first one's database (the recorder appends, for its own
  // restarts) and mix two runs' steps: refuse before anything starts.
  if (fs::exists(fs::path(run_dir_) / "run.db"))
    throw scenario::ScenarioError("swarm run", 0, "--out",
                                  run_dir_ + " already holds a run (run.db): choose another folder or remove this one");
  // Writable, and room for the run's estimated size (preflight.hpp): refused before anything starts.
  prepare_out_dir(run_dir_, plan_.estimated_bytes);
  scenario_copy_ = (fs::path(run_dir_) / "scenario.yaml").string();
  std::ofstream f(scenario_copy_);
  f << plan_.sc.text;
}

void RunEnvironment::configure_dds() {
  if (!opts_.domain) lease_.emplace();
  domain_ = opts_.domain ? *opts_.domain : lease_->domain();
  common_ = common_args(plan_, scenario_copy_, run_dir_, opts_.log_level, domain_);
  // This run's DDS configuration: given to every child (CYCLONEDDS_URI in its environment) and to
  // the observer's participant explicitly, never through this process's environment, so that
  // runs started one after another in one process (swarm sweep --mode dds) each get their own.
  const bool shipped_config = !opts_.dds_config && !std::getenv("CYCLONEDDS_URI");
  dds_uri_ = dds::resolve_config(opts_.dds_config, runtime::share_path("deploy/cyclonedds.xml"));
  if (shipped_config) {
    // Size the config to this run (its processes are alone in their domain): the index range,
    // and for large runs the lease and heartbeats (dds::sizing_fragment).
    dds_uri_ += "," + dds::sizing_fragment(plan_.participants);
  }
  // Secure mode: the run's CA, every process's identity and permissions, before anything starts
  // (a folder where they cannot be written, or an OpenSSL failure, stops the run here).
  const auto t_credentials = SteadyClock::now();
  if (plan_.secure)
    credentials_.emplace(
        security::RunCredentials::create(fs::path(run_dir_) / "security", domain_, plan_.credential_processes));
  credentials_s_ = std::chrono::duration<double>(SteadyClock::now() - t_credentials).count();
  timing_ = dds::timing_fragment(plan_.agents + 3);
}

void RunEnvironment::isolate(Progress& progress) {
  // A crashed launcher's namespaces (see `swarm clean`) go first.
  if (::geteuid() == 0) {
    const isolation::CleanResult cleaned = isolation::clean_leftovers();
    if (!cleaned.removed_namespaces.empty())
      log_->warn("removed {} network namespaces left by a launcher that died", cleaned.removed_namespaces.size());
    for (const auto& e : cleaned.errors) log_->warn("leftover: {}", e);
  }
  if (opts_.isolation == "netns") {
    netns_.emplace(isolation::create_run_network(run_dir_, plan_.agents, std::max(1, domain_),
                                                 runtime::share_path("deploy/cyclonedds.xml")));
    member_configs_ = netns_->config_uri;
    log_->info("isolation netns: prefix {}, {} namespaces set up in {:.3f} s (state {})", netns_->net->prefix(),
               netns_->net->members().size() + 1, netns_->net->setup_seconds(), netns_->net->state_file());
  }
  if (opts_.isolation == "container") start_containers(progress);
}

void RunEnvironment::start_containers(Progress& progress) {
  const std::string containers_conf = runtime::share_path("deploy/podman/containers.conf");
  const isolation::ContainerCleanResult cleaned = isolation::clean_container_leftovers(containers_conf);
  if (!cleaned.removed_containers.empty() || !cleaned.removed_networks.empty())
    log_->warn("removed {} containers and {} podman networks left by a launcher that died",
               cleaned.removed_containers.size(), cleaned.removed_networks.size());
  for (const auto& e : cleaned.errors) log_->warn("leftover: {}", e);
  isolation::ContainerOptions co;
  co.image = opts_.image;
  co.containers_conf = containers_conf;
  co.run_dir = run_dir_;
  co.workdir = run_dir_;
  containers_ = isolation::ContainerRun::create(isolation::run_members(plan_.agents), co);
  member_configs_ = isolation::write_member_configs(
      run_dir_, containers_->members(), isolation::read_text_file(runtime::share_path("deploy/cyclonedds.xml")));
  write_container_isolation_json(*containers_, opts_.image, run_dir_);
  log_->info("isolation container: network {} ({}), image {}, the observer's container up in {:.3f} s (state {})",
             containers_->network(), containers_->subnet(), opts_.image, containers_->setup_seconds(),
             containers_->state_file());
  // An image built from other programs than this launcher's runs other code (other trajectories).
  const std::string built_from =
      containers_
          ->podman({"image", "inspect", "--format",
                    std::string("{{index .Labels \"") + isolation::kProgramsLabel + "\"}}", opts_.image})
          .output;
  if (built_from.substr(0, built_from.find('\n')) != isolation::programs_fingerprint(runtime::executable_dir())) {
    log_->warn("the image {} was not built from the programs in {}", opts_.image, runtime::executable_dir());
    progress.message("! the image " + opts_.image + " was not built from the programs in " + runtime::executable_dir() +
                     ": rebuild it with deploy/podman/build-image.sh --tag " + opts_.image);
  }
}

void RunEnvironment::observe() {
  std::optional<isolation::NetnsGuard> in_observer_netns;
  if (netns_) in_observer_netns.emplace(netns_->net->netns_path("observer"));
  if (containers_) in_observer_netns.emplace(containers_->observer_netns());
  // "launcher": the identity of the observer's participant, on which the injector writes its
  // events (fault_injected, ...): the other processes' ingress checks accept them by it.
  dds::ParticipantOptions po{static_cast<dds_domainid_t>(domain_),
                             {},
                             secured(!member_configs_.empty() ? member_uri("observer") : dds_uri_, "launcher"),
                             "launcher",
                             static_cast<std::uint32_t>(plan_.agents),
                             plan_.sc.stop.max_steps};
  po.security = plan_.secure ? dds::Security::secure : dds::Security::plain;
  po.naming = plan_.naming;
  observer_.emplace(po);
  // ROS 2 mirrors (docs/INTEROP.md, "ROS 2"): each reading's variance is the world's noise model's
  // at its true value, where and when it was taken.
  if (plan_.naming == dds::Naming::ros2)
    observer_->mirror_ros2(static_cast<std::uint32_t>(plan_.agents), plan_.sc.clock.dt,
                           [&world = world_](const msg::Reading& r) {
                             return world.noise().variance(world.field().value(r.position), r.step, &r.position);
                           });
  in_observer_netns.reset();
  observer_->expect_agents(static_cast<std::size_t>(plan_.agents));
}

void RunEnvironment::inject() {
  const auto pid_of = [this](const std::string& name) -> std::optional<pid_t> {
    const auto it = fault_pids_.find(name);
    return it == fault_pids_.end() ? std::nullopt : std::optional<pid_t>(it->second);
  };
  const auto pack_of = [this](const std::string& name) -> std::optional<std::string> {
    const auto it = pack_of_.find(name);
    return it == pack_of_.end() ? std::nullopt : std::optional<std::string>(it->second);
  };
  injector_.emplace(plan_.sc.faults, plan_.agents, plan_.sc.seed, run_dir_, observer_->participant(), log_,
                    FaultInjector::Hooks{pid_of, nullptr, nullptr, nullptr, nullptr, nullptr,
                                         plan_.per_process > 1 ? std::function(pack_of) : nullptr, nullptr, nullptr});
  runtime::report_rejections(observer_->participant(), log_, [this](const std::string& detail, msg::Step) {
    injector_->report_rejection(json::parse(detail), observer_->step());
  });
  if (netns_ || containers_) {
    // nft in the members' namespaces: the run's own, or its containers' (looked up each time: a
    // restarted container has a new one).
    const auto net = [this]() -> isolation::Network& { return netns_ ? *netns_->net : containers_->fault_network(); };
    isolation::ContainerRun* const containers = containers_.get();
    injector_->set_network_hooks(
        [net, containers](const std::vector<std::string>& a, const std::vector<std::string>& b) {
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
  if (containers_)  // kill, pause, resume, restart: podman kill, pause, unpause of the process's container
    injector_->set_container_hooks(
        [this](const std::string& process, int sig) { return containers_->signal(process, sig); },
        [this](const std::string& process) { return containers_->current_container(process); });
}

std::string RunEnvironment::member_uri(const std::string& member) const {
  for (const auto& [name, uri] : member_configs_)
    if (name == member) return uri + "," + timing_;
  throw std::out_of_range("no Cyclone config for '" + member + "'");
}

std::string RunEnvironment::secured(std::string uri, const std::string& process) const {
  if (credentials_) uri += ",file://" + credentials_->config_file(process).string();
  return uri;
}

ChildSpec RunEnvironment::child(const ProcessSpec& p, std::uint32_t incarnation) const {
  ChildSpec c;
  c.name = p.name;
  c.argv = {bin_ + "/" + p.program};
  c.argv.insert(c.argv.end(), p.args.begin(), p.args.end());
  c.argv.insert(c.argv.end(), common_.begin(), common_.end());
  c.stdout_path = run_dir_ + "/" + p.name + ".out";
  c.stderr_path = opts_.quiet || opts_.json ? run_dir_ + "/" + p.name + ".err" : "";
  c.log_path = run_dir_ + "/" + p.name + ".log";
  if (p.fault_file) c.argv.insert(c.argv.end(), {"--faults", injector_->fault_file(p.name)});
  c.argv.insert(c.argv.end(), p.tail.begin(), p.tail.end());
  if (containers_) {
    // A foreground `podman run` of the program in the image: it ends with the container.
    const std::string program = fs::path(c.argv.front()).filename().string();
    const std::vector<std::string> args(c.argv.begin() + 1, c.argv.end());
    c.argv = containers_->run_argv(p.name, incarnation, program, args,
                                   {"CYCLONEDDS_URI=" + secured(member_uri(p.name), p.name)});
    c.env = containers_->podman_env();
  } else if (netns_) {
    c.netns_path = netns_->net->netns_path(p.name);
    c.env.push_back("CYCLONEDDS_URI=" + secured(member_uri(p.name), p.name));
  } else {
    c.env.push_back("CYCLONEDDS_URI=" + secured(dds_uri_, p.name));
  }
  return c;
}

json RunEnvironment::security_summary() const {
  return credentials_ ? json{{"mode", "secure"},
                             {"credentials_dir", credentials_->dir().string()},
                             {"credentials_s", credentials_s_}}
                      : json{{"mode", "plain"}};
}

void RunEnvironment::teardown(json& summary) {
  observer_->participant().ingress().on_rejection({});
  injector_.reset();
  observer_.reset();
  torn_down_ = true;
  if (netns_) {  // every process and participant has ended: remove the namespaces now (and measure it)
    const std::vector<std::string> left = netns_->net->teardown();
    for (const auto& ns : left)
      summary["process_failures"].push_back("network namespace " + ns + " could not be removed (swarm clean)");
    summary["isolation"].update({{"prefix", netns_->net->prefix()},
                                 {"namespaces", netns_->net->members().size() + 1},
                                 {"setup_s", netns_->net->setup_seconds()},
                                 {"teardown_s", netns_->net->teardown_seconds()}});
    log_->info("isolation netns: torn down in {:.3f} s", netns_->net->teardown_seconds());
  }
  if (containers_) {  // every container has ended (the observer's last, after its participant)
    const std::vector<std::string> left = containers_->teardown();
    for (const auto& what : left) summary["process_failures"].push_back(what + " (swarm clean)");
    summary["isolation"].update({{"prefix", containers_->prefix()},
                                 {"network", containers_->network()},
                                 {"subnet", containers_->subnet()},
                                 {"image", opts_.image},
                                 {"containers", containers_->members().size()},
                                 {"setup_s", containers_->setup_seconds()},
                                 {"teardown_s", containers_->teardown_seconds()}});
    log_->info("isolation container: torn down in {:.3f} s", containers_->teardown_seconds());
  }
}

}  // namespace swarm::launcher
