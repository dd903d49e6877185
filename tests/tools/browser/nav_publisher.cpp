// A stand-in navigator and motor for the monitor's browser test and benchmark, until the real
// ones publish: surface/nav_state at --rate-hz with a known attitude (roll and pitch fixed,
// azimuth ramping 1 deg/s, sigmas shrinking), modes cycling through the phases of an R-IDA run,
// surface/motor_status with one rejected command after --reject-after-s, and a survey
// station each second on surface/survey. Runs for
// --duration seconds (or until SIGTERM). Prints nothing the test relies on.
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <thread>

#include "services/bus/participant.hpp"
#include "services/topics.hpp"

using namespace ridanet;
using namespace std::chrono;

namespace {

volatile sig_atomic_t g_stop = 0;
extern "C" void on_stop(int) {
  g_stop = 1;
}

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

NavMode mode_at(double t_s) {
  if (t_s < 3.0) return NavMode::NAV_ALIGNING;
  const double phase = std::fmod(t_s - 3.0, 12.0);
  if (phase < 6.0) return NavMode::NAV_NAVIGATING;
  if (phase < 8.0) return NavMode::NAV_ZUPT;
  return NavMode::NAV_RIDA;
}

}  // namespace

int main(int argc, char** argv) {
  double rate_hz = 10.0, duration_s = 60.0, reject_after_s = 5.0;
  int domain = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const double v = std::atof(argv[i + 1]);
    if (k == "--rate-hz")
      rate_hz = v;
    else if (k == "--duration")
      duration_s = v;
    else if (k == "--reject-after-s")
      reject_after_s = v;
    else if (k == "--domain")
      domain = static_cast<int>(v);
    else {
      std::fprintf(stderr, "nav_publisher: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  signal(SIGTERM, on_stop);
  signal(SIGINT, on_stop);
  auto p = bus::Participant::create(bus::Vendor::cyclonedds, domain);
  auto nav = p->writer<NavState>(topics::kNavState, topics::nav_state_qos());
  auto motor = p->writer<MotorStatus>("surface/motor_status", topics::command_qos());
  auto survey = p->writer<SurveyStation>(topics::kSurvey, topics::survey_qos());
  // A build-and-hold well for the trajectory view: a station every 30 m, 3 deg/30 m build to
  // 60 deg at azimuth 45 deg, positions by the balanced-tangential sums (close enough for a
  // picture; the real navigator uses minimum curvature).
  SurveyStation st{};
  st.well_id = 1;
  const auto start = steady_clock::now();
  const auto period = duration_cast<steady_clock::duration>(duration<double>(1.0 / rate_hz));
  auto next = start;
  bool rejected = false;
  uint64_t n = 0;
  while (!g_stop) {
    const double t = duration<double>(steady_clock::now() - start).count();
    if (t >= duration_s) break;
    NavState s;
    s.capsule_id = 1;
    s.time_ns = static_cast<uint64_t>(t * 1e9);
    s.mode = mode_at(t);
    s.roll_rad = 12.5 * kRadPerDeg;
    s.pitch_rad = -3.25 * kRadPerDeg;
    s.azimuth_rad = std::fmod(45.0 + 1.0 * t, 360.0) * kRadPerDeg;
    s.sigma_roll_rad = (0.05 + 0.5 * std::exp(-t / 10.0)) * kRadPerDeg;
    s.sigma_pitch_rad = (0.05 + 0.5 * std::exp(-t / 10.0)) * kRadPerDeg;
    s.sigma_azimuth_rad = (0.3 + 3.0 * std::exp(-t / 20.0)) * kRadPerDeg;
    nav.write(s);
    if (n % static_cast<uint64_t>(std::max(1.0, rate_hz)) == 0) {
      MotorStatus m;
      m.motor_id = 1;
      m.time_ns = s.time_ns;
      m.mode = s.mode == NavMode::NAV_RIDA ? MotorMode::MOTOR_CONSTANT_RATE : MotorMode::MOTOR_STOP;
      m.rate_radps = m.mode == MotorMode::MOTOR_CONSTANT_RATE ? 10.0 * kRadPerDeg : 0.0;
      m.accepted = 1;
      m.last_command_id = 1;
      m.last_verdict = MotorVerdict::VERDICT_ACCEPTED;
      if (t >= reject_after_s && !rejected) rejected = true;
      if (rejected) {
        m.last_command_id = 2;
        m.last_verdict = MotorVerdict::VERDICT_REJECTED_AUTH;
        m.rejected_auth = 1;
      }
      motor.write(m);
      st.md_m = 30.0 * st.station_index;
      const double inc0 = st.inc_rad;
      st.inc_rad = std::min(60.0, 3.0 * st.station_index) * kRadPerDeg;
      st.azi_rad = 45.0 * kRadPerDeg;
      if (st.station_index > 0) {
        st.tvd_m += 15.0 * (std::cos(inc0) + std::cos(st.inc_rad));
        const double h = 15.0 * (std::sin(inc0) + std::sin(st.inc_rad));
        st.north_m += h * std::cos(st.azi_rad);
        st.east_m += h * std::sin(st.azi_rad);
      }
      st.sigma_inc_rad = 0.1 * kRadPerDeg;
      st.sigma_azi_rad = s.sigma_azimuth_rad;
      survey.write(st);
      ++st.station_index;
    }
    ++n;
    next += period;
    std::this_thread::sleep_until(next);  // pacing the publisher, not synchronising a test
  }
  return 0;
}
