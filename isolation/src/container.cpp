#include "swarm/isolation/container.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "owner.hpp"

namespace swarm::isolation {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr const char* kIpForward = "/proc/sys/net/ipv4/ip_forward";

std::string read_ip_forward() {
  std::ifstream f(kIpForward);
  std::string v;
  f >> v;
  return v;
}

bool write_ip_forward(const std::string& v) {
  std::ofstream f(kIpForward);
  f << v << '\n';
  return static_cast<bool>(f);
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  return s;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!trim(l).empty()) out.push_back(trim(l));
  return out;
}

std::string state_dir_or_default(const std::string& d) { return d.empty() ? default_container_state_dir() : d; }

// Removes every container and the network labelled io.swarm.run=`prefix`.
struct Removed {
  std::vector<std::string> containers, networks, errors;
};
Removed remove_run_objects(const std::string& conf, const std::string& prefix) {
  Removed r;
  const std::string filter = std::string("label=") + kRunLabel + "=" + prefix;
  const CommandResult ps = podman(conf, {"ps", "-a", "--filter", filter, "--format", "{{.Names}}"});
  const std::vector<std::string> names = ps.ok() ? lines(ps.output) : std::vector<std::string>{};
  if (!names.empty()) {
    std::vector<std::string> args{"rm", "-f", "-t", "0"};
    args.insert(args.end(), names.begin(), names.end());
    const CommandResult rm = podman(conf, args);
    const CommandResult left = podman(conf, {"ps", "-a", "--filter", filter, "--format", "{{.Names}}"});
    const std::vector<std::string> remaining = left.ok() ? lines(left.output) : names;
    for (const auto& n : names)
      if (std::find(remaining.begin(), remaining.end(), n) == remaining.end())
        r.containers.push_back(n);
      else
        r.errors.push_back("cannot remove container " + n + ": " + trim(rm.output));
  }
  const CommandResult nets = podman(conf, {"network", "ls", "--filter", filter, "--format", "{{.Name}}"});
  for (const auto& n : nets.ok() ? lines(nets.output) : std::vector<std::string>{}) {
    const CommandResult rm = podman(conf, {"network", "rm", "-f", n});
    if (rm.ok())
      r.networks.push_back(n);
    else
      r.errors.push_back("cannot remove podman network " + n + ": " + trim(rm.output));
  }
  return r;
}

}  // namespace

std::string default_container_state_dir() {
  if (const char* d = std::getenv("SWARM_STATE_DIR"); d && *d) return (fs::path(d) / "containers").string();
  return "/run/swarm/containers";
}

CommandResult podman(const std::string& containers_conf, const std::vector<std::string>& args) {
  return run_command("podman", args, {}, {}, {"CONTAINERS_CONF=" + containers_conf});
}

std::string container_unavailable_reason(const std::string& image, const std::string& conf) {
  if (::geteuid() != 0)
    return "containers need root here (podman as root: rootless podman lacks the user namespaces of this machine); run "
           "as root or use --isolation none";
  if (find_tool("podman").empty()) return "`podman` is not installed (Debian: podman runc; see deploy/install-deps.sh)";
  if (find_tool("runc").empty()) return "`runc` is not installed (Debian: runc; crun does not start containers here)";
  if (::access(conf.c_str(), R_OK) != 0)
    return "the podman settings " + conf + " are missing (deploy/podman/containers.conf)";
  if (!podman(conf, {"image", "exists", image}).ok())
    return "no image " + image + ": build it from this build with `deploy/podman/build-image.sh --tag " + image +
           "` (docs/DEPLOYMENT.md)";
  return {};
}

std::string programs_fingerprint(const std::string& bin_dir) {
  std::string out;
  for (const char* p : {"swarm-agent", "swarm-field-service", "swarm-recorder"}) {
    struct stat st {};
    const std::string path = (fs::path(bin_dir) / p).string();
    out += (out.empty() ? "" : ",") + std::string(p) + ":";
    if (::stat(path.c_str(), &st) == 0)
      out += std::to_string(static_cast<long long>(st.st_size)) + ":" +
             std::to_string(static_cast<long long>(st.st_mtime));
    else
      out += "missing";
  }
  return out;
}

