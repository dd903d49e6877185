// What every ridanet service process (capsule, motor, navigator) does around its own loop:
// the common command-line options, one participant on the chosen vendor, stop signals, the
// run it follows (launcher's run control or a start of its own), and sleeping until a
// deadline or a stop. A service's main adds its own options, then calls start().
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "services/bus/participant.hpp"
#include "services/kit/model_clock.hpp"
#include "services/kit/network_options.hpp"
#include "services/kit/run_follower.hpp"
#include "services/kit/stop_signals.hpp"

namespace ridanet::kit {

struct ServiceOptions {
  std::string dds = "cyclonedds";
  int32_t domain = 0;
  uint32_t run_id = 1;
  double autostart_after_s = -1.0;  // >= 0: start without a launcher
  double time_scale = 1.0;          // with autostart
  double duration_s = 0.0;          // with autostart; 0 = until stopped
  NetworkOptions network;
};

void add_service_options(CLI::App& app, ServiceOptions& o);

class ServiceRun {
 public:
  // Blocks SIGINT/SIGTERM (construct it before anything starts threads).
  explicit ServiceRun(std::string name);
  // Creates the participant and the run follower; throws std::runtime_error (with the
  // service's name) on a bad vendor or when the participant cannot be created.
  void start(const ServiceOptions& o);

  bus::Participant& participant() { return *participant_; }
  const std::string& name() const { return name_; }
  // The run's clock once it starts (nullopt: stopped before it started).
  std::optional<ModelClock> wait_for_start(const std::function<void()>& idle = {});
  // True once a signal, the launcher or the run's own duration says stop.
  bool stopping() const;
  // Sleeps until the monotonic instant, a stop, or wake(); true when it woke early.
  bool sleep_until(int64_t mono_ns);
  // Wakes sleep_until (e.g. from a reader's handler: new input).
  void wake();
  void request_stop();
  // The monotonic instant the run's own duration ends (INT64_MAX: none).
  int64_t end_mono_ns() const { return end_mono_ns_; }

 private:
  std::string name_;
  StopSignals signals_;
  ServiceOptions opt_;
  std::shared_ptr<bus::Participant> participant_;
  std::unique_ptr<RunFollower> follower_;
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::condition_variable cv_;
  bool woken_ = false;
  int64_t end_mono_ns_ = INT64_MAX;
};

}  // namespace ridanet::kit
