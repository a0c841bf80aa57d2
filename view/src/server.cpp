// The shell of `swarm view`: Boost.Beast's HTTP and WebSocket over one Boost.Asio io_context on
// the calling thread. Everything the sockets carry is made by the pure parts (model.hpp,
// foxglove.hpp, page.hpp); this file only routes requests and paces the Foxglove streams.
#include "swarm/view/server.hpp"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <deque>
#include <exception>
#include <limits>
#include <map>
#include <optional>
#include <variant>

#include "swarm/view/foxglove.hpp"
#include "swarm/view/page.hpp"

namespace swarm::view {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using json = nlohmann::json;

namespace {

constexpr auto kTick = std::chrono::milliseconds(50);  // the Foxglove streams' pace
constexpr std::size_t kMaxQueued = 4096;               // frames queued per connection before it waits

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

// What every connection reads: the run and its timeline (one thread: no locks).
struct Shared {
  RunSource& source;
  Timeline timeline;
  ServerOptions opts;
  std::uint64_t requests = 0;
  std::uint64_t sessions = 0;
};

// One Foxglove WebSocket client.
class FoxgloveSession : public std::enable_shared_from_this<FoxgloveSession> {
 public:
  FoxgloveSession(tcp::socket&& socket, Shared& sh) : ws_(std::move(socket)), sh_(sh), timer_(ws_.get_executor()) {}

  void start(const http::request<http::string_body>& req, const std::string& subprotocol) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([subprotocol](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, subprotocol);
      res.set(http::field::server, "swarm view");
    }));
    ws_.async_accept(req, beast::bind_front_handler(&FoxgloveSession::on_accept, shared_from_this()));
  }

 private:
  void on_accept(beast::error_code ec) {
    if (ec) return;
    const RunInfo& info = sh_.source.info(sh_.timeline);
    send(foxglove::server_info("swarm view: " + info.name, std::to_string(++sh_.sessions),
                               {{"scenario", info.name},
                                {"strategy", info.strategy},
                                {"field", info.field_kind},
                                {"agents", std::to_string(info.agents)},
                                {"seed", std::to_string(info.seed)}}),
         false);
    send(foxglove::advertise(foxglove::channels()), false);
    do_read();
    schedule();
  }

  void do_read() { ws_.async_read(buffer_, beast::bind_front_handler(&FoxgloveSession::on_read, shared_from_this())); }
  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      closed_ = true;
      timer_.cancel();
      return;
    }
    if (ws_.got_text())
      handle(beast::buffers_to_string(buffer_.data()));
    else
      send(foxglove::status(1, "swarm view takes no binary client messages (it advertises no client channels)"), false);
    buffer_.consume(buffer_.size());
    do_read();
  }

  void handle(const std::string& text) {
    std::visit(Overloaded{
                   [&](const foxglove::Subscribe& s) {
                     for (const auto& [sid, cid] : s.subscriptions) {
                       if (cid < 1 || cid > foxglove::channels().size()) {
                         send(foxglove::status(2, "subscribe: no channel " + std::to_string(cid)), false);
                         continue;
                       }
                       // From the run's first step, whenever it subscribes (tick()).
                       subs_[sid] = {static_cast<foxglove::ChannelId>(cid), kFromTheStart};
                     }
                     playing_ = playing_ || !subs_.empty();
                   },
                   [&](const foxglove::Unsubscribe& u) {
                     for (auto id : u.subscription_ids) subs_.erase(id);
                   },
                   [&](const foxglove::Other& o) {
                     send(foxglove::status(1, "swarm view does not offer \"" + o.op + "\" (no capabilities)"), false);
                   },
                   [&](const foxglove::Malformed& m) { send(foxglove::status(2, m.why), false); },
               },
               foxglove::parse_client(text));
  }

  void schedule() {
    timer_.expires_after(kTick);
    timer_.async_wait(beast::bind_front_handler(&FoxgloveSession::on_tick, shared_from_this()));
  }
  void on_tick(beast::error_code ec) {
    if (ec || closed_) return;
    tick();
    schedule();
  }

  // Sends the steps that are due: a finished run at `rate` steps/s from step 0, a live one up to
  // its settled steps. A slow client holds the stream (nothing is dropped; the cursor waits).
  // Each subscription has its own next step: one that comes after the stream started (a client
  // subscribes channel by channel, and a tick can fall between two of them) gets its channel's
  // earlier steps first, in step order, instead of missing them (Foxglove's own client lost step
  // 0's clock, scene and events that way, under load).
  void tick() {
    if (!playing_ || subs_.empty() || out_.size() > kMaxQueued) return;
    const bool finished = sh_.source.finished();
    const auto& frames = sh_.timeline.frames();
    if (frames.empty()) return;
    std::int64_t until;
    if (finished && !followed_live_) {
      if (!started_)
        cursor_ = static_cast<double>(frames.begin()->first), started_ = true;
      else
        cursor_ += sh_.opts.rate * std::chrono::duration<double>(kTick).count();
      until = static_cast<std::int64_t>(std::floor(cursor_));
    } else {
      // Live: up to the settled steps; a stream that followed a live run sends the rest at once
      // when it ends.
      followed_live_ = true;
      until = finished ? sh_.timeline.last_step() : sh_.timeline.last_step() - kSettleSteps;
    }
    const RunInfo& info = sh_.source.info(sh_.timeline);
    std::int64_t from = next_step_;
    for (const auto& [sid, s] : subs_) from = std::min(from, s.next_step);
    for (auto it = frames.lower_bound(from); it != frames.end() && it->first <= until; ++it) {
      for (const auto& m : foxglove::messages_at(sh_.timeline, it->first, info))
        for (const auto& [sid, s] : subs_)
          if (s.channel == m.channel && s.next_step <= it->first)
            send(foxglove::message_data(sid, m.log_time_ns, m.payload), true);
      for (auto& [sid, s] : subs_) s.next_step = std::max(s.next_step, it->first + 1);
      next_step_ = std::max(next_step_, it->first + 1);
      if (out_.size() > kMaxQueued) break;
    }
    if (started_) cursor_ = std::min(cursor_, static_cast<double>(next_step_));  // a held stream resumes, not jumps
  }

  void send(std::string data, bool binary) {
    out_.emplace_back(std::move(data), binary);
    if (out_.size() == 1) do_write();
  }
  void do_write() {
    ws_.binary(out_.front().second);
    ws_.async_write(net::buffer(out_.front().first),
                    beast::bind_front_handler(&FoxgloveSession::on_write, shared_from_this()));
  }
  void on_write(beast::error_code ec, std::size_t) {
    if (ec) {
      closed_ = true;
      timer_.cancel();
      return;
    }
    out_.pop_front();
    if (!out_.empty()) do_write();
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  Shared& sh_;
  net::steady_timer timer_;
  std::deque<std::pair<std::string, bool>> out_;  // (frame, binary)
  struct Subscription {
    foxglove::ChannelId channel;
    std::int64_t next_step;  // the first step it has not been sent yet
  };
  static constexpr std::int64_t kFromTheStart = std::numeric_limits<std::int64_t>::min();
  std::map<std::uint32_t, Subscription> subs_;
  bool playing_ = false, started_ = false, closed_ = false, followed_live_ = false;
  double cursor_ = 0;
  std::int64_t next_step_ = 0;
};

