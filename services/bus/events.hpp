// Status events a writer or reader reports, vendor-neutral.
#pragma once

#include <array>
#include <compare>
#include <cstdint>

namespace ridanet::bus {

// The remote endpoint an event or a sample is about, opaque to bus users: Cyclone's 64-bit
// instance handle or Fast's 16-octet GUID. Equal handles are the same endpoint of the same
// participant; all zero is nil. A restarted station's writer has a new handle.
struct EndpointHandle {
  std::array<uint8_t, 16> value{};
  bool nil() const {
    for (auto b : value)
      if (b != 0) return false;
    return true;
  }
  friend auto operator<=>(const EndpointHandle&, const EndpointHandle&) = default;
};

// Publication/subscription matched: how many remote endpoints match now, and which one the
// change was about (the reader's last publication, the writer's last subscription).
struct MatchStatus {
  int32_t current_count = 0;
  int32_t current_count_change = 0;
  int32_t total_count = 0;
  EndpointHandle last_handle;
};

// Reader side: writers alive / not alive under the liveliness lease, and the writer whose
// liveliness changed last (alive_count_change > 0: it became alive; < 0: it was alive and is
// not any more, lost or unmatched).
struct LivelinessStatus {
  int32_t alive_count = 0;
  int32_t not_alive_count = 0;
  int32_t alive_count_change = 0;
  int32_t not_alive_count_change = 0;
  EndpointHandle last_publication_handle;
};

// Reader side: the requested deadline passed without a sample (per instance).
struct DeadlineMissedStatus {
  int32_t total_count = 0;
  int32_t total_count_change = 0;
};

struct SampleInfo {
  int64_t source_timestamp_ns = 0;    // writer's clock (CLOCK_REALTIME, as DDS stamps it)
  EndpointHandle publication_handle;  // the writer that wrote it
};

}  // namespace ridanet::bus
