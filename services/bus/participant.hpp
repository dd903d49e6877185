// The bus: the only way ridanet code talks DDS. Plain C++ types from <ridanet/types.hpp> in and
// out; the vendor (Cyclone DDS or Fast DDS) is chosen per participant at run time.
//
//   auto p = bus::Participant::create(bus::Vendor::fastdds, 0);   // loopback profile
//   auto w = p->writer<ImuSample>("bha/imu", bus::Qos::best_effort());
//   auto r = p->reader<ImuSample>("bha/imu", bus::Qos::best_effort());
//   r.on_data([](const ImuSample& s, const bus::SampleInfo&) { ... });   // or r.take()/r.wait()
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ridanet/types.hpp"
#include "services/bus/detail/endpoint_impl.hpp"
#include "services/bus/discovery_scope.hpp"
#include "services/bus/events.hpp"
#include "services/bus/network_profile.hpp"
#include "services/bus/qos.hpp"
#include "services/bus/serialized.hpp"
#include "services/bus/vendor.hpp"

namespace ridanet::bus {

using Clock = std::chrono::steady_clock;

// A writer's or reader's view of its matches, shared with the listener thread.
class MatchState {
 public:
  void update(const MatchStatus& s) {
    {
      std::lock_guard lk(mu_);
      status_ = s;
    }
    cv_.notify_all();
  }
  MatchStatus status() const {
    std::lock_guard lk(mu_);
    return status_;
  }
  // True when at least n remote endpoints match before the deadline.
  bool wait_for(int32_t n, Clock::time_point deadline) const {
    std::unique_lock lk(mu_);
    return cv_.wait_until(lk, deadline, [&] { return status_.current_count >= n; });
  }

 private:
  mutable std::mutex mu_;
  mutable std::condition_variable cv_;
  MatchStatus status_;
};

template <class T>
class Writer {
 public:
  Writer() = default;
  // Rejects a sample with an over-long bounded sequence (never truncates).
  void write(const T& sample) {
    if (auto err = bounds_violation(sample); !err.empty())
      throw std::invalid_argument("bus: refusing to write " + topic_ + ": " + err);
    impl_->write(&sample);
  }
  // True when every matched reliable reader acknowledged every sample within `timeout`.
  bool wait_for_acks(std::chrono::nanoseconds timeout) { return impl_->wait_for_acks(timeout); }
  // Manual-by-topic liveliness kept without writing a sample: the readers receive no data.
  // False when the vendor refused: the caller writes a sample instead.
  [[nodiscard]] bool assert_liveliness() { return impl_->assert_liveliness(); }
  MatchStatus matched() const { return match_->status(); }
  bool wait_for_readers(int32_t n, Clock::time_point deadline) const {
    return match_->wait_for(n, deadline);
  }
  const std::string& topic() const { return topic_; }
  explicit operator bool() const { return impl_ != nullptr; }

 private:
  friend class Participant;
  std::string topic_;
  std::shared_ptr<MatchState> match_;
  std::unique_ptr<detail::WriterImpl> impl_;
};

template <class T>
class Reader {
 public:
  using DataHandler = std::function<void(const T&, const SampleInfo&)>;
  // Handlers in place before the reader exists (Participant::reader's third argument), so no
  // event is missed: matches with writers of the same process can happen while it is created.
  struct Handlers {
    DataHandler on_data;
    std::function<void(const MatchStatus&)> on_match;
    std::function<void(const LivelinessStatus&)> on_liveliness;
    std::function<void(const DeadlineMissedStatus&)> on_deadline_missed;
  };

