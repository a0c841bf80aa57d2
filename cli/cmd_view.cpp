#include <atomic>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "commands.hpp"
#include "swarm/recorder/run_database.hpp"
#include "swarm/runtime/process.hpp"
#include "swarm/runtime/signals.hpp"
#include "swarm/scenario/scenario.hpp"
#include "swarm/view/server.hpp"

namespace swarm::cli {

void add_view_flags(CLI::App& cmd, ViewFlags& v, const std::string& prefix) {
  cmd.add_option("--" + prefix + "port", v.port, "TCP port of the view (0: one the system picks; the URL is printed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd.add_option(
         "--" + prefix + "bind", v.bind,
         "address to listen on (default 127.0.0.1: this machine only; anything else shows the run to the network)")
      ->capture_default_str();
  cmd.add_option("--" + prefix + "rate", v.rate, "Foxglove replay of a finished run: steps per second")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 1e6));
}

namespace {

view::ServerOptions view_options(const ViewFlags& v) {
  if (v.bind != "127.0.0.1" && v.bind != "::1" && v.bind != "localhost")
    std::fprintf(stderr,
                 "warning: swarm view listens on %s: anyone who can reach it sees the run (no authentication)\n",
                 v.bind.c_str());
  view::ServerOptions o;
  o.bind = v.bind == "localhost" ? "127.0.0.1" : v.bind;
  o.port = static_cast<std::uint16_t>(v.port);
  o.rate = v.rate;
  return o;
}

std::string view_banner(const view::Server& s) {
  std::string url = s.url();
  std::string ws = "ws" + url.substr(4);
  if (!ws.empty() && ws.back() == '/') ws.pop_back();
  return "swarm view: " + url + "  (Foxglove: open connection, Foxglove WebSocket, " + ws + ")";
}

// The server, its bind errors as a bad flag (exit 2).
std::unique_ptr<view::Server> make_server(view::RunSource& source, const ViewFlags& flags, const std::string& prefix) {
  try {
    return std::make_unique<view::Server>(source, view_options(flags));
  } catch (const view::ServerError& e) {
    throw scenario::ScenarioError("swarm view", 0, "--" + prefix + (flags.port ? "port" : "bind"), e.what());
  }
}

}  // namespace

std::string default_run_dir(const std::string& scenario_name, std::uint64_t seed) {
  const std::time_t t = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&t));
  const std::string base = "runs/" + scenario_name + "-" + stamp + "-s" + std::to_string(seed);
  std::string dir = base;
  for (int i = 2; std::filesystem::exists(dir); ++i) dir = base + "-" + std::to_string(i);
  return dir;
}

struct LiveView::Impl {
  view::RunSource source;
  std::unique_ptr<view::Server> server;
  std::atomic<bool> stop{false};
  std::thread thread;
  explicit Impl(const std::string& db) : source(db, /*starting=*/true) {}
};

LiveView::LiveView(const std::string& run_dir, const ViewFlags& flags)
    : impl_(std::make_unique<Impl>((std::filesystem::path(run_dir) / "run.db").string())) {
  impl_->server = make_server(impl_->source, flags, "view-");
  impl_->thread = std::thread([impl = impl_.get()] {
    try {
      impl->server->run([impl] { return impl->stop.load() || runtime::stop_requested(); });
    } catch (const std::exception& e) {
      std::fprintf(stderr, "swarm run --view: the view stopped: %s\n", e.what());
    }
  });
}

LiveView::~LiveView() {
  impl_->stop = true;
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::string LiveView::banner() const { return view_banner(*impl_->server); }
std::string LiveView::url() const { return impl_->server->url(); }

void add_view(CLI::App& app, int& exit_code) {
  struct Opts {
    std::string run;
    ViewFlags flags;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Watch a run in the browser or in Foxglove: a live one (while it records) or a finished one (a replay).\n"
      "Serves on one port: the page at http://127.0.0.1:PORT/ (the field, the agents with their trails, the\n"
      "groups, the source, readings, SNR and events, with play/pause/seek/speed), and the Foxglove WebSocket\n"
      "protocol (foxglove.websocket.v1, or foxglove.sdk.v1) at ws://127.0.0.1:PORT with JSON-schema\n"
      "channels /swarm/pose, /swarm/reading, /swarm/measurement, /swarm/group/state, /swarm/group/estimate, /swarm/event,\n"
      "/swarm/clock, /swarm/target and a foxglove.SceneUpdate on /swarm/scene. Runs until Ctrl-C.\n"
      "`swarm run --view` does the same for the run it starts. docs/VIEW.md.\n"
      "Exit code: 0 stopped by a signal, 1 failure, 2 no such run, a bad flag or a port that cannot be used.");
  cmd->add_option("run", o->run, "a run folder (runs/...) or its run.db")->required();
  add_view_flags(*cmd, o->flags, "");
  cmd->callback([o, &exit_code] {
    exit_code = guarded([&] {
      view::RunSource source(recorder::resolve_run_db(o->run));
      if (!source.open()) throw recorder::DatabaseError(source.path() + ": no run recorded in it yet (no run row)");
      const auto server = make_server(source, o->flags, "");
      std::cout << view_banner(*server) << std::endl;
      server->run([] { return runtime::stop_requested(); });
      return runtime::kExitOk;
    });
  });
}

}  // namespace swarm::cli
