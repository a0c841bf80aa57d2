#pragma once
// Container-per-process without containers: one network namespace per process of a run, each
// with a veth pair into a bridge that lives in a "switch" namespace of its own. Nothing is added
// to the host's (root) namespace: no interface, no address, no nft rule. Every name carries a
// per-run prefix (swarm-<6 hex>), and a state file (STATE_DIR/<prefix>.json, written before
// anything is created) names the owner process, so that the leftovers of a launcher that was
// killed are found and removed (`swarm clean`, or the next `swarm run`).
//
//   switch namespace  <prefix>-switch:  bridge br0, ports v0 .. v(M-1)
//   member namespace  <prefix>-<name>:  lo (up), eth0 = 10.77.<subnet>.<k+1>/24 (k: member index)
//
// Faults inside namespaces (nft; this kernel has no netem): a table `inet swarm` per member with a
// set of blocked addresses (partitions) and random-drop rules (a fraction of outgoing packets).
#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swarm::isolation {

struct Member {
  std::string name;     // the process's name in the run: "agent-3", "field_service", ...
  std::string netns;    // its namespace: <prefix>-<name>
  std::string address;  // its address on the run's subnet
  std::string port;     // its veth end in the switch namespace ("v3")
  // Where its namespace is, when not /run/netns/<netns>: /proc/PID/ns/net of a container
  // (Network::view; a restarted container has a new one).
  std::string netns_file;
};

struct NetworkOptions {
  std::string prefix;     // empty: "swarm-" + 6 random hex digits
  int subnet = 77;        // the third octet of 10.77.<subnet>.0/24 (1..254)
  std::string state_dir;  // empty: default_state_dir()
  std::string run_dir;    // recorded in the state file (for `swarm clean --json`)
};

// $SWARM_STATE_DIR, else /run/swarm/netns (a tmpfs: it goes when namespaces go, at reboot).
std::string default_state_dir();

// Why isolation cannot work here, or "" when it can (root, ip and nft installed).
std::string unavailable_reason();

class Network {
 public:
  // Creates the switch namespace, the bridge and one namespace per member (names: lower-case
  // letters, digits, '-' and '_'; at most 250). Throws std::runtime_error (after removing what
  // it had made) if a command fails.
  static std::unique_ptr<Network> create(const std::vector<std::string>& members, const NetworkOptions& opts = {});
  // Opens the network of a running launcher from its state file, without owning it (no
  // teardown at destruction): for `swarm fault` on a live run.
  static std::unique_ptr<Network> attach(const std::string& state_file);
  // The members of a network made by someone else (podman's, for --isolation container), for
  // the nft faults only: no state file, no teardown. Each member's `netns_file` names its
  // namespace.
  static std::unique_ptr<Network> view(std::string prefix, std::vector<Member> members);
  void set_netns_file(const std::string& name, const std::string& path);
  ~Network();  // an owning Network tears itself down
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  // Deletes every namespace of the run (their veths, the bridge and every nft rule go with
  // them) and then the state file. Idempotent. Returns what could not be removed (empty: all).
  std::vector<std::string> teardown();

  const std::string& prefix() const { return prefix_; }
  int subnet() const { return subnet_; }
  const std::string& switch_netns() const { return switch_ns_; }
  const std::vector<Member>& members() const { return members_; }
  const Member& member(const std::string& name) const;  // throws std::out_of_range
  std::string netns_path(const std::string& name) const {
    const Member& m = member(name);
    return m.netns_file.empty() ? "/run/netns/" + m.netns : m.netns_file;
  }
  std::vector<std::string> addresses() const;
  const std::string& state_file() const { return state_file_; }
  double setup_seconds() const { return setup_s_; }
  double teardown_seconds() const { return teardown_s_; }

