#include "services/kit/service_run.hpp"

#include <stdexcept>

namespace ridanet::kit {

void add_service_options(CLI::App& app, ServiceOptions& o) {
  app.add_option("--dds", o.dds, "cyclonedds|fastdds")->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id")->capture_default_str();
  app.add_option("--run-id", o.run_id, "Run id to obey in sim/run_control")->capture_default_str();
  app.add_option("--autostart-after-s", o.autostart_after_s,
                 "Start without a launcher after this many seconds");
  add_network_options(app, o.network);
  app.add_option("--time-scale", o.time_scale, "With --autostart-after-s: model s per real s")
      ->capture_default_str();
  app.add_option("--duration", o.duration_s,
                 "With --autostart-after-s: run length in model s (0: until stopped)")
      ->capture_default_str();
}

ServiceRun::ServiceRun(std::string name) : name_(std::move(name)) {}

void ServiceRun::start(const ServiceOptions& o) {
  opt_ = o;
  const auto vendor = bus::parse_vendor(o.dds);
  if (!vendor) throw std::invalid_argument("--dds '" + o.dds + "': use cyclonedds or fastdds");
  participant_ = bus::Participant::create(*vendor, o.domain, load_network_profile(o.network));
  follower_ = std::make_unique<RunFollower>(*participant_, o.run_id, [this] { wake(); });
  signals_.on_stop([this](int) { request_stop(); });
}

std::optional<ModelClock> ServiceRun::wait_for_start(const std::function<void()>& idle) {
  if (opt_.autostart_after_s >= 0.0) {
    const auto c = autostart_clock(opt_.autostart_after_s, opt_.time_scale);
    if (opt_.duration_s > 0)
      end_mono_ns_ = c.monotonic_for(static_cast<int64_t>(opt_.duration_s * 1e9));
    return c;
  }
  return follower_->wait_for_start(stop_, std::chrono::milliseconds(200), idle);
}

bool ServiceRun::stopping() const {
  return stop_ || follower_->stopping() || monotonic_ns() >= end_mono_ns_;
}

bool ServiceRun::sleep_until(int64_t mono_ns) {
  std::unique_lock lk(mu_);
  const auto deadline = std::chrono::steady_clock::time_point(
      std::chrono::nanoseconds(std::min(mono_ns, end_mono_ns_)));
  const bool r = cv_.wait_until(lk, deadline, [&] { return woken_ || stop_.load(); });
  woken_ = false;
  return r;
}

void ServiceRun::wake() {
  {
    std::lock_guard lk(mu_);
    woken_ = true;
  }
  cv_.notify_all();
}

void ServiceRun::request_stop() {
  stop_ = true;
  wake();
  if (follower_) follower_->notify();
}

}  // namespace ridanet::kit
