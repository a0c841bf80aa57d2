#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swarm/dds/config.hpp"
#include "swarm/isolation/compose.hpp"
#include "swarm/isolation/cyclone_config.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/scenario/scenario.hpp"

namespace swarm::cli {

// `swarm compose`: a Docker compose file, one container per process, for users with Docker.
void add_compose(CLI::App& app, int& exit_code) {
  struct Opts {
    int agents = 0;
    std::string scenario = "bowl";
    std::string out = "compose.yaml";
    std::string image = "swarm:latest";
    std::string context;
    std::string project;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "compose",
      "Write a compose file for SCENARIO: one service per agent (agent-0 ..), plus field-service and\n"
      "recorder, on an internal bridge network. Each service gets the Cyclone DDS config of an isolated\n"
      "process (its eth0, discovery by multicast on it, data unicast) in CYCLONEDDS_URI. The scenario is\n"
      "copied beside the file (scenario.yaml) and mounted; logs, reports and run.db go to ./run beside it.\n"
      "podman: deploy/podman/build-image.sh, then deploy/podman/run.sh FILE. Docker: the image is\n"
      "deploy/Dockerfile (Debian 12); docker compose -f FILE up -d, then wait field-service, down -t 30.\n"
      "See docs/DEPLOYMENT.md.");
  cmd->add_option("scenario", o->scenario, "a scenario file or a shipped scenario's name")->capture_default_str();
  cmd->add_option("--agents", o->agents, "number of agents (default: the scenario's)")->check(CLI::Range(1, 250));
  cmd->add_option("-o,--output", o->out, "the compose file to write (its folder gets scenario.yaml too)")
      ->capture_default_str();
  cmd->add_option("--image", o->image, "image name of every service")->capture_default_str();
  cmd->add_option("--project", o->project,
                  "compose project name, the prefix of its containers and network (default: swarm-SCENARIO)");
  cmd->add_option("--context", o->context,
                  "build context, relative to the compose file (default: the swarm source tree this was built from)");
  cmd->add_flag("--json", o->json, "print one JSON object: the files written and the services");
  cmd->callback([o, &exit_code] {
    exit_code = guarded([&] {
      namespace fs = std::filesystem;
      const std::string path = scenario::resolve_scenario(o->scenario, runtime::share_path("scenarios"));
      const scenario::Scenario sc =
          scenario::load_scenario(path, o->agents > 0 ? std::optional<int>(o->agents) : std::nullopt, std::nullopt);
      // A scenario's faults are injected by `swarm run`'s launcher, which a compose run does not
      // have: the run would go without them and `swarm check` would count each as a planned
      // fault without its event.
      if (!sc.faults.empty())
        throw scenario::ScenarioError(
            path, 0, "faults",
            "a compose run has no launcher to inject faults; use swarm run, or a scenario without a faults list");
      const fs::path out = fs::absolute(o->out);
      fs::create_directories(out.parent_path());
      const fs::path scenario_copy = out.parent_path() / "scenario.yaml";
      if (fs::absolute(path) != scenario_copy) {
        std::ofstream f(scenario_copy);
        f << sc.text;
        if (!f) throw std::runtime_error("cannot write " + scenario_copy.string());
      }
      isolation::ComposeOptions co;
      co.agents = sc.agents.count;
      co.image = o->image;
      co.project = o->project.empty() ? "swarm-" + sc.name : o->project;
      for (char& c : co.project)  // compose project names: lower-case letters, digits, '-', '_'
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) c = '-';
      for (char& c : co.project) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      const fs::path src = runtime::share_path("deploy/Dockerfile");
      const fs::path tree = o->context.empty() ? src.parent_path().parent_path() : fs::path(o->context);
      co.build_context = o->context.empty() ? fs::relative(tree, out.parent_path()).string() : o->context;
      if (co.build_context.empty()) co.build_context = ".";
      co.command_line = "swarm compose --agents " + std::to_string(co.agents) + " " + o->scenario;
      // The heartbeat `swarm run` gives a run of this size (the agents, the field service, the recorder).
      co.dds_fragment = dds::timing_fragment(co.agents + 2);
      const std::string yaml =
          isolation::compose_yaml(co, isolation::read_text_file(runtime::share_path("deploy/cyclonedds.xml")));
      {
        std::ofstream f(out);
        f << yaml;
        if (!f) throw std::runtime_error("cannot write " + out.string());
      }
      if (o->json) {
        nlohmann::json services = nlohmann::json::array();
        for (const auto& s : isolation::compose_services(co))
          services.push_back({{"name", s.name}, {"container", co.project + "-" + s.name}, {"command", s.command}});
        std::cout << nlohmann::json{{"compose_file", out.string()},
                                    {"scenario_file", scenario_copy.string()},
                                    {"project", co.project},
                                    {"network", co.project},
                                    {"image", co.image},
                                    {"services", services}}
                         .dump(2)
                  << std::endl;
      } else {
        std::printf("wrote %s (%d agents + field-service + recorder) and %s\n", out.string().c_str(), co.agents,
                    scenario_copy.string().c_str());
        std::printf("  podman: deploy/podman/build-image.sh --tag %s && deploy/podman/run.sh %s\n", co.image.c_str(),
                    out.string().c_str());
        std::printf(
            "  Docker: docker compose -f %s up -d && docker compose -f %s wait field-service; "
            "docker compose -f %s down -t 30\n",
            out.string().c_str(), out.string().c_str(), out.string().c_str());
      }
      return static_cast<int>(runtime::kExitOk);
    });
  });
}

}  // namespace swarm::cli