// The value of `key` in a query string ("from=3&max=10"), if there.
std::optional<std::string> query_value(std::string_view query, std::string_view key) {
  while (!query.empty()) {
    const auto amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const auto eq = pair.find('=');
    if (pair.substr(0, eq) == key)
      return std::string(eq == std::string_view::npos ? std::string_view() : pair.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return std::nullopt;
}

// A whole number from a query value; nullopt when it is not one.
std::optional<std::int64_t> whole(const std::string& s) {
  std::int64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

// One HTTP connection (keep-alive); hands a WebSocket upgrade to a FoxgloveSession.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, Shared& sh) : stream_(std::move(socket)), sh_(sh) {}
  void start() { do_read(); }

 private:
  void do_read() {
    req_ = {};
    stream_.expires_after(std::chrono::seconds(60));
    http::async_read(stream_, buffer_, req_, beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec == http::error::end_of_stream) {
      stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
      return;
    }
    if (ec) return;
    ++sh_.requests;
    if (websocket::is_upgrade(req_)) {
      std::string subprotocol = foxglove::choose_subprotocol(std::string(req_[http::field::sec_websocket_protocol]));
      if (subprotocol.empty()) {
        respond(http::status::bad_request, "text/plain",
                std::string(
                    "swarm view speaks WebSocket only as the Foxglove WebSocket protocol: ask for the subprotocol ") +
                    foxglove::kSubprotocol + " (or " + foxglove::kSdkSubprotocol + ")\n");
        return;
      }
      stream_.expires_never();
      std::make_shared<FoxgloveSession>(stream_.release_socket(), sh_)->start(req_, subprotocol);
      return;
    }
    route();
  }

  void route() {
    if (req_.method() != http::verb::get && req_.method() != http::verb::head) {
      respond(http::status::method_not_allowed, "text/plain", "swarm view answers GET only\n");
      return;
    }
    const std::string_view target(req_.target().data(), req_.target().size());
    const auto q = target.find('?');
    const std::string_view path = target.substr(0, q);
    const std::string_view query = q == std::string_view::npos ? std::string_view() : target.substr(q + 1);
    if (path == "/" || path == "/index.html") {
      respond(http::status::ok, "text/html; charset=utf-8", page_html());
    } else if (path == "/api/info") {
      json j = info_json(sh_.source.info(sh_.timeline));
      j["finished"] = sh_.source.finished();
      j["last_step"] = sh_.timeline.last_step();
      respond(http::status::ok, "application/json", j.dump(-1, ' ', false, json::error_handler_t::replace));
    } else if (path == "/api/frames") {
      std::int64_t from = 0, max = 500;
      for (auto [key, out, lo, hi] : {std::tuple{"from", &from, std::int64_t{0}, std::int64_t{1} << 53},
                                      std::tuple{"max", &max, std::int64_t{1}, std::int64_t{5000}}}) {
        if (const auto v = query_value(query, key)) {
          const auto n = whole(*v);
          if (!n || *n < lo || *n > hi) {
            respond(http::status::bad_request, "text/plain",
                    std::string("/api/frames: ") + key + " must be a whole number from " + std::to_string(lo) + " to " +
                        std::to_string(hi) + ", got \"" + *v + "\"\n");
            return;
          }
          *out = *n;
        }
      }
      const json j = frames_json(sh_.timeline, from, static_cast<std::size_t>(max), sh_.source.finished());
      respond(http::status::ok, "application/json", j.dump(-1, ' ', false, json::error_handler_t::replace));
    } else {
      respond(http::status::not_found, "text/plain", "swarm view has / and /api/info, /api/frames?from=STEP&max=N\n");
    }
  }

  void respond(http::status status, const char* type, std::string body) {
    auto res = std::make_shared<http::response<http::string_body>>(status, req_.version());
    res->set(http::field::server, "swarm view");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(req_.keep_alive());
    if (req_.method() == http::verb::head)
      res->content_length(body.size());
    else
      res->body() = std::move(body), res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      if (ec) return;
      if (!res->keep_alive()) {
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
        return;
      }
      self->do_read();
    });
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> req_;
  Shared& sh_;
};

}  // namespace

