#include "relay/sample_ledger.hpp"

namespace ridanet::relay {

SampleLedger::Outcome SampleLedger::on_sample(std::uint32_t sequence, TimeNs sample_time_ns,
                                              TimeNs arrival_ns, bool backfilled) {
  if (sequence >= delivered_.size()) {
    delivered_.resize(static_cast<std::size_t>(sequence) + 1, false);
    time_.resize(static_cast<std::size_t>(sequence) + 1, 0);
  }
  if (delivered_[sequence]) {
    if (backfilled) {
      ++redundant_backfill_;
      return Outcome::redundant_backfill;
    }
    ++duplicates_;
    return Outcome::duplicate;
  }
  delivered_[sequence] = true;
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
  s.latency = summarise_latency(latencies_ns_);
  return s;
}

bool SampleLedger::delivered(std::uint32_t sequence) const {
  return sequence < delivered_.size() && delivered_[sequence];
}

std::vector<SequenceRange> SampleLedger::missing_ranges(TimeNs older_than_ns,
                                                        std::size_t max_ranges) const {
  std::vector<SequenceRange> out;
  if (!highest_) return out;
  // A gap's age is that of the first sample delivered after it (its own time is unknown).
  constexpr std::int64_t kNone = -1;
  std::int64_t open = kNone;  // first sequence of the gap being walked
  for (std::uint32_t s = 0; s <= *highest_ && out.size() < max_ranges; ++s) {
    if (!delivered_[s]) {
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
