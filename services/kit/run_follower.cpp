#include "services/kit/run_follower.hpp"

#include "services/topics.hpp"

namespace ridanet::kit {

RunFollower::RunFollower(bus::Participant& p, uint32_t run_id, std::function<void()> on_change)
    : run_id_(run_id), on_change_(std::move(on_change)) {
  bus::Reader<RunControl>::Handlers h;
  h.on_data = [this](const RunControl& c, const bus::SampleInfo&) {
    if (c.run_id != run_id_) return;
    {
      std::lock_guard lk(mu_);
      latest_ = c;
    }
    cv_.notify_all();
    if (on_change_) on_change_();
  };
  reader_ = p.reader<RunControl>(topics::kRunControl, topics::run_control_qos(), std::move(h));
}

std::optional<RunControl> RunFollower::latest() const {
  std::lock_guard lk(mu_);
  return latest_;
}

bool RunFollower::stopping() const {
  std::lock_guard lk(mu_);
  return latest_ && latest_->state == RunState::RUN_STOPPING;
}

bool RunFollower::launcher_gone() const {
  const auto m = reader_.matched();
  return m.total_count > 0 && m.current_count == 0;
}

std::optional<ModelClock> RunFollower::clock() const {
  std::lock_guard lk(mu_);
  if (!latest_ || latest_->state != RunState::RUN_RUNNING) return std::nullopt;
  return ModelClock(static_cast<int64_t>(latest_->start_time_ns), latest_->time_scale);
}

std::optional<ModelClock> RunFollower::wait_for_start(const std::atomic<bool>& stop,
                                                      std::chrono::nanoseconds idle_period,
                                                      const std::function<void()>& idle) {
  for (;;) {
    if (idle) idle();
    std::unique_lock lk(mu_);
    cv_.wait_for(lk, idle_period, [&] {
      return stop.load() || (latest_ && latest_->state != RunState::RUN_WAITING);
    });
    if (stop) return std::nullopt;
    if (latest_ && latest_->state == RunState::RUN_STOPPING) return std::nullopt;
    if (latest_ && latest_->state == RunState::RUN_RUNNING)
      return ModelClock(static_cast<int64_t>(latest_->start_time_ns), latest_->time_scale);
  }
}

bool RunFollower::sleep_until(int64_t until_mono_ns, const std::atomic<bool>& stop) {
  std::unique_lock lk(mu_);
  const auto deadline =
      std::chrono::steady_clock::time_point(std::chrono::nanoseconds(until_mono_ns));
  return cv_.wait_until(lk, deadline, [&] {
    return stop.load() || (latest_ && latest_->state == RunState::RUN_STOPPING);
  });
}

void RunFollower::notify() {
  { std::lock_guard lk(mu_); }
  cv_.notify_all();
}

}  // namespace ridanet::kit
