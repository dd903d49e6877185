// The surface's ledger of one capsule's samples, by sample sequence number, from what the
// packets say alone (the surface does not know the source's schedule). A sequence below the
// highest one delivered and not delivered itself is missing; the first copy of a sequence is
// delivered, later live copies are duplicates; copies that came as backfill (re-sent from the
// capsule's log) are counted apart, and a re-sent copy of a sample already delivered (an answer
// to a request asked again, or to a gap the live copy filled meanwhile) is redundant, not a
// duplicate: it was asked for, and is not delivered again. The mirror of that race is counted
// apart too: the first live copy of a sample whose backfill came first (a relay held the packet
// longer than the gap's age that triggers a request: a stalled controller whose radio had ACKed
// it) is overtaken, not a duplicate — the string carried it once, the surface asked for it once
// more because it was late, and it is not delivered again either. A duplicate is what the string
// itself delivered twice (a lost MAC ACK and a retry that got through again). So here sent (as
// the surface can know it: highest + 1) = delivered + missing by construction — a sanity line;
// proof of delivery is `ridanet verify` against the capsule's own log.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "relay/phy_constants.hpp"
#include "relay/stream_accounting.hpp"

namespace ridanet::relay {

struct SequenceRange {
  std::uint32_t first = 0;
  std::uint32_t last = 0;  // inclusive
  [[nodiscard]] std::uint64_t size() const { return static_cast<std::uint64_t>(last) - first + 1; }
};

struct SampleLedgerStats {
  std::uint64_t known_sent = 0;  // highest delivered + 1
  std::uint64_t delivered = 0;   // first copies, live or backfilled
  std::uint64_t delivered_backfill = 0;
  std::uint64_t missing = 0;
  std::uint64_t duplicates = 0;          // live copies of a sample already delivered live
  std::uint64_t redundant_backfill = 0;  // re-sent copies of a sample already delivered
  std::uint64_t overtaken_live = 0;      // first live copies of a sample backfilled before
  // Sample time -> surface arrival, live first copies only, both in model time: never negative
  // since the BHA puts a packet into the radio no earlier than its last sample's time
  // (services/relay_station/timed_packets.hpp); a string behind the wall clock has its lag on
  // top (the summary's run.max_lag_s), which this does not contain.
  LatencySummary latency;
};

class SampleLedger {
 public:
  enum class Outcome { delivered, duplicate, redundant_backfill, overtaken_live };
  Outcome on_sample(std::uint32_t sequence, TimeNs sample_time_ns, TimeNs arrival_ns,
                    bool backfilled);

  [[nodiscard]] SampleLedgerStats stats() const;
  [[nodiscard]] bool delivered(std::uint32_t sequence) const;
  // The missing ranges whose samples are older than `older_than_ns` (sample time) — those a
  // backfill request may ask for — at most `max_ranges` of them, oldest first.
  [[nodiscard]] std::vector<SequenceRange> missing_ranges(TimeNs older_than_ns,
                                                          std::size_t max_ranges) const;
  [[nodiscard]] std::optional<std::uint32_t> highest() const { return highest_; }

 private:
  // Per sequence: which copies came (kLive, kBackfill bits); 0 none yet.
  static constexpr std::uint8_t kLive = 1;
  static constexpr std::uint8_t kBackfill = 2;
  std::vector<std::uint8_t> copies_;  // index = sequence
  std::vector<TimeNs> time_;          // sample time, when known (delivered), else estimated
  std::optional<std::uint32_t> highest_;
  std::uint64_t delivered_count_ = 0;
  std::uint64_t backfill_count_ = 0;
  std::uint64_t duplicates_ = 0;
  std::uint64_t redundant_backfill_ = 0;
  std::uint64_t overtaken_live_ = 0;
  std::vector<TimeNs> latencies_ns_;
};

}  // namespace ridanet::relay