  Reader() = default;
  // With a handler set, samples go to it (on the vendor's thread) instead of the queue.
  void on_data(DataHandler h) {
    std::lock_guard lk(state_->mu);
    state_->handler = std::move(h);
  }
  void on_liveliness(std::function<void(const LivelinessStatus&)> h) {
    std::lock_guard lk(state_->mu);
    state_->on_liveliness = std::move(h);
  }
  // Called on every match or unmatch of a writer (MatchStatus::last_handle says which).
  void on_match(std::function<void(const MatchStatus&)> h) {
    std::lock_guard lk(state_->mu);
    state_->on_match = std::move(h);
  }
  void on_deadline_missed(std::function<void(const DeadlineMissedStatus&)> h) {
    std::lock_guard lk(state_->mu);
    state_->on_deadline = std::move(h);
  }
  // Everything queued so far (non-blocking).
  std::vector<T> take() {
    std::lock_guard lk(state_->mu);
    std::vector<T> out(std::make_move_iterator(state_->queue.begin()),
                       std::make_move_iterator(state_->queue.end()));
    state_->queue.clear();
    return out;
  }
  // Waits until at least n samples are queued or the deadline passes; true if they are.
  bool wait_for_samples(std::size_t n, Clock::time_point deadline) {
    std::unique_lock lk(state_->mu);
    return state_->cv.wait_until(lk, deadline, [&] { return state_->queue.size() >= n; });
  }
  LivelinessStatus liveliness() const {
    std::lock_guard lk(state_->mu);
    return state_->liveliness;
  }
  bool wait_for_liveliness(const std::function<bool(const LivelinessStatus&)>& pred,
                           Clock::time_point deadline) {
    std::unique_lock lk(state_->mu);
    return state_->cv.wait_until(lk, deadline, [&] { return pred(state_->liveliness); });
  }
  DeadlineMissedStatus deadline_missed() const {
    std::lock_guard lk(state_->mu);
    return state_->deadline;
  }
  bool wait_for_deadline_missed(int32_t total, Clock::time_point deadline) {
    std::unique_lock lk(state_->mu);
    return state_->cv.wait_until(lk, deadline,
                                 [&] { return state_->deadline.total_count >= total; });
  }
  MatchStatus matched() const { return match_->status(); }
  bool wait_for_writers(int32_t n, Clock::time_point deadline) const {
    return match_->wait_for(n, deadline);
  }
  // The partitions of the matched writer `h` (from a MatchStatus, LivelinessStatus or
  // SampleInfo), e.g. to tell which station's air.K writer an event is about when one reader
  // reads several partitions. Remembered once known, so it still answers after the writer is
  // gone; nullopt while the vendor does not know it. Call it from an application thread, not
  // from a handler (Cyclone's lookup takes the reader's locks).
  std::optional<std::vector<std::string>> publication_partitions(const EndpointHandle& h) {
    {
      std::lock_guard lk(state_->mu);
      if (auto it = state_->partitions.find(h); it != state_->partitions.end()) return it->second;
    }
    auto found = impl_->publication_partitions(h);
    if (found) {
      std::lock_guard lk(state_->mu);
      state_->partitions.emplace(h, *found);
    }
    return found;
  }
  // Samples dropped because the queue was full (only without a handler).
  uint64_t queue_overflows() const {
    std::lock_guard lk(state_->mu);
    return state_->overflows;
  }
  const std::string& topic() const { return topic_; }
  explicit operator bool() const { return impl_ != nullptr; }

 private:
  friend class Participant;
  struct State {
    mutable std::mutex mu;
    std::condition_variable cv;
    DataHandler handler;
    std::function<void(const LivelinessStatus&)> on_liveliness;
    std::function<void(const MatchStatus&)> on_match;
    std::function<void(const DeadlineMissedStatus&)> on_deadline;
    std::deque<T> queue;
    std::size_t capacity = 1 << 20;
    uint64_t overflows = 0;
    LivelinessStatus liveliness;
    DeadlineMissedStatus deadline;
    std::map<EndpointHandle, std::vector<std::string>> partitions;
  };
  std::string topic_;
  std::shared_ptr<State> state_;
  std::shared_ptr<MatchState> match_;
  std::unique_ptr<detail::ReaderImpl> impl_;
};

class Participant {
 public:
  // Throws std::runtime_error (naming the vendor, domain and profile) when the participant
  // cannot be created; never falls back to vendor defaults. `scope`: whom it announces itself
  // to (services/bus/discovery_scope.hpp); tools keep the default, stations get a fixed index.
  // Cyclone: every participant of a domain in one process shares the first one's scope.
  static std::unique_ptr<Participant> create(
      Vendor vendor, int32_t domain_id, const NetworkProfile& profile = NetworkProfile::loopback(),
      const DiscoveryScope& scope = DiscoveryScope::tool());

  Vendor vendor() const { return impl_->vendor(); }
  int32_t domain_id() const { return impl_->domain_id(); }
  const NetworkProfile& profile() const { return impl_->profile(); }
  std::vector<std::string> announced_locators() const { return impl_->announced_locators(); }

