#pragma once
// `swarm run --isolation container`: one podman container per process of a run, on an internal
// podman network made for the run (no gateway, no DNS, nothing routed off it), every member at a
// fixed address of its subnet with the Cyclone config of an isolated process (its eth0, every
// other member as a unicast peer: write_member_configs, as for --isolation netns). The launcher's
// DDS observer joins the namespace of a container of its own ("observer", which only sleeps), as
// it joins a namespace of its own with netns. Every podman command gets the shipped
// deploy/podman/containers.conf in CONTAINERS_CONF; the machine's /etc/containers is not edited.
//
// Everything carries the label io.swarm.run=<prefix>; a state file (STATE_DIR/<prefix>.json, written
// before the network is made) names the owner process and net.ipv4.ip_forward as it was (netavark
// sets it to 1 when a container joins a bridge, and never back), so that `swarm clean` removes what
// a killed launcher left and puts ip_forward back.
#include <sys/types.h>

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "swarm/isolation/command.hpp"
#include "swarm/isolation/netns.hpp"

namespace swarm::isolation {

// The label every container and network of a run carries (value: the run's prefix).
inline constexpr const char* kRunLabel = "io.swarm.run";
// The label build-image.sh gives the image: programs_fingerprint() of the programs it holds.
inline constexpr const char* kProgramsLabel = "io.swarm.programs";
// Where the programs are in the image (deploy/podman/Containerfile).
inline constexpr const char* kImageBinDir = "/opt/swarm/bin";
inline constexpr const char* kDefaultImage = "localhost/swarm:latest";

// $SWARM_STATE_DIR/containers, else /run/swarm/containers.
std::string default_container_state_dir();

// Why --isolation container cannot work here, or "" when it can: root, podman and runc installed,
// `containers_conf` readable, `image` present (else which command builds it).
std::string container_unavailable_reason(const std::string& image, const std::string& containers_conf);

// "swarm-agent:SIZE:MTIME,..." of the programs a run starts (swarm-agent, swarm-field-service,
// swarm-recorder) in `bin_dir`: the image's io.swarm.programs label when it was built from them.
std::string programs_fingerprint(const std::string& bin_dir);

// Runs podman with CONTAINERS_CONF=`containers_conf`.
CommandResult podman(const std::string& containers_conf, const std::vector<std::string>& args);

struct ContainerOptions {
  std::string image = kDefaultImage;
  std::string containers_conf;  // deploy/podman/containers.conf
  std::string run_dir;          // bind-mounted at its own absolute path
  std::string workdir;          // the container's working folder (it must exist there: the run folder)
  std::string state_dir;        // empty: default_container_state_dir()
};

class ContainerRun {
 public:
  // Makes the network (members: run_members(), "observer" first) and starts the observer's
  // container. Throws std::runtime_error (after removing what it made) when podman fails.
  static std::unique_ptr<ContainerRun> create(const std::vector<std::string>& members, const ContainerOptions& o);
  ~ContainerRun();  // tears down
  ContainerRun(const ContainerRun&) = delete;
  ContainerRun& operator=(const ContainerRun&) = delete;

  // Removes every container and the network of the run (by its label), puts ip_forward back and
  // removes the state file. Idempotent. Returns what could not be removed (empty: all).
  std::vector<std::string> teardown();

  const std::string& prefix() const { return prefix_; }
  const std::string& network() const { return network_; }  // also the prefix
  const std::string& subnet() const { return subnet_; }
  const std::vector<Member>& members() const { return members_; }  // address: the container's
  const std::string& state_file() const { return state_file_; }
  const std::string& ip_forward_before() const { return ip_forward_before_; }
  double setup_seconds() const { return setup_s_; }
  double teardown_seconds() const { return teardown_s_; }

  // The container of `member`'s incarnation: <prefix>-<member>, then <prefix>-<member>-i<N>.
  std::string container_name(const std::string& member, std::uint32_t incarnation = 0) const;
  // The current container of `member` (the last one run_argv named).
  std::string current_container(const std::string& member) const;
  // argv of a foreground `podman run` of `program` (a program's name in the image, e.g.
  // swarm-agent) with `args` as `member`'s incarnation: the podman process lives as long as the
  // container, ends with the container's exit code (137 when killed), and passes SIGTERM on to it
  // (its PID 1). `env`: NAME=VALUE inside the container.
  std::vector<std::string> run_argv(const std::string& member, std::uint32_t incarnation, const std::string& program,
                                    const std::vector<std::string>& args, const std::vector<std::string>& env);
  // The environment of a podman process (CONTAINERS_CONF).
  std::vector<std::string> podman_env() const;
  CommandResult podman(const std::vector<std::string>& args) const;

  // The observer's container's network namespace (/proc/PID/ns/net), for NetnsGuard.
  std::string observer_netns() const { return observer_netns_; }

  // Faults on `member`'s current container: SIGKILL -> podman kill, SIGSTOP -> podman pause,
  // SIGCONT -> podman unpause. Returns "" or podman's error.
  std::string signal(const std::string& member, int sig);
  // Removes `member`'s current container (before it starts again: its address is free then).
  void remove_current(const std::string& member);
  // The members as a Network for nft partitions and drops inside the containers' namespaces, the
  // namespaces looked up now (a restarted container has a new one).
  Network& fault_network();
  // Whether `member`'s container was running at the last fault_network().
  bool in_fault_network(const std::string& member) const { return running_.count(member) > 0; }

 private:
  ContainerRun() = default;
  void write_state() const;
  // `podman run`'s options for `member`'s incarnation (name, labels, network, address, mount).
  std::vector<std::string> run_options(const std::string& member, std::uint32_t incarnation,
                                       const std::string& log_driver, const std::vector<std::string>& env);
  std::string prefix_, network_, subnet_;
  std::vector<Member> members_;
  std::map<std::string, std::string> current_;  // member -> its current container
  ContainerOptions opts_;
  std::string state_file_;
  std::string ip_forward_before_;
  std::string observer_netns_;
  std::unique_ptr<Network> view_;
  std::set<std::string> running_;  // members whose container runs (fault_network)
  bool torn_down_ = false;
  double setup_s_ = 0, teardown_s_ = 0;
};

// The container runs found in the state folder, live or left over.
struct ContainerRunState {
  std::string state_file;
  std::string prefix;
  pid_t owner_pid = 0;
  bool owner_alive = false;
  std::string run_dir;
  std::string ip_forward_before;
};
std::vector<ContainerRunState> list_container_runs(const std::string& state_dir = {});

struct ContainerCleanResult {
  std::vector<std::string> removed_containers, removed_networks, removed_state_files;
  std::vector<std::string> kept;  // live runs' prefixes
  std::vector<std::string> errors;
  std::string ip_forward;  // the value put back, or ""
};
// Removes the containers and networks labelled io.swarm.run=<prefix> of runs whose launcher is
// gone (or that no state file names), puts ip_forward back to the value a dead run's state file
// recorded (when no live container run remains), and removes the state files. Live runs are kept.
// Without podman installed: nothing to do.
ContainerCleanResult clean_container_leftovers(const std::string& containers_conf, const std::string& state_dir = {});

}  // namespace swarm::isolation
