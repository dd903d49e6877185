// What a relay string carries, measured in the virtual air (relay/virtual_air.hpp) with the MAC
// and the MCU <-> XBee serial link modelled (relay/xbee_serial.hpp):
//   - serial throughput, as Digi's throughput test measures it: a fixed amount of data pushed
//     into the BHA's UART as fast as flow control allows, goodput = bytes / time until the last
//     byte came out of the surface's UART;
//   - the sustained (loss-free) rate: the highest packet rate of the scenario's stream at which
//     every packet arrives, by bisection.
// Both are what the model does, not a bound: `ridanet linkbudget` prints the analytic bound
// beside the sustained rate.
#pragma once

#include <cstdint>
#include <vector>

#include "relay/scenario.hpp"
#include "relay/station_config.hpp"
#include "relay/virtual_air.hpp"

namespace ridanet::relay {

struct ThroughputRun {
  std::uint64_t seed = 1;
  std::uint64_t packets = 0;        // handed to the BHA's MCU
  std::uint64_t packet_octets = 0;  // RF payload octets of each packet
  std::uint64_t delivered_packets = 0;
  double elapsed_s = 0.0;    // first byte into the BHA's UART .. last byte out of the surface's
  double goodput_bps = 0.0;  // delivered payload bits / elapsed
  bool complete = false;     // every packet arrived
};

struct ThroughputSummary {
  std::vector<ThroughputRun> runs;
  double goodput_median_bps = 0.0;
  double goodput_min_bps = 0.0;
  double goodput_max_bps = 0.0;
  double elapsed_median_s = 0.0;
};

struct ThroughputOptions {
  std::uint64_t bytes = 100'000;  // Digi's test: 100 000 bytes
  int seeds = 1;                  // seeds 1..N (StationConfigOptions::seed)
  StationConfigOptions stations;  // route policy, serial settings
  double give_up_s = 600.0;       // model time after which a stuck run ends (complete = false)
};

// The scenario's string and packet format; fixed routes unless `options.stations.route` says
// otherwise (the XBee 802.15.4 firmware's fixed DH/DL).
ThroughputSummary measure_serial_throughput(const Scenario& s, const ThroughputOptions& options);
ThroughputRun measure_serial_throughput_once(const Scenario& s, const ThroughputOptions& options,
                                             std::uint64_t seed);

struct SustainedRateOptions {
  StationConfigOptions stations;
  double source_s = 10.0;  // each trial's source duration (model time)
  double drain_s = 5.0;
  int steps = 9;                   // bisection steps
  std::optional<LoadTiming> load;  // source timing (default: ideal periodic)
};

struct SustainedRate {
  double packets_per_s = 0.0;   // highest rate tried with every packet delivered
  double payload_bps = 0.0;     // ... as RF payload bits per second
  double sample_rate_hz = 0.0;  // ... as the IMU sample rate (samples per packet x packets/s)
};

// Bisection between 0 and the UART's frame rate (it cannot carry more) on the stream's packet
// rate; a trial passes when every packet sent is delivered.
SustainedRate find_sustained_rate(const Scenario& s, const SustainedRateOptions& options);

}  // namespace ridanet::relay
