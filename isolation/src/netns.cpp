// The namespace network of a run, whole: create and attach (a state file per run), the nft fault
// rules inside its namespaces, the clean-up of a killed launcher's leftovers, and a process's entry
// into a namespace. One file (about 500 lines) because every part works on the same state file and
// the same `ip`/`nft` helpers at its top; docs/DEPLOYMENT.md describes the network.
#include "swarm/isolation/netns.hpp"

#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "owner.hpp"
#include "swarm/isolation/command.hpp"
#include "swarm/isolation/cyclone_config.hpp"

namespace swarm::isolation {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

std::uint64_t process_start_time(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(f, line)) return 0;
  const auto close = line.rfind(')');  // the command name may contain spaces and parentheses
  if (close == std::string::npos) return 0;
  std::istringstream s(line.substr(close + 2));
  std::string field;
  for (int i = 3; i <= 22; ++i) {
    if (!(s >> field)) return 0;
    if (i == 22) return std::stoull(field);
  }
  return 0;
}

namespace {

bool valid_member_name(const std::string& n) {
  if (n.empty() || n.size() > 40) return false;
  return std::all_of(n.begin(), n.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_'; });
}

}  // namespace

std::string random_prefix() {
  std::random_device rd;
  std::mt19937_64 g((static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ static_cast<std::uint64_t>(::getpid()));
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06x", static_cast<unsigned>(g() & 0xffffff));
  return std::string("swarm-") + buf;
}

namespace {

// A leftover name of ours: swarm-<6 hex>-...
const std::regex& our_netns_name() {
  static const std::regex re(R"(^(swarm-[0-9a-f]{6})-[a-z0-9_-]+$)");
  return re;
}

void check(const CommandResult& r, const std::string& what) {
  if (!r.ok()) throw std::runtime_error(what + " failed (exit " + std::to_string(r.code) + "): " + r.output);
}

std::vector<std::string> list_netns() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/run/netns", ec)) out.push_back(e.path().filename().string());
  return out;
}

bool netns_exists(const std::string& name) { return fs::exists(fs::path("/run/netns") / name); }

// Deletes namespaces with one `ip -force -batch` (it goes on past errors); returns those left.
std::vector<std::string> delete_netns(const std::vector<std::string>& names) {
  std::string batch;
  for (const auto& n : names)
    if (netns_exists(n)) batch += "netns delete " + n + "\n";
  if (!batch.empty()) (void)run_command("ip", {"-force", "-batch", "-"}, batch);
  std::vector<std::string> left;
  for (const auto& n : names)
    if (netns_exists(n)) left.push_back(n);
  return left;
}

std::string state_dir_or_default(const std::string& d) { return d.empty() ? default_state_dir() : d; }

}  // namespace

std::string default_state_dir() {
  if (const char* d = std::getenv("SWARM_STATE_DIR"); d && *d) return d;
  return "/run/swarm/netns";
}

std::string unavailable_reason() {
  if (::geteuid() != 0)
    return "network isolation needs root (CAP_SYS_ADMIN and CAP_NET_ADMIN to create namespaces); run as root or "
           "use --isolation none";
  if (find_tool("ip").empty()) return "`ip` is not installed (Debian package iproute2; see deploy/install-deps.sh)";
  if (find_tool("nft").empty()) return "`nft` is not installed (Debian package nftables; see deploy/install-deps.sh)";
  return {};
}

// ---- Network -------------------------------------------------------------------------------------

void write_state_file(const std::string& path, json state) {
  state["owner_pid"] = ::getpid();
  state["owner_start"] = process_start_time(::getpid());
  const fs::path tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    f << state.dump(2) << '\n';
    if (!f) throw std::runtime_error("cannot write the isolation state file " + tmp.string());
  }
  fs::rename(tmp, path);
}

std::vector<StateFile> read_state_files(const std::string& dir) {
  std::vector<StateFile> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".json") continue;
    std::ifstream f(e.path());
    json j = json::parse(f, nullptr, false);
    if (j.is_discarded() || !j.contains("prefix")) continue;
    StateFile s;
    s.path = e.path().string();
    s.owner_pid = j.value("owner_pid", 0);
    const std::uint64_t start = j.value("owner_start", std::uint64_t{0});
    s.owner_alive = s.owner_pid > 0 && start != 0 && process_start_time(s.owner_pid) == start;
    s.state = std::move(j);
    out.push_back(std::move(s));
  }
  return out;
}

