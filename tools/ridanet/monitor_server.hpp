// The web side of `ridanet monitor`: a read-only HTTP server (cpp-httplib) over a MonitorState.
//   GET /             the page (assets embedded at build time: tools/monitor/, uPlot from npm)
//   GET /api/state    the state as JSON (MonitorState::state_json: the fixed keys of issue 11)
//   GET /api/history  plot histories; GET /api/survey  surveyed stations; GET /api/plan  plan
//   GET /api/server   {subscribers: open SSE connections}
//   GET /events       Server-Sent Events: the whole state as a snapshot on every change, at
//                     most max_rate_hz per connection, and a comment every 10 s when idle
// Every other method is refused (405): the monitor never changes anything.
#pragma once

#include <atomic>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "tools/ridanet/monitor_state.hpp"

namespace httplib {
class Server;
}

namespace ridanet::cli {

struct ListenAddress {
  std::string host = "127.0.0.1";
  int port = 8080;
  bool loopback() const;
  std::string url() const;  // http://host:port/
};

// "ADDR:PORT", "[v6]:PORT" or ":PORT" (loopback). nullopt, with `error` saying why, when bad.
std::optional<ListenAddress> parse_listen_address(const std::string& text, std::string& error);

struct MonitorServerOptions {
  double max_rate_hz = 10.0;      // SSE snapshots per connection and second at most
  std::size_t threads = 96;       // each open SSE connection holds one (20 pages and their fetches)
  nlohmann::json plan = nullptr;  // planned trajectory (array of points) or null
};

class MonitorServer {
 public:
  MonitorServer(MonitorState& state, MonitorServerOptions options = {});
  ~MonitorServer();
  MonitorServer(const MonitorServer&) = delete;
  MonitorServer& operator=(const MonitorServer&) = delete;

  // Binds and starts serving (and ticking the state) on threads of its own. Port 0 picks a free
  // port. False, with `error`, when the address cannot be bound.
  bool start(const ListenAddress& at, std::string& error);
  void stop();
  const ListenAddress& address() const { return bound_; }
  // Open SSE connections now.
  int subscribers() const { return subscribers_.load(); }

 private:
  std::shared_ptr<const std::string> snapshot();

  MonitorState& state_;
  MonitorServerOptions options_;
  std::unique_ptr<httplib::Server> http_;
  ListenAddress bound_;
  std::thread serve_thread_;
  std::thread tick_thread_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> subscribers_{0};
  std::mutex snap_mu_;
  uint64_t snap_version_ = UINT64_MAX;
  std::shared_ptr<const std::string> snap_;
};

}  // namespace ridanet::cli