  template <class T>
  Writer<T> writer(const std::string& topic, const Qos& qos) {
    Writer<T> w;
    w.topic_ = topic;
    w.match_ = std::make_shared<MatchState>();
    detail::WriterHandlers h;
    h.on_match = [m = w.match_](const MatchStatus& s) { m->update(s); };
    w.impl_ = detail::make_writer<T>(impl_, topic, qos, std::move(h));
    return w;
  }

  template <class T>
  Reader<T> reader(const std::string& topic, const Qos& qos,
                   typename Reader<T>::Handlers handlers = {}) {
    Reader<T> r;
    r.topic_ = topic;
    r.state_ = std::make_shared<typename Reader<T>::State>();
    r.state_->handler = std::move(handlers.on_data);
    r.state_->on_match = std::move(handlers.on_match);
    r.state_->on_liveliness = std::move(handlers.on_liveliness);
    r.state_->on_deadline = std::move(handlers.on_deadline_missed);
    r.match_ = std::make_shared<MatchState>();
    detail::ReaderHandlers h;
    h.on_sample = [st = r.state_](const void* p, const SampleInfo& info) {
      const T& sample = *static_cast<const T*>(p);
      std::unique_lock lk(st->mu);
      if (st->handler) {
        auto handler = st->handler;  // call outside the lock: handlers may take()
        lk.unlock();
        handler(sample, info);
        return;
      }
      if (st->queue.size() >= st->capacity) {
        st->queue.pop_front();
        ++st->overflows;
      }
      st->queue.push_back(sample);
      lk.unlock();
      st->cv.notify_all();
    };
    h.on_match = [m = r.match_, st = r.state_](const MatchStatus& s) {
      m->update(s);
      std::unique_lock lk(st->mu);
      auto cb = st->on_match;
      lk.unlock();
      if (cb) cb(s);
    };
    h.on_liveliness = [st = r.state_](const LivelinessStatus& s) {
      std::unique_lock lk(st->mu);
      st->liveliness = s;
      auto cb = st->on_liveliness;
      lk.unlock();
      st->cv.notify_all();
      if (cb) cb(s);
    };
    h.on_deadline_missed = [st = r.state_](const DeadlineMissedStatus& s) {
      std::unique_lock lk(st->mu);
      st->deadline = s;
      auto cb = st->on_deadline;
      lk.unlock();
      st->cv.notify_all();
      if (cb) cb(s);
    };
    r.impl_ = detail::make_reader<T>(impl_, topic, qos, std::move(h));
    return r;
  }

  // A writer of T's serialized form (services/bus/serialized.hpp).
  template <class T>
  SerializedWriter serialized_writer(const std::string& topic, const Qos& qos) {
    SerializedWriter w;
    w.topic_ = topic;
    w.match_ = std::make_shared<MatchState>();
    detail::WriterHandlers h;
    h.on_match = [m = w.match_](const MatchStatus& s) { m->update(s); };
    w.impl_ = detail::make_writer<T>(impl_, topic, qos, std::move(h));
    return w;
  }

  // A reader of T that hands every sample to `on_data` serialized, on the vendor's thread;
  // `on_match` (optional, same thread) is told of every match and unmatch of a writer.
  template <class T>
  SerializedReader serialized_reader(const std::string& topic, const Qos& qos,
                                     SerializedHandler on_data,
                                     std::function<void(const MatchStatus&)> on_match = {}) {
    SerializedReader r;
    r.topic_ = topic;
    r.match_ = std::make_shared<MatchState>();
    detail::ReaderHandlers h;
    h.on_serialized = std::move(on_data);
    h.on_match = [m = r.match_, cb = std::move(on_match)](const MatchStatus& s) {
      m->update(s);
      if (cb) cb(s);
    };
    r.impl_ = detail::make_reader<T>(impl_, topic, qos, std::move(h));
    return r;
  }

  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

 private:
  explicit Participant(std::shared_ptr<detail::ParticipantImpl> impl);
  // Shared with every writer and reader, so the vendor participant outlives its endpoints.
  std::shared_ptr<detail::ParticipantImpl> impl_;
};

}  // namespace ridanet::bus
