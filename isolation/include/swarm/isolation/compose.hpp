#pragma once
// `swarm compose`: a Docker compose file for users with Docker, one service per agent plus the
// field service and the recorder, each with the Cyclone config of an isolated process (its own
// interface, unicast peers = every other service by name, no multicast), inline in
// CYCLONEDDS_URI.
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
  std::string command_line;                      // recorded in the file's header
};

struct ComposeService {
  std::string name;                 // "agent-0", "field-service", "recorder"
  std::vector<std::string> command; // argv inside the container
  std::vector<std::string> peers;   // its Cyclone peers (the other services)
};

// The services of a compose file with `agents` agents (recorder first, then the field service).
std::vector<ComposeService> compose_services(const ComposeOptions& o);

// The compose file's text (YAML). `base_xml` is deploy/cyclonedds.xml.
std::string compose_yaml(const ComposeOptions& o, const std::string& base_xml);

}  // namespace swarm::isolation
