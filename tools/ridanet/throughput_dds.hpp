// `ridanet throughput --dds`: Digi's throughput test over a DDS string. Each seed is one
// `ridanet up` of this binary (relay processes in the current network namespace, as `up`
// launches them) with the BHA's synthetic source saturating (--saturate-packets: as many
// packets as the bytes take, written whenever the MCU queue has room) at --pace max; goodput
// from the surface's report: delivered packets x their octets x 8 / model time of the last
// delivery, as the virtual air's measure_serial_throughput computes it.
#pragma once

#include <cstdint>
#include <string>

#include "relay/scenario.hpp"
#include "relay/serial_throughput.hpp"

namespace ridanet::cli {

struct DdsThroughputOptions {
  std::string dds = "cyclonedds";  // cyclonedds | fastdds | mixed
  std::string firmware = "802.15.4";
  int api_mode = 1;
  bool host_waits_tx_status = false;
  int seeds = 1;
  std::uint64_t packets = 0;  // packets of the test
  int32_t domain = 0;
  // Model seconds a run may take before what is undelivered counts lost (a give-up bound,
  // not a measured figure).
  double duration_s = 60.0;
  std::string work_dir;  // run folders and logs, one per seed
};

// `s` as the scenario file can say it (the radio preset's payload limit: each relay fits it to
// the firmware). Throws Exit{1} (after saying which run and where its log is) when a run fails.
relay::ThroughputSummary measure_throughput_over_dds(const relay::Scenario& s,
                                                     const DdsThroughputOptions& o);

}  // namespace ridanet::cli
