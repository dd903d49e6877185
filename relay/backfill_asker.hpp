// When the surface asks the capsule for a gap again (backfill). A request, or its answer, can be
// lost on the radio like any packet; a range asked for and not answered is asked again once a
// retransmission timeout has passed since the request or since the last re-sent sample of it
// arrived (an answer in progress is never interrupted). The timeout follows the string's own
// round trip as RFC 6298 computes TCP's: SRTT and RTTVAR from measured request -> first answer
// times (Karn's rule: only ranges asked once are measured), RTO = SRTT + 4 RTTVAR, doubled on
// each further re-ask of a range, within [floor, cap]; before the first measurement it is the
// hop count's worth of the per-hop budget, both ways, at least the floor.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "relay/phy_constants.hpp"
#include "relay/sample_ledger.hpp"

namespace ridanet::relay {

// RFC 6298 section 2.4: "Whenever RTO is computed, if it is less than 1 second, then the RTO
// SHOULD be rounded up to 1 second"; section 2.5: "A maximum value MAY be placed on RTO provided
// it is at least 60 seconds."
inline constexpr TimeNs kBackfillMinRto_ns = 1'000'000'000;
inline constexpr TimeNs kBackfillMaxRto_ns = 60'000'000'000;

struct BackfillAskerParams {
  TimeNs after_ns = 5'000'000'000;  // a gap is asked for once the samples after it are this old
  std::size_t max_ranges = 4;       // ranges asked for per search
  TimeNs initial_rto_ns = kBackfillMinRto_ns;
  TimeNs min_rto_ns = kBackfillMinRto_ns;
  TimeNs max_rto_ns = kBackfillMaxRto_ns;
};

// Before any round trip is measured: down and up `hops` hops at `per_hop_ns` each, clamped.
[[nodiscard]] TimeNs initial_backfill_rto_ns(std::size_t hops, TimeNs per_hop_ns,
                                             TimeNs min_rto_ns = kBackfillMinRto_ns,
                                             TimeNs max_rto_ns = kBackfillMaxRto_ns);

struct BackfillAsk {
  SequenceRange range;
  unsigned attempt = 1;  // 1 = first request for these samples
};

class BackfillAsker {
 public:
  explicit BackfillAsker(BackfillAskerParams p);

  // The requests to send at `now_ns`: new gaps old enough, and ranges whose timeout ran out.
  [[nodiscard]] std::vector<BackfillAsk> due(TimeNs now_ns, const SampleLedger& ledger);
  // A re-sent sample arrived (first copy or not): progress on its request, a round trip sample.
  void on_backfilled(std::uint32_t sequence, TimeNs arrival_ns);
  // The earliest instant an outstanding request may be asked again (the max of TimeNs,
  // relay::kNever: none).
  [[nodiscard]] TimeNs next_reask_ns() const;

  [[nodiscard]] TimeNs rto_ns() const { return rto_ns_; }
  [[nodiscard]] std::optional<TimeNs> srtt_ns() const { return srtt_ns_; }
  [[nodiscard]] std::uint64_t asks() const { return asks_; }
  [[nodiscard]] std::uint64_t reasks() const { return reasks_; }
  [[nodiscard]] std::uint64_t rtt_samples() const { return rtt_samples_; }

 private:
  struct Outstanding {
    SequenceRange range;
    TimeNs asked_ns = 0;
    TimeNs progress_ns = 0;  // last re-sent sample of the range, or asked_ns
    unsigned attempt = 1;
    bool measured = false;
  };
  [[nodiscard]] TimeNs deadline_ns(const Outstanding& o) const;
  void measure(TimeNs rtt_ns);

  BackfillAskerParams p_;
  std::vector<Outstanding> outstanding_;
  TimeNs rto_ns_;
  std::optional<TimeNs> srtt_ns_;
  TimeNs rttvar_ns_ = 0;
  std::uint64_t asks_ = 0, reasks_ = 0, rtt_samples_ = 0;
};

}  // namespace ridanet::relay
