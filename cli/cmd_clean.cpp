#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "swarm/isolation/container.hpp"
#include "swarm/isolation/netns.hpp"
#include "swarm/runtime/process.hpp"

namespace swarm::cli {

// `swarm clean`: removes what a launcher that died (SIGKILL, a crash, a power cut of its terminal)
// left of an isolated run: its network namespaces (with their veths, bridge and nft rules), or its
// containers and podman network (and net.ipv4.ip_forward as it was), and its state file. Runs
// whose launcher is still alive are listed and left alone.
void add_clean(CLI::App& app, int& exit_code) {
  struct Opts {
    bool json = false;
    bool dry_run = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "clean",
      "Remove the leftovers of `swarm run --isolation netns` runs whose launcher died: their network\n"
      "namespaces (the veth pairs, the bridge and every nft rule live inside them and go with them) and\n"
      "their state files (" +
          isolation::default_state_dir() +
          "/<prefix>.json); and of `--isolation container`\n"
          "runs: their containers and podman network (label " +
          isolation::kRunLabel +
          "=<prefix>), net.ipv4.ip_forward as it\n"
          "was before the run, and their state files (" +
          isolation::default_container_state_dir() +
          "/<prefix>.json).\n"
          "Runs whose launcher is alive are left alone. A later `swarm run` does the same before it starts\n"
          "(a container run: for containers). Needs root.\n"
          "Exit code: 0 nothing left, 1 something could not be removed, 2 not root.");
  cmd->add_flag(
      "--json", o->json,
      "print one JSON object: removed namespaces, containers, networks and state files, live runs kept, errors");
  cmd->add_flag("--dry-run", o->dry_run, "only list the isolated runs found (live or leftover)");
  cmd->callback([o, &exit_code] {
    exit_code = guarded([&] {
      if (o->dry_run) {
        nlohmann::json runs = nlohmann::json::array();
        for (const auto& r : isolation::list_runs())
          runs.push_back({{"prefix", r.prefix},
                          {"owner_pid", r.owner_pid},
                          {"owner_alive", r.owner_alive},
                          {"run_dir", r.run_dir},
                          {"namespaces", r.namespaces},
                          {"state_file", r.state_file}});
        for (const auto& r : isolation::list_container_runs())
          runs.push_back({{"prefix", r.prefix},
                          {"mode", "container"},
                          {"owner_pid", r.owner_pid},
                          {"owner_alive", r.owner_alive},
                          {"run_dir", r.run_dir},
                          {"namespaces", nlohmann::json::array()},
                          {"state_file", r.state_file}});
        if (o->json) {
          std::cout << nlohmann::json{{"runs", runs}}.dump(2) << std::endl;
        } else if (runs.empty()) {
          std::printf("no isolated runs\n");
        } else {
          for (const auto& r : runs)
            std::printf(
                "%s  launcher pid %d %s  %s  %s\n", r["prefix"].get<std::string>().c_str(), r["owner_pid"].get<int>(),
                r["owner_alive"].get<bool>() ? "running" : "gone (leftover)",
                r.contains("mode") ? "containers" : (std::to_string(r["namespaces"].size()) + " namespaces").c_str(),
                r["run_dir"].get<std::string>().c_str());
        }
        return static_cast<int>(runtime::kExitOk);
      }
      if (::geteuid() != 0) {
        std::fprintf(stderr, "error: swarm clean needs root (it deletes network namespaces)\n");
        return static_cast<int>(runtime::kExitUsage);
      }
      isolation::CleanResult r = isolation::clean_leftovers();
      const isolation::ContainerCleanResult c =
          isolation::clean_container_leftovers(runtime::share_path("deploy/podman/containers.conf"));
      r.removed_state_files.insert(r.removed_state_files.end(), c.removed_state_files.begin(),
                                   c.removed_state_files.end());
      r.kept.insert(r.kept.end(), c.kept.begin(), c.kept.end());
      r.errors.insert(r.errors.end(), c.errors.begin(), c.errors.end());
      if (o->json) {
        std::cout << nlohmann::json{{"removed_namespaces", r.removed_namespaces},
                                    {"removed_containers", c.removed_containers},
                                    {"removed_networks", c.removed_networks},
                                    {"removed_state_files", r.removed_state_files},
                                    {"ip_forward_restored",
                                     c.ip_forward.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.ip_forward)},
                                    {"kept_live_runs", r.kept},
                                    {"errors", r.errors}}
                         .dump(2)
                  << std::endl;
      } else {
        if (r.removed_namespaces.empty() && r.removed_state_files.empty() && c.removed_containers.empty() &&
            c.removed_networks.empty())
          std::printf("nothing to clean\n");
        for (const auto& n : r.removed_namespaces) std::printf("removed network namespace %s\n", n.c_str());
        for (const auto& n : c.removed_containers) std::printf("removed container %s\n", n.c_str());
        for (const auto& n : c.removed_networks) std::printf("removed podman network %s\n", n.c_str());
        if (!c.ip_forward.empty()) std::printf("set net.ipv4.ip_forward back to %s\n", c.ip_forward.c_str());
        for (const auto& f : r.removed_state_files) std::printf("removed state file %s\n", f.c_str());
        for (const auto& k : r.kept) std::printf("kept %s (its launcher is running)\n", k.c_str());
        for (const auto& e : r.errors) std::fprintf(stderr, "error: %s\n", e.c_str());
      }
      return r.errors.empty() ? static_cast<int>(runtime::kExitOk) : static_cast<int>(runtime::kExitFailure);
    });
  });
}

}  // namespace swarm::cli
