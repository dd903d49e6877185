// The latest StationStats of every station, as a test observer on the bus, and the route
// check the string tests wait for (tests/services/test_drill_string.cpp, test_hosts_string.cpp).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>

#include "services/bus/participant.hpp"
#include "services/topics.hpp"

namespace ridanet::test_support {

class StationWatch {
 public:
  explicit StationWatch(bus::Participant& p)
      : reader_(p.reader<StationStats>(topics::kStationStats, topics::stats_qos())) {
    reader_.on_data([this](const StationStats& s, const bus::SampleInfo&) {
      std::lock_guard lk(mu_);
      latest_[s.station_id] = s;
      cv_.notify_all();
    });
  }
  // Waits until `pred` holds for the latest stats, or `timeout` passes (then false).
  bool wait(const std::function<bool(const std::map<uint32_t, StationStats>&)>& pred,
            std::chrono::milliseconds timeout) {
    std::unique_lock lk(mu_);
    return cv_.wait_for(lk, timeout, [&] { return pred(latest_); });
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<uint32_t, StationStats> latest_;
  bus::Reader<StationStats> reader_;
};

// Station `station` has sent frames and routes through `hop`.
inline bool next_hop_is(const std::map<uint32_t, StationStats>& m, uint32_t station, uint32_t hop) {
  auto it = m.find(station);
  return it != m.end() && it->second.next_hop == hop && it->second.frames_tx > 0;
}

}  // namespace ridanet::test_support
