// A process's view of the run it belongs to: the launcher's sim/run_control for one run id
// (waiting, running from an epoch at a time scale, stopping), or a start of its own when run
// without a launcher (--autostart-after-s). Every ridanet participant that takes part in a run
// follows it the same way, so they share one model clock (kit/model_clock.hpp).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>

#include "ridanet/types.hpp"
#include "services/bus/participant.hpp"
#include "services/kit/model_clock.hpp"

namespace ridanet::kit {

class RunFollower {
 public:
  // `on_change` (optional) is called on the DDS thread after every run-control update of this
  // run, e.g. to wake a loop that waits on its own condition variable.
  RunFollower(bus::Participant& p, uint32_t run_id, std::function<void()> on_change = {});

  std::optional<RunControl> latest() const;
  bool stopping() const;
  // True once the launcher's run-control writer was matched and is no longer (the launcher
  // ended): nobody is left to stop this process, e.g. on a host the launcher did not start.
  bool launcher_gone() const;
  // The run's clock once it runs (nullopt before), on this host's own CLOCK_MONOTONIC: the
  // epoch shifted by what the run control gives for the host RIDANET_HOST_INDEX names.
  std::optional<ModelClock> clock() const;

  // Blocks until the run starts (its clock), stops or `stop` is set (nullopt). `idle` runs at
  // least every `idle_period` meanwhile (stats, keep-alives).
  std::optional<ModelClock> wait_for_start(const std::atomic<bool>& stop,
                                           std::chrono::nanoseconds idle_period,
                                           const std::function<void()>& idle = {});
  // Sleeps until the monotonic instant `until_mono_ns`, or earlier when the run stops or
  // `stop` is set; true when it woke for one of those.
  bool sleep_until(int64_t until_mono_ns, const std::atomic<bool>& stop);
  // Wakes the waiters (call after setting a stop flag).
  void notify();

 private:
  [[nodiscard]] ModelClock clock_of(const RunControl& rc) const;
  uint32_t run_id_;
  int host_;  // RIDANET_HOST_INDEX: its host in the hosts file (-1: not placed on one)
  std::function<void()> on_change_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::optional<RunControl> latest_;
  bus::Reader<RunControl> reader_;
};

// A run without a launcher: epoch `after_s` from now.
inline ModelClock autostart_clock(double after_s, double time_scale) {
  return ModelClock(monotonic_ns() + static_cast<int64_t>(after_s * 1e9), time_scale);
}

}  // namespace ridanet::kit
