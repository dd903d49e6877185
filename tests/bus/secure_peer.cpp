// secure_peer: one side of the tampering test (test_security_tamper.cpp), each in its own
// "host" namespace. The writer sends --count StationStats samples best-effort (no repair, so
// every datagram is seen once) carrying a marker in frames_tx and its index in void_to_ns, the
// last field (so the last payload octet of a plain DATA datagram is the index's top octet).
// The reader counts samples that arrive intact and those that arrive altered, and writes JSON.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>

#include "services/bus/participant.hpp"
#include "services/kit/network_options.hpp"

using namespace ridanet;
using namespace std::chrono;

namespace {

constexpr uint64_t kMarker = 0x1122334455667788ULL;  // little-endian on the wire: 88 77 .. 11
constexpr const char* kTopic = "sim/station_stats";

bool wait_signal(milliseconds timeout) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  timespec ts{static_cast<time_t>(timeout.count() / 1000),
              static_cast<long>((timeout.count() % 1000) * 1000000)};
  return sigtimedwait(&set, nullptr, &ts) > 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"secure_peer: writer or reader for the tampering test"};
  std::string role, out;
  uint32_t count = 40;
  int period_ms = 50;
  double match_s = 20, listen_s = 6;
  kit::NetworkOptions net;
  app.add_option("--role", role)->required()->check(CLI::IsMember({"writer", "reader"}));
  app.add_option("--count", count);
  app.add_option("--period-ms", period_ms);
  app.add_option("--match-s", match_s);
  app.add_option("--listen-s", listen_s, "reader: how long after matching it collects");
  app.add_option("--out", out);
  kit::add_network_options(app, net);
  CLI11_PARSE(app, argc, argv);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  try {
    auto p = bus::Participant::create(bus::Vendor::fastdds, 0, kit::load_network_profile(net));
    const auto qos = bus::Qos::best_effort();
    const auto match_deadline = bus::Clock::now() + duration<double>(match_s);
    if (role == "writer") {
      auto w = p->writer<StationStats>(kTopic, qos);
      if (!w.wait_for_readers(1, time_point_cast<bus::Clock::duration>(match_deadline))) {
        std::fprintf(stderr, "secure_peer writer: no reader matched\n");
        return 1;
      }
      for (uint32_t k = 0; k < count; ++k) {
        StationStats s{};
        s.station_id = 7;
        s.frames_tx = kMarker;
        s.void_to_ns = k;
        w.write(s);
        if (wait_signal(milliseconds(period_ms))) return 0;
      }
      wait_signal(seconds(30));  // until the test stops it
      return 0;
    }
    auto r = p->reader<StationStats>(kTopic, qos);
    const bool matched =
        r.wait_for_writers(1, time_point_cast<bus::Clock::duration>(match_deadline));
    uint64_t intact = 0, altered = 0;
    if (matched) {
      const auto until =
          bus::Clock::now() + duration_cast<bus::Clock::duration>(duration<double>(listen_s));
      while (bus::Clock::now() < until) {
        r.wait_for_samples(static_cast<std::size_t>(count), until);
        for (const auto& s : r.take())
          (s.frames_tx == kMarker && s.station_id == 7 && s.void_to_ns < count ? intact
                                                                               : altered)++;
        if (intact + altered >= count) break;
      }
    }
    std::ofstream(out) << "{\"matched\": " << (matched ? "true" : "false")
                       << ", \"intact\": " << intact << ", \"altered\": " << altered << "}\n";
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "secure_peer %s: %s\n", role.c_str(), e.what());
    return 1;
  }
}
