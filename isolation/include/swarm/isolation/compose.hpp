#pragma once
// `swarm compose`: a compose file (podman-compose, Docker Compose), one service per agent plus
// the field service and the recorder on one internal network, each with the Cyclone config of an
// isolated process inline in CYCLONEDDS_URI: its own interface, discovery by multicast on it (the
// other containers' names resolve only once they run, so a start-up list of unicast peers by
// name would miss those started later), data unicast, nothing routed off the network.
#include <string>
#include <vector>

namespace swarm::isolation {

struct ComposeOptions {
  int agents = 3;
  // Bind-mounted into every service; relative to the compose file ("./" is added to a bare name,
  // which compose would read as a named volume).
  std::string scenario_file = "./scenario.yaml";
  std::string image = "swarm:latest";
  std::string dockerfile = "deploy/Dockerfile";  // for `build:`
  std::string build_context = ".";               // relative to the compose file
  std::string runs_dir = "./run";                // host folder for the run's logs, reports, run.db
  std::string project = "swarm";
  std::string interface = "eth0";
  std::string log_level = "info";
  std::string command_line;  // recorded in the file's header
  // Appended to every service's config in CYCLONEDDS_URI (",<Internal>..."): the run's heartbeat
  // (dds::timing_fragment), as `swarm run` gives its processes. Empty: the shipped file's.
  std::string dds_fragment;
  double start_timeout_s = 120;  // the field service's wait for every agent (containers start one by one)
  double recorder_wait_s = 60;   // and for the recorder to hold a pose of each (--wait-for-recorder)
};

struct ComposeService {
  std::string name;                  // "agent-0", "field-service", "recorder"
  std::vector<std::string> command;  // argv inside the container
};

// The services of a compose file with `agents` agents, in start order: the recorder, the field
// service, then the agents.
std::vector<ComposeService> compose_services(const ComposeOptions& o);

// The compose file's text (YAML). `base_xml` is deploy/cyclonedds.xml.
std::string compose_yaml(const ComposeOptions& o, const std::string& base_xml);

}  // namespace swarm::isolation
