// How DDS threads wake a host's loop: they queue their input under their own lock, then ring.
// The loop sleeps until its next deadline or a ring, whichever comes first.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

namespace ridanet::station {

class Doorbell {
 public:
  void ring() {
    {
      std::lock_guard lk(mu_);
      rung_ = true;
    }
    cv_.notify_one();
  }
  // True when rung (and clears it), false at the deadline.
  bool wait_until(std::chrono::steady_clock::time_point deadline) {
    std::unique_lock lk(mu_);
    const bool r = cv_.wait_until(lk, deadline, [&] { return rung_; });
    rung_ = false;
    return r;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool rung_ = false;
};

}  // namespace ridanet::station