void Network::write_state() const {
  json m = json::array();
  for (const auto& x : members_)
    m.push_back({{"name", x.name}, {"netns", x.netns}, {"address", x.address}, {"port", x.port}});
  write_state_file(
      state_file_,
      {{"prefix", prefix_}, {"subnet", subnet_}, {"switch", switch_ns_}, {"run_dir", run_dir_}, {"members", m}});
}

std::unique_ptr<Network> Network::create(const std::vector<std::string>& names, const NetworkOptions& opts) {
  if (const std::string why = unavailable_reason(); !why.empty()) throw std::runtime_error(why);
  if (names.empty() || names.size() > 250)
    throw std::invalid_argument("Network: 1..250 members, got " + std::to_string(names.size()));
  if (opts.subnet < 1 || opts.subnet > 254) throw std::invalid_argument("Network: subnet must be 1..254");
  std::set<std::string> seen;
  for (const auto& n : names) {
    if (!valid_member_name(n)) throw std::invalid_argument("Network: bad member name '" + n + "' (a-z, 0-9, '-', '_')");
    if (!seen.insert(n).second) throw std::invalid_argument("Network: member '" + n + "' twice");
    if (n == "switch") throw std::invalid_argument("Network: 'switch' is the bridge's namespace");
  }
  const auto t0 = Clock::now();
  std::unique_ptr<Network> net(new Network());
  net->prefix_ = opts.prefix.empty() ? random_prefix() : opts.prefix;
  net->subnet_ = opts.subnet;
  net->switch_ns_ = net->prefix_ + "-switch";
  net->run_dir_ = opts.run_dir;
  for (std::size_t k = 0; k < names.size(); ++k)
    net->members_.push_back(Member{names[k], net->prefix_ + "-" + names[k],
                                   "10.77." + std::to_string(opts.subnet) + "." + std::to_string(k + 1),
                                   "v" + std::to_string(k)});
  const std::string dir = state_dir_or_default(opts.state_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the isolation state folder " + dir + ": " + ec.message());
  net->state_file_ = (fs::path(dir) / (net->prefix_ + ".json")).string();
  if (fs::exists(net->state_file_)) throw std::runtime_error("isolation prefix " + net->prefix_ + " is in use");
  net->write_state();  // before the first namespace: a crash from here on leaves a findable trail
  net->owning_ = true;
  try {
    std::string batch = "netns add " + net->switch_ns_ + "\n";
    for (const auto& m : net->members_) batch += "netns add " + m.netns + "\n";
    check(run_command("ip", {"-batch", "-"}, batch), "ip netns add");
    // The switch: a bridge and one veth pair per member, created here with the far end moved
    // straight into the member's namespace (nothing passes through the host's namespace).
    batch = "link set lo up\nlink add name br0 type bridge\nlink set br0 addrgenmode none\nlink set br0 up\n";
    for (const auto& m : net->members_)
      batch += "link add " + m.port + " type veth peer name eth0 netns " + m.netns + "\nlink set " + m.port +
               " addrgenmode none\nlink set " + m.port + " master br0\nlink set " + m.port + " up\n";
    check(run_command("ip", {"-n", net->switch_ns_, "-batch", "-"}, batch), "ip -n " + net->switch_ns_ + " (bridge)");
    for (const auto& m : net->members_) {
      const std::string b =
          "link set lo up\nlink set eth0 addrgenmode none\naddr add " + m.address + "/24 dev eth0\nlink set eth0 up\n";
      check(run_command("ip", {"-n", m.netns, "-batch", "-"}, b), "ip -n " + m.netns);
    }
  } catch (...) {
    (void)net->teardown();
    throw;
  }
  net->setup_s_ = since(t0);
  return net;
}

std::unique_ptr<Network> Network::attach(const std::string& state_file) {
  std::ifstream f(state_file);
  if (!f) throw std::runtime_error("no isolation state file " + state_file);
  const json j = json::parse(f, nullptr, false);
  if (j.is_discarded() || !j.contains("prefix")) throw std::runtime_error("not an isolation state file: " + state_file);
  std::unique_ptr<Network> net(new Network());
  net->prefix_ = j["prefix"].get<std::string>();
  net->subnet_ = j.value("subnet", 77);
  net->switch_ns_ = j.value("switch", net->prefix_ + "-switch");
  net->run_dir_ = j.value("run_dir", std::string());
  net->state_file_ = state_file;
  for (const auto& m : j["members"])
    net->members_.push_back(Member{m["name"].get<std::string>(), m["netns"].get<std::string>(),
                                   m["address"].get<std::string>(), m.value("port", std::string())});
  net->owning_ = false;
  return net;
}

std::unique_ptr<Network> Network::view(std::string prefix, std::vector<Member> members) {
  std::unique_ptr<Network> net(new Network());
  net->prefix_ = std::move(prefix);
  net->members_ = std::move(members);
  net->owning_ = false;
  net->torn_down_ = true;  // nothing of it is ours to remove
  return net;
}

void Network::set_netns_file(const std::string& name, const std::string& path) {
  for (auto& m : members_)
    if (m.name == name) {
      m.netns_file = path;
      return;
    }
  throw std::out_of_range("no member '" + name + "' in isolated network " + prefix_);
}

Network::~Network() {
  if (owning_) (void)teardown();
}

std::vector<std::string> Network::teardown() {
  if (torn_down_) return {};
  const auto t0 = Clock::now();
  std::vector<std::string> names{switch_ns_};
  for (const auto& m : members_) names.push_back(m.netns);
  std::vector<std::string> left = delete_netns(names);
  if (!left.empty()) left = delete_netns(left);  // once more, e.g. after an EBUSY
  if (left.empty()) {
    std::error_code ec;
    fs::remove(state_file_, ec);
    torn_down_ = true;
  }
  teardown_s_ = since(t0);
  return left;
}

const Member& Network::member(const std::string& name) const {
  for (const auto& m : members_)
    if (m.name == name) return m;
  throw std::out_of_range("no member '" + name + "' in isolated network " + prefix_);
}

std::vector<std::string> Network::addresses() const {
  std::vector<std::string> a;
  for (const auto& m : members_) a.push_back(m.address);
  return a;
}

// ---- faults --------------------------------------------------------------------------------------

void Network::ensure_table(const std::string& name) {
  const std::string ns = netns_path(name);
  if (run_command("nft", {"list", "table", "inet", "swarm"}, {}, ns).ok()) return;
  const std::string table =
      "table inet swarm {\n"
      "  set blocked { type ipv4_addr; }\n"
      "  chain input { type filter hook input priority 0; policy accept; ip saddr @blocked counter drop; }\n"
      "  chain output { type filter hook output priority 0; policy accept; ip daddr @blocked counter drop; }\n"
      "}\n";
  check(run_command("nft", {"-f", "-"}, table, ns), "nft (table inet swarm in " + member(name).netns + ")");
}

void Network::partition(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  const auto block = [&](const std::vector<std::string>& from, const std::vector<std::string>& to) {
    if (to.empty()) return;
    std::string set = "{ ";
    for (std::size_t i = 0; i < to.size(); ++i) set += (i ? ", " : "") + member(to[i]).address;
    set += " }";
    for (const auto& n : from) {
      ensure_table(n);
      check(run_command("nft", {"add", "element", "inet", "swarm", "blocked", set}, {}, netns_path(n)),
            "nft add element (partition in " + member(n).netns + ")");
    }
  };
  for (const auto& n : a)
    if (std::find(b.begin(), b.end(), n) != b.end())
      throw std::invalid_argument("partition: '" + n + "' on both sides");
  block(a, b);
  block(b, a);
}

void Network::heal() {
  for (const auto& m : members_) {
    const std::string ns = netns_path(m.name);
    if (!run_command("nft", {"list", "table", "inet", "swarm"}, {}, ns).ok()) continue;
    check(run_command("nft", {"flush", "set", "inet", "swarm", "blocked"}, {}, ns),
          "nft flush set (heal in " + m.netns + ")");
  }
}

int Network::drop(const std::string& name, double fraction, const std::vector<std::string>& towards) {
  if (!(fraction >= 0.0 && fraction <= 1.0)) throw std::invalid_argument("drop: fraction must be in [0, 1]");
  const int permille = static_cast<int>(std::lround(fraction * 1000.0));
  ensure_table(name);
  std::vector<std::string> args{"--echo", "--handle", "add", "rule", "inet", "swarm", "output"};
  if (!towards.empty()) {
    std::string set = "{ ";
    for (std::size_t i = 0; i < towards.size(); ++i) set += (i ? ", " : "") + member(towards[i]).address;
    set += " }";
    for (const char* w : {"ip", "daddr"}) args.push_back(w);
    args.push_back(set);
  }
  if (permille < 1000) {  // (numgen's values are 0..999: "< 1000" is out of nft's range; all is no test)
    for (const char* w : {"numgen", "random", "mod", "1000", "<"}) args.push_back(w);
    args.push_back(std::to_string(permille));
  }
  for (const char* w : {"counter", "drop"}) args.push_back(w);
  const CommandResult r = run_command("nft", args, {}, netns_path(name));
  check(r, "nft add rule (drop in " + member(name).netns + ")");
  std::smatch m;
  if (!std::regex_search(r.output, m, std::regex(R"(# handle (\d+))")))
    throw std::runtime_error("nft did not report the drop rule's handle: " + r.output);
  return std::stoi(m[1].str());
}

void Network::remove_drop(const std::string& name, int handle) {
  check(run_command("nft", {"delete", "rule", "inet", "swarm", "output", "handle", std::to_string(handle)}, {},
                    netns_path(name)),
        "nft delete rule (in " + member(name).netns + ")");
}

std::uint64_t Network::dropped_packets(const std::string& name) const {
  const CommandResult r = run_command("nft", {"list", "table", "inet", "swarm"}, {}, netns_path(name));
  if (!r.ok()) return 0;
  std::uint64_t n = 0;
  const std::regex re(R"(counter packets (\d+))");
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), re); it != std::sregex_iterator(); ++it)
    n += std::stoull((*it)[1].str());
  return n;
}

