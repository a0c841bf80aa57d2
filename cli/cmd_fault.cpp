// swarm fault RUN KIND [TARGET] ...: inject a fault into a live run. The launcher of RUN (swarm
// run) takes commands from RUN/control/: this writes cmd-*.json there and waits for the
// launcher's reply, which says at which step the fault fired and on which process
// (docs/FAULTS.md, "On a live run").
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "commands.hpp"
#include "swarm/faults/fault.hpp"
#include "swarm/runtime/process.hpp"

namespace swarm::cli {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
struct Opts {
  std::string run, kind, target;
  double for_s = 0.0;
  std::optional<std::uint64_t> steps;
  double after_s = 0.5;
  std::string topic;
  double fraction = 1.0;
  double delay_ms = 0.0;
  std::vector<unsigned> agents;
  std::string layer = "transport";
  double offset_s = 0.0;
  double timeout_s = 35.0;
  bool json = false;
};

int fail(const std::string& message, int code) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  return code;
}
}  // namespace

void add_fault(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "fault",
      "Inject a fault into a live run (started by `swarm run`, which applies it and records it as a\n"
      "swarm/event). Kinds:\n"
      "  kill TARGET                 SIGKILL (an agent of a pack, --agents-per-process: only its logic stops)\n"
      "  kill-process TARGET         SIGKILL the process of agent TARGET: a whole pack, every agent in it\n"
      "  pause TARGET [--for S]      SIGSTOP, SIGCONT after S seconds (0: until `resume`)\n"
      "  resume TARGET               SIGCONT\n"
      "  restart TARGET [--after S]  SIGKILL, then a new incarnation after S seconds (agents, recorder)\n"
      "  drop --topic T --fraction F (--steps N | --for S)   drop a share of one topic's samples\n"
      "  drop TARGET --layer network --fraction F (--steps N | --for S)\n"
      "                              drop a share of every packet TARGET sends (nft; --isolation netns or container)\n"
      "  delay --topic T --ms M (--steps N | --for S)        hold one topic's samples M ms\n"
      "  partition --agents 0,1 (--steps N | --for S) [--layer network]\n"
      "                              cut these agents off from the rest (network: nft between the\n"
      "                              namespaces of an --isolation netns or container run, every packet)\n"
      "  skew TARGET --offset S      shift an agent's clock by S seconds (0 undoes it)\n"
      "In an --isolation container run, kill and restart are `podman kill` of the process's container,\n"
      "pause and resume `podman pause` / `podman unpause` (its whole cgroup).\n"
      "TARGET: agent-N, field_service, recorder, group_member or group_estimator (the first live group's).\n"
      "Topics: reading, measurement, pose, group/msg, group/estimate, switch, target.\n"
      "Exit code: 0 injected, 1 refused by the run (e.g. no group formed), 2 bad command or no live run.");
  cmd->add_option("run", o->run, "the run folder (as printed by swarm run)")->required();
  cmd->add_option("kind", o->kind, "kill, kill-process, pause, resume, restart, drop, delay, partition or skew")
      ->required()
      ->check(CLI::IsMember(faults::kind_names()));
  cmd->add_option("target", o->target, "the process (kill, kill-process, pause, resume, restart, skew)");
  cmd->add_option("--for", o->for_s, "seconds: a pause's length, or a drop/delay/partition window");
  cmd->add_option("--steps", o->steps, "a drop/delay/partition window in world steps");
  cmd->add_option("--after", o->after_s, "restart: seconds between the kill and the new incarnation")
      ->capture_default_str();
  cmd->add_option("--topic", o->topic, "drop/delay: the topic");
  cmd->add_option("--fraction", o->fraction, "drop: share of samples dropped, (0, 1]")->capture_default_str();
  cmd->add_option("--ms", o->delay_ms, "delay: milliseconds");
  cmd->add_option("--agents", o->agents, "partition: the agents cut off from the rest")->delimiter(',');
  cmd->add_option(
         "--layer", o->layer,
         "partition, drop: transport (swarm's readers and writers) or network (nft; --isolation netns or container runs)")
      ->capture_default_str();
  cmd->add_option("--offset", o->offset_s, "skew: seconds added to the agent's clock");
  cmd->add_option("--timeout", o->timeout_s, "seconds to wait for the launcher's answer")->capture_default_str();
  cmd->add_flag("--json", o->json, "print the launcher's answer as one JSON object");
  cmd->callback([o, &exit_code] {
    exit_code = guarded([&]() -> int {
      faults::Fault f;
      f.kind = *faults::kind_from_string(o->kind);
      f.at_step = 0;  // now
      f.target = o->target;
      f.steps = o->steps;
      f.after_s = o->after_s;
      f.topic = faults::normalize_topic(o->topic).empty() ? o->topic : faults::normalize_topic(o->topic);
      f.fraction = o->fraction;
      f.delay_ms = o->delay_ms;
      f.offset_s = o->offset_s;
      for (auto a : o->agents) f.agents.push_back(a);
      f.layer = o->layer;
      f.duration_s = o->for_s;
      const fs::path control = fs::path(o->run) / "control";
      std::ifstream lf(control / "launcher.json");
      const json launcher = json::parse(lf, nullptr, false);
      if (!launcher.is_object())
        return fail(o->run + " is not a live run (no " + (control / "launcher.json").string() + ")",
                    runtime::kExitUsage);
      const pid_t pid = launcher.value("pid", 0);
      if (pid <= 0 || (::kill(pid, 0) != 0 && errno == ESRCH))
        return fail(o->run + ": its launcher (pid " + std::to_string(pid) + ") is no longer running",
                    runtime::kExitUsage);
      if (const auto e = faults::validate(f, launcher.value("agents", 0))) {
        const std::map<std::string, std::string> flag = {
            {"target", "TARGET"},     {"duration_s", "--for"},    {"steps", "--steps"}, {"after_s", "--after"},
            {"topic", "--topic"},     {"fraction", "--fraction"}, {"delay_ms", "--ms"}, {"agents", "--agents"},
            {"offset_s", "--offset"}, {"layer", "--layer"}};
        const auto it = flag.find(e->key);
        return fail((it != flag.end() ? it->second + ": " : "") + e->message, runtime::kExitUsage);
      }
      const std::string id = std::to_string(::getpid()) + "-" +
                             std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
      const fs::path reply = control / ("reply-" + id + ".json");
      const fs::path tmp = control / ("tmp-" + id + ".json");
      {
        std::ofstream out(tmp);
        out << json{{"fault", faults::to_json(f)}, {"reply", fs::absolute(reply).string()}}.dump() << "\n";
        if (!out) return fail("cannot write to " + control.string(), runtime::kExitUsage);
      }
      fs::rename(tmp, control / ("cmd-" + id + ".json"));
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o->timeout_s);
      while (!fs::exists(reply)) {
        if (std::chrono::steady_clock::now() > deadline)
          return fail("no answer from the launcher within " + std::to_string(o->timeout_s) + " s",
                      runtime::kExitFailure);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      std::ifstream rf(reply);
      const json r = json::parse(rf, nullptr, false);
      rf.close();
      std::error_code ec;
      fs::remove(reply, ec);
      const bool ok = r.is_object() && r.value("ok", false);
      if (o->json) {
        std::cout << r.dump(2) << std::endl;
      } else if (ok) {
        std::cout << "injected at step " << r.value("step", 0) << ": " << r.value("description", std::string())
                  << (r.contains("process") ? " (" + r["process"].get<std::string>() + ")" : "") << std::endl;
      } else {
        std::fprintf(stderr, "error: the run refused the fault: %s\n",
                     r.is_object() ? r.value("error", std::string("?")).c_str() : "unreadable answer");
      }
      return ok ? runtime::kExitOk : runtime::kExitFailure;
    });
  });
}

}  // namespace swarm::cli
