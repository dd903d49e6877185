// bus_peer: a writer process for the bus tests (cross-vendor, liveliness after kill -9).
// Writes make_sample<T>(0..count-1) of each chosen type on topic "test/<Type>", repeating the
// batch every --period-ms until SIGTERM (or once, with --period-ms 0), and reports when it
// matched its readers.
#include <signal.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ridanet_test_gen/sample_factory.hpp"
#include "services/bus/participant.hpp"

using namespace ridanet;
using namespace std::chrono;

namespace {

struct AnyWriter {
  std::function<bool(bus::Clock::time_point)> wait_matched;
  std::function<void(uint32_t count)> write_batch;
  std::function<void()> assert_liveliness;
};

template <class T>
AnyWriter make_any(bus::Participant& p, const std::string& topic, const bus::Qos& q) {
  auto w = std::make_shared<bus::Writer<T>>(p.writer<T>(topic, q));
  return AnyWriter{[w](bus::Clock::time_point d) { return w->wait_for_readers(1, d); },
                   [w](uint32_t n) {
                     for (uint32_t k = 0; k < n; ++k) w->write(samples::make_sample<T>(k));
                   },
                   [w] {
                     // Refused (Fast DDS 2.9 after SIGCONT): a sample asserts it instead.
                     if (!w->assert_liveliness()) {
                       std::printf("assert_liveliness refused: wrote a sample\n");
                       std::fflush(stdout);
                       w->write(samples::make_sample<T>(0));
                     }
                   }};
}

// Waits for a signal of `set` up to timeout; the signal, or 0 if none came.
int wait_signal(milliseconds timeout, const sigset_t& set) {
  timespec ts{static_cast<time_t>(timeout.count() / 1000),
              static_cast<long>((timeout.count() % 1000) * 1000000)};
  const int sig = sigtimedwait(&set, nullptr, &ts);
  return sig > 0 ? sig : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bus_peer: test writer process"};
  std::string vendor_name = "cyclonedds", reliability = "reliable", types = "all", partition;
  int32_t domain = 0;
  uint32_t count = 8;
  int period_ms = 200, liveliness_ms = 0, deadline_ms = 0;
  app.add_option("--vendor", vendor_name);
  app.add_option("--domain", domain);
  app.add_option("--reliability", reliability)->check(CLI::IsMember({"reliable", "best_effort"}));
  app.add_option("--types", types, "all or one type name");
  app.add_option("--count", count, "samples per type per batch");
  app.add_option("--period-ms", period_ms, "batch repeat period; 0 = write once");
  app.add_option("--liveliness-ms", liveliness_ms);
  bool manual_liveliness = false;
  app.add_flag("--manual-liveliness", manual_liveliness,
               "liveliness manual by topic (asserted by the writes) instead of automatic");
  bool assert_only = false;
  app.add_flag("--assert-liveliness", assert_only,
               "after the first batch, keep liveliness every --period-ms by asserting it "
               "(no samples) instead of writing; SIGUSR1 writes one batch");
  app.add_option("--deadline-ms", deadline_ms);
  app.add_option("--partition", partition);
  CLI11_PARSE(app, argc, argv);

  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // before DDS threads start, so they inherit it

  const auto vendor = bus::parse_vendor(vendor_name);
  if (!vendor) {
    std::fprintf(stderr, "bus_peer: unknown vendor '%s'\n", vendor_name.c_str());
    return 2;
  }
  bus::Qos q =
      reliability == "reliable" ? bus::Qos::reliable_keep_all() : bus::Qos::best_effort(64);
  if (liveliness_ms > 0)
    q.with_liveliness(milliseconds(liveliness_ms), manual_liveliness
                                                       ? bus::Liveliness::manual_by_topic
                                                       : bus::Liveliness::automatic);
  if (deadline_ms > 0) q.with_deadline(milliseconds(deadline_ms));
  if (!partition.empty()) q.in_partitions({partition});

  const auto t0 = steady_clock::now();
  auto p = bus::Participant::create(*vendor, domain);
  std::vector<AnyWriter> writers;
#define RIDANET_PEER_WRITER(T) \
  if (types == "all" || types == #T) writers.push_back(make_any<T>(*p, "test/" #T, q));
  RIDANET_FOR_EACH_TOPIC_TYPE(RIDANET_PEER_WRITER)
#undef RIDANET_PEER_WRITER
  if (writers.empty()) {
    std::fprintf(stderr, "bus_peer: no type named '%s'\n", types.c_str());
    return 2;
  }
  for (auto& w : writers) {
    if (!w.wait_matched(bus::Clock::now() + seconds(30))) {
      std::fprintf(stderr, "bus_peer: no reader matched within 30 s\n");
      return 1;
    }
  }
  std::printf("matched_after_ms=%.1f\n",
              duration<double, std::milli>(steady_clock::now() - t0).count());
  std::fflush(stdout);
  for (bool write = true;;) {
    for (auto& w : writers) {
      if (write || !assert_only)
        w.write_batch(count);
      else
        w.assert_liveliness();
    }
    write = false;
    if (period_ms == 0) {
      int sig = 0;
      sigwait(&set, &sig);
      break;
    }
    const int sig = wait_signal(milliseconds(period_ms), set);
    if (sig == SIGUSR1)
      write = true;
    else if (sig != 0)
      break;
  }
  return 0;
}