std::string Network::ruleset(const std::string& name) const {
  return run_command("nft", {"list", "ruleset"}, {}, netns_path(name)).output;
}

// ---- leftovers -----------------------------------------------------------------------------------

std::vector<RunNetworkState> list_runs(const std::string& state_dir) {
  std::vector<RunNetworkState> out;
  for (const auto& f : read_state_files(state_dir_or_default(state_dir))) {
    const json& j = f.state;
    RunNetworkState s;
    s.state_file = f.path;
    s.prefix = j["prefix"].get<std::string>();
    s.owner_pid = f.owner_pid;
    s.owner_alive = f.owner_alive;
    s.run_dir = j.value("run_dir", std::string());
    s.namespaces.push_back(j.value("switch", s.prefix + "-switch"));
    for (const auto& m : j.value("members", json::array())) s.namespaces.push_back(m["netns"].get<std::string>());
    out.push_back(std::move(s));
  }
  return out;
}

CleanResult clean_leftovers(const std::string& state_dir) {
  CleanResult r;
  std::set<std::string> known_prefixes;
  for (const auto& s : list_runs(state_dir)) {
    known_prefixes.insert(s.prefix);
    if (s.owner_alive) {
      r.kept.push_back(s.prefix);
      continue;
    }
    std::vector<std::string> present;
    for (const auto& n : s.namespaces)
      if (netns_exists(n)) present.push_back(n);
    const std::vector<std::string> left = delete_netns(present);
    for (const auto& n : present)
      if (std::find(left.begin(), left.end(), n) == left.end()) r.removed_namespaces.push_back(n);
    for (const auto& n : left) r.errors.push_back("cannot delete network namespace " + n);
    if (left.empty()) {
      std::error_code ec;
      fs::remove(s.state_file, ec);
      if (ec)
        r.errors.push_back("cannot remove " + s.state_file + ": " + ec.message());
      else
        r.removed_state_files.push_back(s.state_file);
    }
  }
  // Namespaces of ours that no state file names.
  std::vector<std::string> orphans;
  for (const auto& n : list_netns()) {
    std::smatch m;
    if (std::regex_match(n, m, our_netns_name()) && !known_prefixes.count(m[1].str())) orphans.push_back(n);
  }
  const std::vector<std::string> left = delete_netns(orphans);
  for (const auto& n : orphans)
    if (std::find(left.begin(), left.end(), n) == left.end()) r.removed_namespaces.push_back(n);
  for (const auto& n : left) r.errors.push_back("cannot delete network namespace " + n);
  return r;
}

