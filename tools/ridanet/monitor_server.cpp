#include "tools/ridanet/monitor_server.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <httplib.h>

#include <chrono>
#include <cstdlib>

#include "tools/ridanet/monitor_assets.hpp"

namespace ridanet::cli {
namespace {

using namespace std::chrono_literals;

// Same-origin only: a page that tried to load anything from elsewhere would be refused by the
// browser (and the browser test fails on the console error it logs).
constexpr const char* kContentSecurityPolicy =
    "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data:; "
    "connect-src 'self'";

// SSE comment sent on an idle connection so proxies and the browser keep it open.
constexpr auto kKeepAlive = 10s;
constexpr auto kTickPeriod = 100ms;

}  // namespace

bool ListenAddress::loopback() const {
  if (host == "localhost" || host == "::1") return true;
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) == 1) return (ntohl(a.s_addr) >> 24) == 127;
  return false;
}

std::string ListenAddress::url() const {
  const bool v6 = host.find(':') != std::string::npos;
  return fmt::format("http://{}{}{}:{}/", v6 ? "[" : "", host, v6 ? "]" : "", port);
}

std::optional<ListenAddress> parse_listen_address(const std::string& text, std::string& error) {
  ListenAddress out;
  std::string host, port;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':') {
      error = fmt::format("'{}': an IPv6 address is written [ADDR]:PORT", text);
      return std::nullopt;
    }
    host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else {
    const auto colon = text.rfind(':');
    if (colon == std::string::npos) {
      error = fmt::format("'{}': expected ADDR:PORT, e.g. 127.0.0.1:8080", text);
      return std::nullopt;
    }
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  if (!host.empty()) out.host = host;
  char* end = nullptr;
  const long p = std::strtol(port.c_str(), &end, 10);
  if (port.empty() || *end != '\0' || p < 0 || p > 65535) {
    error = fmt::format("'{}': port '{}' is not a number in 0..65535", text, port);
    return std::nullopt;
  }
  out.port = static_cast<int>(p);
  in_addr a4{};
  in6_addr a6{};
  if (out.host != "localhost" && inet_pton(AF_INET, out.host.c_str(), &a4) != 1 &&
      inet_pton(AF_INET6, out.host.c_str(), &a6) != 1) {
    error = fmt::format("'{}': '{}' is not an IPv4 or IPv6 address (or localhost)", text, out.host);
    return std::nullopt;
  }
  return out;
}

MonitorServer::MonitorServer(MonitorState& state, MonitorServerOptions options)
    : state_(state), options_(std::move(options)), http_(std::make_unique<httplib::Server>()) {}

MonitorServer::~MonitorServer() {
  stop();
}

std::shared_ptr<const std::string> MonitorServer::snapshot() {
  const uint64_t v = state_.version();
  std::lock_guard lk(snap_mu_);
  // One JSON text per state version, shared by every connection (20 pages cost one dump).
  if (v != snap_version_ || !snap_) {
    snap_version_ = v;
    snap_ =
        std::make_shared<const std::string>(state_.state_json(MonitorState::Clock::now()).dump());
  }
  return snap_;
}

bool MonitorServer::start(const ListenAddress& at, std::string& error) {
  auto& s = *http_;
  const std::size_t threads = options_.threads;
  s.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  s.set_keep_alive_timeout(2);
  s.set_default_headers(
      {{"Content-Security-Policy", kContentSecurityPolicy}, {"X-Content-Type-Options", "nosniff"}});

  for (std::size_t i = 0; i < kMonitorAssetCount; ++i) {
    const MonitorAsset* a = &kMonitorAssets[i];
    const std::string mime =
        std::string(a->mime) +
        (std::string_view(a->mime).starts_with("text/") ? "; charset=utf-8" : "");
    auto serve = [a, mime](const httplib::Request&, httplib::Response& res) {
      res.set_header("Cache-Control", "no-cache");
      res.set_content(a->body().data(), a->body().size(), mime.c_str());
    };
    s.Get(a->path, serve);
    if (std::string_view(a->path) == "/index.html") s.Get("/", serve);
  }
  s.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    const auto snap = snapshot();
    res.set_content(*snap, "application/json");
  });
  s.Get("/api/history", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(state_.history_json().dump(), "application/json");
  });
  s.Get("/api/survey", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(state_.survey_json().dump(), "application/json");
  });
  s.Get("/api/server", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(nlohmann::json{{"subscribers", subscribers_.load()}}.dump(),
                    "application/json");
  });
  s.Get("/api/plan", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(options_.plan.dump(), "application/json");
  });
  s.Get("/events", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Accel-Buffering", "no");
    ++subscribers_;
    const auto min_gap = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / std::max(0.1, options_.max_rate_hz)));
    struct Conn {
      uint64_t sent_version = UINT64_MAX;
      std::chrono::steady_clock::time_point last_send{};
    };
    auto conn = std::make_shared<Conn>();
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, conn, min_gap](std::size_t, httplib::DataSink& sink) {
          if (stopping_) return false;
          // Rate limit: changes within min_gap of the last event go out together.
          const auto now = std::chrono::steady_clock::now();
          if (conn->sent_version != UINT64_MAX && now - conn->last_send < min_gap)
            std::this_thread::sleep_for(min_gap - (now - conn->last_send));
          const uint64_t v = conn->sent_version == UINT64_MAX
                                 ? state_.version()
                                 : state_.wait_for_change(conn->sent_version, 500ms);
          if (stopping_) return false;
          if (!sink.is_writable()) return false;
          if (v == conn->sent_version) {
            if (std::chrono::steady_clock::now() - conn->last_send >= kKeepAlive) {
              conn->last_send = std::chrono::steady_clock::now();
              return sink.write(": keep-alive\n\n", 14);
            }
            return true;
          }
          const auto snap = snapshot();
          std::string event = fmt::format("id: {}\nevent: state\ndata: ", v);
          event += *snap;
          event += "\n\n";
          conn->sent_version = v;
          conn->last_send = std::chrono::steady_clock::now();
          return sink.write(event.data(), event.size());
        },
        [this](bool) { --subscribers_; });
  });
  auto refuse = [](const httplib::Request&, httplib::Response& res) {
    res.status = 405;
    res.set_content("ridanet monitor is read-only\n", "text/plain");
  };
  s.Post(".*", refuse);
  s.Put(".*", refuse);
  s.Patch(".*", refuse);
  s.Delete(".*", refuse);

  bound_ = at;
  if (at.port == 0) {
    const int port = s.bind_to_any_port(at.host);
    if (port < 0) {
      error = fmt::format("cannot bind {} (any port)", at.host);
      return false;
    }
    bound_.port = port;
  } else if (!s.bind_to_port(at.host, at.port)) {
    error = fmt::format("cannot bind {}:{} (in use, or not an address of this host?)", at.host,
                        at.port);
    return false;
  }
  serve_thread_ = std::thread([this] { http_->listen_after_bind(); });
  tick_thread_ = std::thread([this] {
    while (!stopping_) {
      state_.tick(MonitorState::Clock::now());
      std::this_thread::sleep_for(kTickPeriod);
    }
  });
  return true;
}

void MonitorServer::stop() {
  if (stopping_.exchange(true)) return;
  state_.wake_all();
  if (http_) http_->stop();
  if (serve_thread_.joinable()) serve_thread_.join();
  if (tick_thread_.joinable()) tick_thread_.join();
}

}  // namespace ridanet::cli
