#include "services/kit/run_follower.hpp"

#include <cstdlib>

#include "services/topics.hpp"

namespace ridanet::kit {

namespace {
// -1: not placed on a host (or a value that is not an index).
int host_from_environment() {
  const char* h = std::getenv("RIDANET_HOST_INDEX");
  if (!h || *h == '\0') return -1;
  char* end = nullptr;
  const long i = std::strtol(h, &end, 10);
  return *end == '\0' && i >= 0 && i < 256 ? static_cast<int>(i) : -1;
}
}  // namespace

RunFollower::RunFollower(bus::Participant& p, uint32_t run_id, std::function<void()> on_change)
    : run_id_(run_id), host_(host_from_environment()), on_change_(std::move(on_change)) {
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

ModelClock RunFollower::clock_of(const RunControl& rc) const {
  auto epoch = static_cast<int64_t>(rc.start_time_ns);
  if (host_ >= 0 && static_cast<std::size_t>(host_) < rc.host_epoch_shift_ns.size())
    epoch += rc.host_epoch_shift_ns[static_cast<std::size_t>(host_)];
  return ModelClock(epoch, rc.time_scale);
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
  return clock_of(*latest_);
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
    if (latest_ && latest_->state == RunState::RUN_RUNNING) return clock_of(*latest_);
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