// ---- NetnsGuard ----------------------------------------------------------------------------------

NetnsGuard::NetnsGuard(const std::string& netns_path) {
  previous_ = ::open("/proc/thread-self/ns/net", O_RDONLY | O_CLOEXEC);
  if (previous_ < 0)
    throw std::runtime_error(std::string("cannot open this thread's network namespace: ") + std::strerror(errno));
  const int fd = ::open(netns_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::setns(fd, CLONE_NEWNET) != 0) {
    const std::string err = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    ::close(previous_);
    throw std::runtime_error("cannot enter network namespace " + netns_path + ": " + err);
  }
  ::close(fd);
}

NetnsGuard::~NetnsGuard() {
  if (previous_ >= 0) {
    (void)::setns(previous_, CLONE_NEWNET);
    ::close(previous_);
  }
}

// ---- the launcher's network ----------------------------------------------------------------------

std::vector<std::string> run_members(int agents) {
  std::vector<std::string> m{"observer", "recorder", "field_service"};
  for (int i = 0; i < agents; ++i) m.push_back("agent-" + std::to_string(i));
  return m;
}

std::string RunNetwork::uri_of(const std::string& member) const {
  for (const auto& [name, uri] : config_uri)
    if (name == member) return uri;
  throw std::out_of_range("no Cyclone config for '" + member + "'");
}