struct Server::Impl {
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  net::steady_timer poll_timer{ioc};
  Shared sh;
  std::function<bool()> stop;
  std::exception_ptr error;

  Impl(RunSource& source, const ServerOptions& opts) : sh{source, {}, opts} {
    boost::system::error_code ec;
    const auto address = net::ip::make_address(opts.bind, ec);
    if (ec) throw ServerError("--bind " + opts.bind + ": not an IP address (" + ec.message() + ")");
    const tcp::endpoint ep(address, opts.port);
    const std::string where = opts.bind + ":" + std::to_string(opts.port);
    acceptor.open(ep.protocol(), ec);
    if (!ec) acceptor.set_option(net::socket_base::reuse_address(true), ec);
    if (!ec) acceptor.bind(ep, ec);
    if (!ec) acceptor.listen(net::socket_base::max_listen_connections, ec);
    if (ec) throw ServerError("cannot listen on " + where + ": " + ec.message());
  }

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (!ec) std::make_shared<HttpSession>(std::move(socket), sh)->start();
      if (acceptor.is_open()) accept();
    });
  }

  void poll() {
    try {
      // A finished run read whole is not read again.
      if (!sh.source.finished()) sh.source.poll(sh.timeline);
    } catch (...) {
      error = std::current_exception();
      ioc.stop();
      return;
    }
    if (stop && stop()) {
      ioc.stop();
      return;
    }
    poll_timer.expires_after(sh.opts.poll);
    poll_timer.async_wait([this](beast::error_code ec) {
      if (!ec) poll();
    });
  }
};

Server::Server(RunSource& source, const ServerOptions& opts) : impl_(std::make_unique<Impl>(source, opts)) {}
Server::~Server() = default;

std::uint16_t Server::port() const { return impl_->acceptor.local_endpoint().port(); }

std::string Server::url() const {
  const auto ep = impl_->acceptor.local_endpoint();
  const std::string host = ep.address().is_v6() ? "[" + ep.address().to_string() + "]" : ep.address().to_string();
  return "http://" + host + ":" + std::to_string(ep.port()) + "/";
}

void Server::run(const std::function<bool()>& stop) {
  impl_->stop = stop;
  impl_->accept();
  impl_->poll();
  impl_->ioc.run();
  if (impl_->error) std::rethrow_exception(impl_->error);
}

std::uint64_t Server::requests() const { return impl_->sh.requests; }

}  // namespace swarm::view
