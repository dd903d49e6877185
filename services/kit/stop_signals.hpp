// SIGINT / SIGTERM for a ridanet process, taken by a thread of its own (sigwait) instead of a
// handler, so stopping may lock, log and notify. Construct it first in main(), before any DDS
// participant starts its threads: the signals are blocked in every thread created afterwards.
// Children started later unblock them before exec (tools/ridanet/process_group.cpp).
#pragma once

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <functional>
#include <thread>

namespace ridanet::kit {

class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGTERM);
    sigaddset(&set_, SIGINT);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
  }
  // Starts waiting; `on_stop` runs on the signal thread once, with the signal number.
  void on_stop(std::function<void(int)> f) {
    thread_ = std::thread([this, f = std::move(f)] {
      int sig = 0;
      sigwait(&set_, &sig);
      if (!quitting_) f(sig);
    });
  }
  ~StopSignals() {
    if (!thread_.joinable()) return;
    quitting_ = true;
    // SIGTERM is blocked and taken by our own sigwait: this wakes that thread, it kills nothing.
    pthread_kill(thread_.native_handle(), SIGTERM);  // NOLINT(bugprone-bad-signal-to-kill-thread)
    thread_.join();
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  sigset_t set_{};
  std::thread thread_;
  std::atomic<bool> quitting_{false};
};

}  // namespace ridanet::kit