std::vector<std::pair<std::string, std::string>> write_member_configs(const std::string& run_dir,
                                                                      const std::vector<Member>& members,
                                                                      const std::string& base_xml) {
  const fs::path dir = fs::absolute(fs::path(run_dir) / "dds");
  fs::create_directories(dir);
  CycloneSettings cs;
  for (const auto& m : members)
    cs.peers.push_back(m.address);  // its own included (harmless, and covers a second participant)
  std::vector<std::pair<std::string, std::string>> uris;
  for (const auto& m : members) {
    const fs::path file = dir / (m.name + ".xml");
    std::ofstream f(file);
    f << cyclone_config(base_xml, cs);
    if (!f) throw std::runtime_error("cannot write " + file.string());
    uris.emplace_back(m.name, "file://" + file.string());
  }
  return uris;
}

RunNetwork create_run_network(const std::string& run_dir, int agents, int subnet, const std::string& base_config) {
  if (agents < 1 || agents > 247) throw std::invalid_argument("--isolation netns: 1..247 agents");
  const std::string base = read_text_file(base_config);
  (void)clean_leftovers();
  RunNetwork rn;
  NetworkOptions o;
  o.subnet = subnet;
  o.run_dir = fs::absolute(run_dir).string();
  rn.net = Network::create(run_members(agents), o);
  rn.config_uri = write_member_configs(run_dir, rn.net->members(), base);
  {
    json j = {{"mode", "netns"},
              {"prefix", rn.net->prefix()},
              {"switch", rn.net->switch_netns()},
              {"subnet", "10.77." + std::to_string(subnet) + ".0/24"},
              {"state_file", rn.net->state_file()},
              {"setup_s", rn.net->setup_seconds()}};
    json m = json::array();
    for (const auto& x : rn.net->members()) m.push_back({{"name", x.name}, {"netns", x.netns}, {"address", x.address}});
    j["members"] = m;
    std::ofstream f(fs::path(run_dir) / "isolation.json");
    f << j.dump(2) << '\n';
  }
  return rn;
}

}  // namespace swarm::isolation
