#pragma once
// The server of `swarm view`: one HTTP and WebSocket port (Boost.Beast over Boost.Asio, one
// thread). HTTP: the page at / (view/src/page.cpp, embedded, nothing fetched from elsewhere),
// GET /api/info (the run's fixed picture) and GET /api/frames?from=STEP&max=N (the frames from
// STEP). WebSocket with the subprotocol foxglove.websocket.v1 (or foxglove.sdk.v1): the Foxglove WebSocket protocol
// (foxglove.hpp); each connection plays the run from step 0 from its first subscription, at
// `rate` steps/s for a finished run, at the run's own pace for a live one. docs/VIEW.md.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "swarm/view/run_source.hpp"

namespace swarm::view {

class ServerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ServerOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 0;               // 0: one the system picks
  double rate = 20.0;                   // Foxglove replay of a finished run: steps per second
  std::chrono::milliseconds poll{100};  // how often the run's database is read for new rows
};

class Server {
 public:
  // Binds and listens; throws ServerError when the address cannot be bound (in use, not an
  // address of this machine, not an address at all).
  Server(RunSource& source, const ServerOptions& opts);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  std::uint16_t port() const;
  // http://ADDRESS:PORT/ (IPv6 addresses in brackets).
  std::string url() const;
  // Serves until `stop` returns true (asked at every poll of the database). Throws what the
  // source throws (a database that cannot be read).
  void run(const std::function<bool()>& stop);
  // Connections served so far (page requests and Foxglove sessions).
  std::uint64_t requests() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::view