// ---- ContainerRun ------------------------------------------------------------------------------

void ContainerRun::write_state() const {
  write_state_file(state_file_, {{"mode", "container"},
                                 {"prefix", prefix_},
                                 {"network", network_},
                                 {"run_dir", opts_.run_dir},
                                 {"image", opts_.image},
                                 {"ip_forward_before", ip_forward_before_}});
}

std::unique_ptr<ContainerRun> ContainerRun::create(const std::vector<std::string>& names, const ContainerOptions& o) {
  if (names.empty() || names.size() > 250) throw std::invalid_argument("containers: 1..250 members");
  if (names.front() != "observer") throw std::invalid_argument("containers: the first member is the observer");
  const auto t0 = Clock::now();
  std::unique_ptr<ContainerRun> run(new ContainerRun());
  run->opts_ = o;
  run->opts_.run_dir = fs::absolute(o.run_dir).lexically_normal().string();
  run->prefix_ = random_prefix();
  run->network_ = run->prefix_;
  run->ip_forward_before_ = read_ip_forward();
  const std::string dir = state_dir_or_default(o.state_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the container state folder " + dir + ": " + ec.message());
  run->state_file_ = (fs::path(dir) / (run->prefix_ + ".json")).string();
  if (fs::exists(run->state_file_)) throw std::runtime_error("container run prefix " + run->prefix_ + " is in use");
  run->write_state();  // before the network: a crash from here on leaves a findable trail
  try {
    const auto check = [](const CommandResult& r, const std::string& what) {
      if (!r.ok()) throw std::runtime_error(what + " failed (exit " + std::to_string(r.code) + "): " + trim(r.output));
    };
    // Internal: no gateway and no route off the bridge; no DNS (every member has a fixed address,
    // and aardvark-dns would be one more process on the host).
    check(run->podman({"network", "create", "--internal", "--disable-dns", "--label",
                       std::string(kRunLabel) + "=" + run->prefix_, run->network_}),
          "podman network create " + run->network_);
    const CommandResult sub =
        run->podman({"network", "inspect", run->network_, "--format", "{{range .Subnets}}{{.Subnet}} {{end}}"});
    check(sub, "podman network inspect " + run->network_);
    std::smatch m;
    const std::string subnet = trim(sub.output);
    if (!std::regex_search(subnet, m, std::regex(R"((\d+\.\d+\.\d+)\.0/24)")))
      throw std::runtime_error("podman gave the network " + run->network_ + " the subnet '" + subnet + "', not a /24");
    run->subnet_ = m[0].str();
    for (std::size_t k = 0; k < names.size(); ++k)
      run->members_.push_back(
          Member{names[k], run->container_name(names[k]), m[1].str() + "." + std::to_string(k + 2), "", ""});
    // The observer's container only holds a network namespace for the launcher's participant.
    std::vector<std::string> argv{"run", "--detach"};
    for (auto& a : run->run_options("observer", 0, "none", {})) argv.push_back(a);
    argv.insert(argv.end(), {run->opts_.image, "sleep", "infinity"});
    check(run->podman(argv), "podman run (the observer's container)");
    const CommandResult pid =
        run->podman({"inspect", "--format", "{{.State.Pid}}", run->current_container("observer")});
    check(pid, "podman inspect (the observer's container)");
    if (trim(pid.output).empty() || trim(pid.output) == "0")
      throw std::runtime_error("the observer's container is not running");
    run->observer_netns_ = "/proc/" + trim(pid.output) + "/ns/net";
  } catch (...) {
    (void)run->teardown();
    throw;
  }
  run->setup_s_ = since(t0);
  return run;
}

ContainerRun::~ContainerRun() { (void)teardown(); }

std::vector<std::string> ContainerRun::teardown() {
  if (torn_down_) return {};
  const auto t0 = Clock::now();
  view_.reset();
  const Removed r = remove_run_objects(opts_.containers_conf, prefix_);
  std::vector<std::string> left = r.errors;
  // netavark turned forwarding on for the bridge: put it back, unless another container run of
  // ours is still going (it needs it; it puts the value back when it ends).
  bool others_live = false;
  for (const auto& s : list_container_runs(fs::path(state_file_).parent_path().string()))
    others_live = others_live || (s.prefix != prefix_ && s.owner_alive);
  if (!others_live && !ip_forward_before_.empty() && read_ip_forward() != ip_forward_before_ &&
      !write_ip_forward(ip_forward_before_))
    left.push_back("cannot set net.ipv4.ip_forward back to " + ip_forward_before_);
  if (r.errors.empty()) {
    std::error_code ec;
    fs::remove(state_file_, ec);
    torn_down_ = true;
  }
  teardown_s_ = since(t0);
  return left;
}

std::string ContainerRun::container_name(const std::string& member, std::uint32_t incarnation) const {
  return prefix_ + "-" + member + (incarnation == 0 ? "" : "-i" + std::to_string(incarnation));
}

std::string ContainerRun::current_container(const std::string& member) const {
  const auto it = current_.find(member);
  return it == current_.end() ? container_name(member) : it->second;
}

std::vector<std::string> ContainerRun::run_options(const std::string& member, std::uint32_t incarnation,
                                                   const std::string& log_driver, const std::vector<std::string>& env) {
  const auto it = std::find_if(members_.begin(), members_.end(), [&](const Member& m) { return m.name == member; });
  if (it == members_.end()) throw std::out_of_range("no member '" + member + "' in container run " + prefix_);
  const std::string name = container_name(member, incarnation);
  current_[member] = name;
  std::vector<std::string> o{"--name",       name,
                             "--label",      std::string(kRunLabel) + "=" + prefix_,
                             "--label",      "io.swarm.member=" + member,
                             "--network",    network_,
                             "--ip",         it->address,
                             "--hostname",   member,
                             "--pull",       "never",
                             "--log-driver", log_driver,
                             "--volume",     opts_.run_dir + ":" + opts_.run_dir,
                             "--workdir",    opts_.workdir.empty() ? "/" : opts_.workdir};
  for (const auto& e : env) o.insert(o.end(), {"--env", e});
  return o;
}

std::vector<std::string> ContainerRun::run_argv(const std::string& member, std::uint32_t incarnation,
                                                const std::string& program, const std::vector<std::string>& args,
                                                const std::vector<std::string>& env) {
  // passthrough: the container's stdout and stderr are the podman process's (the run folder's
  // NAME.out / NAME.err, as for a process).
  std::vector<std::string> argv{find_tool("podman"), "run", "--sig-proxy=true"};
  for (auto& a : run_options(member, incarnation, "passthrough", env)) argv.push_back(std::move(a));
  argv.push_back(opts_.image);
  argv.push_back(std::string(kImageBinDir) + "/" + program);
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

std::vector<std::string> ContainerRun::podman_env() const { return {"CONTAINERS_CONF=" + opts_.containers_conf}; }

CommandResult ContainerRun::podman(const std::vector<std::string>& args) const {
  return isolation::podman(opts_.containers_conf, args);
}

std::string ContainerRun::signal(const std::string& member, int sig) {
  const std::string c = current_container(member);
  CommandResult r;
  if (sig == SIGSTOP)
    r = podman({"pause", c});
  else if (sig == SIGCONT) {
    const CommandResult st = podman({"inspect", "--format", "{{.State.Status}}", c});
    if (trim(st.output) != "paused") return {};
    r = podman({"unpause", c});
  } else
    r = podman({"kill", "--signal", std::to_string(sig), c});
  return r.ok() ? std::string() : "podman: " + trim(r.output);
}

void ContainerRun::remove_current(const std::string& member) {
  (void)podman({"rm", "-f", "-t", "0", current_container(member)});
}

Network& ContainerRun::fault_network() {
  if (!view_) view_ = Network::view(prefix_, members_);
  std::vector<std::string> args{"inspect", "--format", "{{.Name}} {{.State.Pid}}"};
  std::map<std::string, std::string> member_of;
  for (const auto& m : members_) {
    args.push_back(current_container(m.name));
    member_of[current_container(m.name)] = m.name;
  }
  running_.clear();
  for (const auto& l : lines(podman(args).output)) {  // (a removed container is an error; the others print)
    std::istringstream s(l);
    std::string name, pid;
    if (s >> name >> pid && member_of.count(name) && pid != "0") {
      view_->set_netns_file(member_of[name], "/proc/" + pid + "/ns/net");
      running_.insert(member_of[name]);
    }
  }
  // A member without a running container (between a restart's kill and its new start) has no
  // namespace: never the host's. (No file there: nft fails and says so.)
  for (const auto& m : members_)
    if (!running_.count(m.name)) view_->set_netns_file(m.name, "/nonexistent/" + current_container(m.name));
  return *view_;
}

// ---- leftovers -----------------------------------------------------------------------------------

std::vector<ContainerRunState> list_container_runs(const std::string& state_dir) {
  std::vector<ContainerRunState> out;
  for (const auto& f : read_state_files(state_dir_or_default(state_dir))) {
    ContainerRunState s;
    s.state_file = f.path;
    s.prefix = f.state["prefix"].get<std::string>();
    s.owner_pid = f.owner_pid;
    s.owner_alive = f.owner_alive;
    s.run_dir = f.state.value("run_dir", std::string());
    s.ip_forward_before = f.state.value("ip_forward_before", std::string());
    out.push_back(std::move(s));
  }
  return out;
}

ContainerCleanResult clean_container_leftovers(const std::string& conf, const std::string& state_dir) {
  ContainerCleanResult r;
  const std::vector<ContainerRunState> runs = list_container_runs(state_dir);
  std::set<std::string> live, dead;
  std::string forward;
  const auto absorb = [&r](const Removed& x) {
    r.removed_containers.insert(r.removed_containers.end(), x.containers.begin(), x.containers.end());
    r.removed_networks.insert(r.removed_networks.end(), x.networks.begin(), x.networks.end());
    r.errors.insert(r.errors.end(), x.errors.begin(), x.errors.end());
  };
  const bool have_podman = !find_tool("podman").empty();
  for (const auto& s : runs) {
    if (s.owner_alive) {
      live.insert(s.prefix);
      r.kept.push_back(s.prefix);
      continue;
    }
    dead.insert(s.prefix);
    const Removed x = have_podman ? remove_run_objects(conf, s.prefix) : Removed{};
    absorb(x);
    if (forward.empty()) forward = s.ip_forward_before;
    if (x.errors.empty()) {
      std::error_code ec;
      fs::remove(s.state_file, ec);
      if (ec)
        r.errors.push_back("cannot remove " + s.state_file + ": " + ec.message());
      else
        r.removed_state_files.push_back(s.state_file);
    }
  }
  if (have_podman) {
    // Containers and networks of ours that no state file names (it was lost, or never written).
    std::set<std::string> orphans;
    const std::string any = std::string("label=") + kRunLabel;
    for (const auto& l : lines(podman(conf, {"ps", "-a", "--filter", any, "--format",
                                             std::string("{{index .Labels \"") + kRunLabel + "\"}}"})
                                   .output))
      orphans.insert(l);
    for (const auto& l : lines(podman(conf, {"network", "ls", "--filter", any, "--format", "{{.Name}}"}).output))
      orphans.insert(l);
    for (const auto& p : orphans)
      if (!live.count(p) && !dead.count(p)) absorb(remove_run_objects(conf, p));
  }
  if (live.empty() && !forward.empty() && read_ip_forward() != forward) {
    if (write_ip_forward(forward))
      r.ip_forward = forward;
    else
      r.errors.push_back("cannot set net.ipv4.ip_forward back to " + forward);
  }
  return r;
}

}  // namespace swarm::isolation
