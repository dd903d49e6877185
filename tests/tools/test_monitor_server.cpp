// ridanet monitor's web server without DDS: the page and its assets come from the binary (no
// other origin), /api/state carries the state, /events streams it as Server-Sent Events, and
// nothing but GET is accepted. Loopback-only port on 127.0.0.1 chosen by the kernel.
#include <gtest/gtest.h>
#include <httplib.h>

#include <regex>

#include "tools/ridanet/monitor_assets.hpp"
#include "tools/ridanet/monitor_server.hpp"

using namespace ridanet;
using namespace ridanet::cli;
using namespace std::chrono_literals;

namespace {

struct Served {
  MonitorState state;
  MonitorServer server{state};
  Served() {
    std::string err;
    const bool ok = server.start({"127.0.0.1", 0}, err);
    EXPECT_TRUE(ok) << err;
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", server.address().port);
    c.set_read_timeout(5, 0);
    return c;
  }
};

}  // namespace

TEST(MonitorListen, ParsesAddressesAndTellsLoopbackApart) {
  std::string err;
  auto a = parse_listen_address("127.0.0.1:8080", err);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_EQ(a->port, 8080);
  EXPECT_TRUE(a->loopback());
  a = parse_listen_address("0.0.0.0:9000", err);
  ASSERT_TRUE(a);
  EXPECT_FALSE(a->loopback());
  a = parse_listen_address("[::1]:80", err);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->host, "::1");
  EXPECT_TRUE(a->loopback());
  EXPECT_EQ(a->url(), "http://[::1]:80/");
  a = parse_listen_address(":8081", err);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_FALSE(parse_listen_address("8080", err));
  EXPECT_NE(err.find("ADDR:PORT"), std::string::npos) << err;
  EXPECT_FALSE(parse_listen_address("127.0.0.1:70000", err));
  EXPECT_FALSE(parse_listen_address("example.org:80", err));
}

TEST(MonitorServer, ServesThePageFromItselfOnlyAndUnderBudget) {
  Served s;
  auto c = s.client();
  auto r = c.Get("/");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_NE(r->body.find("<title>ridanet monitor</title>"), std::string::npos);
  EXPECT_NE(r->get_header_value("Content-Security-Policy").find("default-src 'self'"),
            std::string::npos);
  // Every script and stylesheet the page names is served here, not by another origin.
  const std::regex ref(R"re((?:src|href)="([^"]+)")re");
  std::size_t total = 0;
  for (std::sregex_iterator it(r->body.begin(), r->body.end(), ref), end; it != end; ++it) {
    const std::string url = (*it)[1];
    if (url.rfind("data:", 0) == 0) continue;
    ASSERT_EQ(url.front(), '/') << url << " is not on this host";
    auto a = c.Get(url);
    ASSERT_TRUE(a) << url;
    EXPECT_EQ(a->status, 200) << url;
    total += a->body.size();
  }
  total += r->body.size();
  std::size_t embedded = 0;
  for (std::size_t i = 0; i < kMonitorAssetCount; ++i) embedded += kMonitorAssets[i].size;
  EXPECT_EQ(total, embedded) << "every embedded asset is used by the page";
  std::printf("monitor page: %zu bytes in %zu files\n", total, kMonitorAssetCount);
  EXPECT_LT(total, 300u * 1024u);  // issue 11: the page stays under 300 KB
}

TEST(MonitorServer, StateAndEventsCarryTheSameContentAndPostIsRefused) {
  Served s;
  StationStats st;
  st.station_id = 4;
  s.state.on_station(st, MonitorState::Clock::now());
  auto c = s.client();
  auto r = c.Get("/api/state");
  ASSERT_TRUE(r);
  const auto j = nlohmann::json::parse(r->body);
  EXPECT_EQ(j["stations"][0]["index"], 4);

  // The first SSE event is the current state; the next comes when the state changes.
  std::string received;
  int events = 0;
  bool changed = false;
  auto ev = c.Get("/events", [&](const char* data, std::size_t n) {
    received.append(data, n);
    events = 0;
    for (std::size_t at = 0; (at = received.find("\n\n", at)) != std::string::npos; at += 2)
      ++events;
    if (events == 1 && !changed) {  // the first event is in: change the state
      changed = true;
      StationStats st5;
      st5.station_id = 5;
      s.state.on_station(st5, MonitorState::Clock::now());
    }
    return events < 2;  // stop after two events
  });
  ASSERT_GE(events, 2) << received;
  const auto first = received.find("data: ");
  const auto first_end = received.find("\n\n", first);
  const auto e1 = nlohmann::json::parse(received.substr(first + 6, first_end - first - 6));
  EXPECT_EQ(e1["stations"].size(), 1u);
  const auto second = received.find("data: ", first_end);
  const auto e2 = nlohmann::json::parse(
      received.substr(second + 6, received.find("\n\n", second) - second - 6));
  EXPECT_EQ(e2["stations"].size(), 2u);
  EXPECT_EQ(e2["stations"][1]["index"], 5);
  EXPECT_NE(received.find("event: state"), std::string::npos);

  auto p = c.Post("/api/state", "{}", "application/json");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->status, 405);
}
