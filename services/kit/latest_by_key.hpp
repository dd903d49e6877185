// The latest sample of each key of a topic, with when it arrived and how often that key
// reports: what a tool that watches a running string needs (ridanet up's live view and start-up
// wait, ridanet command). DDS-free: the caller feeds it from a reader's handler (any thread) and
// reads snapshots from its own. A key is silent by the one rule of kit/report_arrivals.hpp.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

#include "services/kit/report_arrivals.hpp"

namespace ridanet::kit {

template <class T, class Key = uint32_t>
class LatestByKey {
 public:
  using Clock = std::chrono::steady_clock;
  using KeyOf = std::function<Key(const T&)>;

  struct Entry {
    T sample{};
    Clock::time_point arrived{};
    ReportArrivals arrivals;
    double interval_s = 0.0;  // smoothed time between this key's reports (0 until two)
    uint64_t count = 0;
    double age_s = 0.0;   // at snapshot time
    bool silent = false;  // at snapshot time
  };

  explicit LatestByKey(KeyOf key_of) : key_of_(std::move(key_of)) {}

  // Thread-safe; wakes every waiter.
  void put(const T& s) {
    {
      std::lock_guard lk(mu_);
      const auto now = Clock::now();
      auto [it, fresh] = entries_.try_emplace(key_of_(s));
      Entry& e = it->second;
      e.arrivals.heard(now);
      e.interval_s = e.arrivals.interval_s();
      if (fresh) last_new_key_ = now;
      e.sample = s;
      e.arrived = now;
      ++e.count;
      ++generation_;
    }
    cv_.notify_all();
  }

  std::vector<Entry> snapshot() const {
    std::lock_guard lk(mu_);
    std::vector<Entry> out;
    const auto now = Clock::now();
    out.reserve(entries_.size());
    for (const auto& [k, e] : entries_) {
      Entry c = e;
      c.age_s = e.arrivals.age_s(now);
      c.silent = e.arrivals.silent(now);
      out.push_back(std::move(c));
    }
    return out;
  }
  std::vector<T> samples() const {
    std::lock_guard lk(mu_);
    std::vector<T> out;
    for (const auto& [k, e] : entries_) out.push_back(e.sample);
    return out;
  }
  std::optional<T> get(const Key& k) const {
    std::lock_guard lk(mu_);
    auto it = entries_.find(k);
    if (it == entries_.end()) return std::nullopt;
    return it->second.sample;
  }
  std::optional<Clock::time_point> arrived(const Key& k) const {
    std::lock_guard lk(mu_);
    auto it = entries_.find(k);
    if (it == entries_.end()) return std::nullopt;
    return it->second.arrived;
  }
  std::size_t size() const {
    std::lock_guard lk(mu_);
    return entries_.size();
  }
  double since_new_key_s() const {
    std::lock_guard lk(mu_);
    return std::chrono::duration<double>(Clock::now() - last_new_key_).count();
  }
  // Counts of keys matching `pred` (evaluated under the lock: keep it cheap).
  std::size_t count_if(const std::function<bool(const T&)>& pred) const {
    std::lock_guard lk(mu_);
    std::size_t n = 0;
    for (const auto& [k, e] : entries_) n += pred(e.sample) ? 1 : 0;
    return n;
  }

  // Waits until `pred()` holds (re-checked after every put and notify()) or the deadline;
  // `pred` runs without this view's lock held, so it may call snapshot() or get().
  bool wait_until(const std::function<bool()>& pred, Clock::time_point deadline) const {
    std::unique_lock lk(mu_);
    for (;;) {
      const uint64_t seen = generation_;
      lk.unlock();
      if (pred()) return true;
      lk.lock();
      if (generation_ == seen && !cv_.wait_until(lk, deadline, [&] { return generation_ != seen; }))
        break;
      if (Clock::now() >= deadline) break;
    }
    lk.unlock();
    return pred();
  }
  // Wakes waiters (e.g. on a signal) without a sample.
  void notify() {
    {
      std::lock_guard lk(mu_);
      ++generation_;
    }
    cv_.notify_all();
  }

 private:
  KeyOf key_of_;
  mutable std::mutex mu_;
  mutable std::condition_variable cv_;
  std::map<Key, Entry> entries_;
  Clock::time_point last_new_key_ = Clock::now();
  uint64_t generation_ = 0;
};

}  // namespace ridanet::kit
