// `ridanet up --air virtual`: the same string, seeds and stream as a DDS run, in the in-process
// virtual air (relay/virtual_air.hpp: every frame known the instant it is sent, one clock).
// It is the model's own answer, against which a DDS run is judged, and it runs faster than real
// time. Its counters go through the same wire mapping as the DDS stations' reports, so the
// summary has the same keys.
#pragma once

#include <cstdint>
#include <vector>

#include "relay/scenario.hpp"
#include "ridanet/types.hpp"

namespace ridanet::cli {

struct VirtualRunOptions {
  double duration_s = 30.0;  // model seconds the source sends for (the run stops there)
  uint64_t seed = 1;
  std::size_t queue = 32;
  bool fixed_routes = false;
  std::string firmware = "802.15.4";
  int api_mode = 1;
  uint64_t saturate_packets = 0;  // the throughput test's packets (0: the stream's schedule)
  bool host_waits_tx_status = false;
};

struct VirtualRunResult {
  std::vector<StreamStats> streams;
  std::vector<StationStats> stations;
  double model_time_s = 0.0;
  double wall_time_s = 0.0;
};

VirtualRunResult run_virtual_air(const relay::Scenario& s, const VirtualRunOptions& o);

}  // namespace ridanet::cli
