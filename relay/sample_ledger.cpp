#include "relay/sample_ledger.hpp"

namespace ridanet::relay {

SampleLedger::Outcome SampleLedger::on_sample(std::uint32_t sequence, TimeNs sample_time_ns,
                                              TimeNs arrival_ns, bool backfilled) {
  if (sequence >= copies_.size()) {
    copies_.resize(static_cast<std::size_t>(sequence) + 1, 0);
    time_.resize(static_cast<std::size_t>(sequence) + 1, 0);
  }
  std::uint8_t& came = copies_[sequence];
  const std::uint8_t kind = backfilled ? kBackfill : kLive;
  if (came != 0) {
    const bool first_of_kind = (came & kind) == 0;
    came |= kind;
    if (backfilled) {
      ++redundant_backfill_;
      return Outcome::redundant_backfill;
    }
    if (first_of_kind) {
      ++overtaken_live_;
      return Outcome::overtaken_live;
    }
    ++duplicates_;
    return Outcome::duplicate;
  }
  came = kind;
  time_[sequence] = sample_time_ns;
  ++delivered_count_;
  if (backfilled)
    ++backfill_count_;
  else
    latencies_ns_.push_back(arrival_ns - sample_time_ns);
  if (!highest_ || sequence > *highest_) highest_ = sequence;
  return Outcome::delivered;
}

SampleLedgerStats SampleLedger::stats() const {
  SampleLedgerStats s;
  s.known_sent = highest_ ? static_cast<std::uint64_t>(*highest_) + 1 : 0;
  s.delivered = delivered_count_;
  s.delivered_backfill = backfill_count_;
  s.missing = s.known_sent - delivered_count_;
  s.duplicates = duplicates_;
  s.redundant_backfill = redundant_backfill_;
  s.overtaken_live = overtaken_live_;
  s.latency = summarise_latency(latencies_ns_);
  return s;
}

bool SampleLedger::delivered(std::uint32_t sequence) const {
  return sequence < copies_.size() && copies_[sequence] != 0;
}

std::vector<SequenceRange> SampleLedger::missing_ranges(TimeNs older_than_ns,
                                                        std::size_t max_ranges) const {
  std::vector<SequenceRange> out;
  if (!highest_) return out;
  // A gap's age is that of the first sample delivered after it (its own time is unknown).
  constexpr std::int64_t kNone = -1;
  std::int64_t open = kNone;  // first sequence of the gap being walked
  for (std::uint32_t s = 0; s <= *highest_ && out.size() < max_ranges; ++s) {
    if (copies_[s] == 0) {
      if (open == kNone) open = s;
      continue;
    }
    if (open != kNone) {
      if (time_[s] < older_than_ns) out.push_back({static_cast<std::uint32_t>(open), s - 1});
      open = kNone;
    }
  }
  return out;
}

}  // namespace ridanet::relay
