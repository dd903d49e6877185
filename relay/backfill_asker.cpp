#include "relay/backfill_asker.hpp"

#include <algorithm>
#include <cstdlib>

namespace ridanet::relay {
namespace {

constexpr TimeNs kNoDeadline = std::numeric_limits<TimeNs>::max();

bool covers(const SequenceRange& outer, const SequenceRange& inner) {
  return outer.first <= inner.first && inner.last <= outer.last;
}

}  // namespace

TimeNs initial_backfill_rto_ns(std::size_t hops, TimeNs per_hop_ns, TimeNs min_rto_ns,
                               TimeNs max_rto_ns) {
  const TimeNs both_ways = 2 * static_cast<TimeNs>(hops) * per_hop_ns;
  return std::clamp(both_ways, min_rto_ns, max_rto_ns);
}

BackfillAsker::BackfillAsker(BackfillAskerParams p)
    : p_(p), rto_ns_(std::clamp(p.initial_rto_ns, p.min_rto_ns, p.max_rto_ns)) {}

TimeNs BackfillAsker::deadline_ns(const Outstanding& o) const {
  // Exponential backoff (RFC 6298 section 5.5): each further attempt waits twice as long.
  TimeNs wait = rto_ns_;
  for (unsigned a = 1; a < o.attempt && wait < p_.max_rto_ns; ++a) wait *= 2;
  return std::max(o.asked_ns, o.progress_ns) + std::min(wait, p_.max_rto_ns);
}

void BackfillAsker::measure(TimeNs rtt_ns) {
  // RFC 6298 section 2.2 and 2.3, alpha = 1/8, beta = 1/4, K = 4.
  if (!srtt_ns_) {
    srtt_ns_ = rtt_ns;
    rttvar_ns_ = rtt_ns / 2;
  } else {
    rttvar_ns_ = (3 * rttvar_ns_ + std::llabs(*srtt_ns_ - rtt_ns)) / 4;
    srtt_ns_ = (7 * *srtt_ns_ + rtt_ns) / 8;
  }
  ++rtt_samples_;
  rto_ns_ = std::clamp(*srtt_ns_ + 4 * rttvar_ns_, p_.min_rto_ns, p_.max_rto_ns);
}

void BackfillAsker::on_backfilled(std::uint32_t sequence, TimeNs arrival_ns) {
  for (auto& o : outstanding_) {
    if (sequence < o.range.first || sequence > o.range.last) continue;
    if (!o.measured && o.attempt == 1 && arrival_ns >= o.asked_ns) measure(arrival_ns - o.asked_ns);
    o.measured = true;
    o.progress_ns = std::max(o.progress_ns, arrival_ns);
  }
}

std::vector<BackfillAsk> BackfillAsker::due(TimeNs now_ns, const SampleLedger& ledger) {
  // Requests whose samples have all come are done.
  std::erase_if(outstanding_, [&](const Outstanding& o) {
    for (auto s = o.range.first;; ++s) {
      if (!ledger.delivered(s)) return false;
      if (s == o.range.last) return true;
    }
  });
  std::vector<BackfillAsk> out;
  std::vector<Outstanding> asked_now;
  std::vector<bool> superseded(outstanding_.size(), false);
  for (const auto& r : ledger.missing_ranges(now_ns - p_.after_ns, p_.max_ranges)) {
    // The latest request covering the range decides (a range that shrank as re-sent samples
    // came in is covered by the request for the whole of it).
    std::optional<std::size_t> by;
    for (std::size_t i = 0; i < outstanding_.size(); ++i)
      if (covers(outstanding_[i].range, r) &&
          (!by || outstanding_[i].asked_ns > outstanding_[*by].asked_ns))
        by = i;
    unsigned attempt = 1;
    if (by) {
      if (now_ns < deadline_ns(outstanding_[*by])) continue;
      attempt = outstanding_[*by].attempt + 1;
      superseded[*by] = true;
      ++reasks_;
    }
    ++asks_;
    out.push_back({r, attempt});
    asked_now.push_back({r, now_ns, now_ns, attempt, false});
  }
  std::vector<Outstanding> kept;
  for (std::size_t i = 0; i < outstanding_.size(); ++i) {
    if (superseded[i]) continue;
    kept.push_back(outstanding_[i]);
    // Due but not among the ranges searched (more old gaps than max_ranges): its timeout
    // starts again, so the caller is not woken for it at every instant.
    if (deadline_ns(kept.back()) <= now_ns) kept.back().progress_ns = now_ns;
  }
  kept.insert(kept.end(), asked_now.begin(), asked_now.end());
  outstanding_ = std::move(kept);
  return out;
}

TimeNs BackfillAsker::next_reask_ns() const {
  TimeNs t = kNoDeadline;
  for (const auto& o : outstanding_) t = std::min(t, deadline_ns(o));
  return t;
}

}  // namespace ridanet::relay