  // ---- faults (nft inside the members' namespaces) ----
  // Blocks every packet between each member of `a` and each member of `b`, both directions.
  void partition(const std::vector<std::string>& a, const std::vector<std::string>& b);
  // Removes every partition (drop rules stay).
  void heal();
  // Drops `fraction` (0..1, in steps of 0.001) of `name`'s outgoing packets, to `towards` (member
  // names) or to everyone. Returns the rule's handle, for remove_drop.
  int drop(const std::string& name, double fraction, const std::vector<std::string>& towards = {});
  void remove_drop(const std::string& name, int handle);
  // Packets dropped so far by every rule in `name`'s namespace (nft counters).
  std::uint64_t dropped_packets(const std::string& name) const;
  // `nft list ruleset` inside `name`'s namespace (for tests and `swarm clean --verbose`).
  std::string ruleset(const std::string& name) const;

 private:
  Network() = default;
  void ensure_table(const std::string& name);
  void write_state() const;
  std::string prefix_;
  int subnet_ = 77;
  std::string switch_ns_;
  std::vector<Member> members_;
  std::string state_file_;
  std::string run_dir_;
  bool owning_ = false;
  bool torn_down_ = false;
  double setup_s_ = 0, teardown_s_ = 0;
};

// The network state of another (possibly dead) launcher, from its state file.
struct RunNetworkState {
  std::string state_file;
  std::string prefix;
  pid_t owner_pid = 0;
  bool owner_alive = false;  // the owner (same pid and same start time) is still running
  std::string run_dir;
  std::vector<std::string> namespaces;  // switch first
};

std::vector<RunNetworkState> list_runs(const std::string& state_dir = {});

struct CleanResult {
  std::vector<std::string> removed_namespaces;
  std::vector<std::string> removed_state_files;
  std::vector<std::string> kept;    // live runs' prefixes (not touched)
  std::vector<std::string> errors;  // what could not be removed
};

// Removes the namespaces and state files of runs whose owner is gone, and namespaces named
// swarm-<6 hex>-* that no state file mentions (a run's state is written before its first
// namespace, so such a namespace is a leftover whose state file was lost). Live runs are kept.
CleanResult clean_leftovers(const std::string& state_dir = {});

// Enters a network namespace on the calling thread and returns to the previous one at the end of
// the scope. Sockets (and threads) created meanwhile stay in the entered namespace: this is how
// the launcher's DDS observer joins its namespace while the launcher itself stays in the host's.
class NetnsGuard {
 public:
  explicit NetnsGuard(const std::string& netns_path);  // throws std::runtime_error
  ~NetnsGuard();
  NetnsGuard(const NetnsGuard&) = delete;
  NetnsGuard& operator=(const NetnsGuard&) = delete;

 private:
  int previous_ = -1;
};

// ---- the launcher's network ----------------------------------------------------------------------
// The members of a `swarm run` with N agents: "observer" (the launcher's DDS observer), "recorder",
// "field_service", "agent-0" .. "agent-(N-1)".
std::vector<std::string> run_members(int agents);

struct RunNetwork {
  std::unique_ptr<Network> net;
  std::vector<std::pair<std::string, std::string>> config_uri;  // member -> file://RUN_DIR/dds/<member>.xml
  std::string uri_of(const std::string& member) const;
};

// Writes each member's Cyclone config into RUN_DIR/dds/<member>.xml: `base_xml` (deploy/cyclonedds.xml)
// bound to eth0 with every member's address as a unicast peer. Returns member -> file:// URI.
std::vector<std::pair<std::string, std::string>> write_member_configs(const std::string& run_dir,
                                                                      const std::vector<Member>& members,
                                                                      const std::string& base_xml);

// Creates the network of a run (clean_leftovers() first) and writes each member's Cyclone
// config (peers: every member's address) into RUN_DIR/dds/. `base_config` is deploy/cyclonedds.xml.
RunNetwork create_run_network(const std::string& run_dir, int agents, int subnet, const std::string& base_config);

}  // namespace swarm::isolation
