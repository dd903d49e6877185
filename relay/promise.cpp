#include "relay/promise.hpp"

#include "relay/mac_frame.hpp"

namespace ridanet::relay {
namespace {

constexpr TimeNs kNeverNs = INT64_MAX;
constexpr std::uint16_t kBroadcast = 0xFFFF;

// An ACK ends a frame of its own; its next frame may follow after a CCA and the turnaround.
constexpr TimeNs kAfterAck_ns = phy::airtime_ns(mac::kAckMpduOctets) + kSubmitLookahead_ns;

// As Station::addressed_here judges a data frame: its 16-bit destination (after FC 2, sequence
// 1, destination PAN 2) is the address or broadcast; anything else (other address modes, runts)
// counts as addressed to it.
bool addressed_to(std::span<const std::uint8_t> psdu, std::uint16_t address) {
  if (psdu.size() < 7) return true;
  const unsigned dst_mode = (psdu[1] >> 2) & 0x3u;
  if (dst_mode != static_cast<unsigned>(MacAddressMode::short16)) return true;
  const auto dst = static_cast<std::uint16_t>(psdu[5] | (psdu[6] << 8));
  return dst == address || dst == kBroadcast;
}

// What its inputs release (not DigiMesh): the earliest end of a data frame a neighbour can
// address to it, up from below or down from above, and the soonest data frame each releases
// (a forwarding delay after it; an ACK ending its own frame in the MAC may release one sooner).
struct Released {
  TimeNs end_up, end_down, data_up, data_down;
};
Released released_by(const PromiseShape& s, const PromiseInputs& in) {
  Released r;
  r.end_up = saturating_add(in.uplink_in_ns, s.min_data_ns);
  r.end_down = saturating_add(in.downlink_in_ns, s.min_data_ns);
  r.data_up = saturating_add(r.end_up, s.forward_ns);
  r.data_down = saturating_add(r.end_down, s.forward_ns);
  if (s.in_flight) {
    const TimeNs after_ack = saturating_add(in.any_in_ns, kAfterAck_ns);
    r.data_up = std::min(r.data_up, after_ack);
    r.data_down = std::min(r.data_down, after_ack);
  }
  return r;
}

}  // namespace

Promise promise_of(const PromiseShape& s, const PromiseInputs& in) {
  if (s.digimesh) {
    const TimeNs rx_any = saturating_add(in.any_in_ns, s.min_data_ns + kReactionLookahead_ns);
    TimeNs bound = std::min({s.own.any_ns, s.own.uplink_ns, s.own.downlink_ns, rx_any});
    if (s.in_flight) bound = std::min(bound, saturating_add(in.any_in_ns, kAfterAck_ns));
    return Promise{bound, bound, bound};
  }
  // A data frame addressed to it: its ACK follows a turnaround after the frame's end, what it
  // forwards a forwarding delay after it.
  const Released r = released_by(s, in);
  Promise p;
  p.uplink_ns = std::min(s.own.uplink_ns, r.data_up);
  p.downlink_ns = std::min(s.own.downlink_ns, r.data_down);
  const TimeNs ack = std::min({s.own.any_ns, saturating_add(r.end_up, kReactionLookahead_ns),
                               saturating_add(r.end_down, kReactionLookahead_ns)});
  p.any_ns = std::min({p.uplink_ns, p.downlink_ns, ack});
  return p;
}

Promise reaction_to(const PromiseShape& s, TimeNs end_ns, std::span<const std::uint8_t> psdu) {
  if (psdu.size() <= mac::kAckMpduOctets) {
    if (!s.in_flight) return {kNeverNs, kNeverNs, kNeverNs};
    const TimeNs t = end_ns + kSubmitLookahead_ns;
    return {t, t, t};
  }
  if (!addressed_to(psdu, s.address)) return {kNeverNs, kNeverNs, kNeverNs};
  const TimeNs data = end_ns + s.forward_ns;
  return {std::min(data, end_ns + kReactionLookahead_ns), data, data};
}

Promise others_of(const PromiseShape& s, const PromiseInputs& in, const Promise& promise) {
  Promise p = promise;
  if (s.digimesh) return p;
  const Released r = released_by(s, in);
  if (s.uplink_hop >= 0)
    p.uplink_ns = std::min(s.own.uplink_ns, saturating_add(r.data_up, s.reroute_ns));
  if (s.downlink_hop >= 0)
    p.downlink_ns = std::min(s.own.downlink_ns, saturating_add(r.data_down, s.reroute_ns));
  return p;
}

Promise others_of_reaction(const PromiseShape& s, const Promise& reaction) {
  Promise p = reaction;
  if (s.digimesh) return p;
  if (s.uplink_hop >= 0) p.uplink_ns = saturating_add(p.uplink_ns, s.reroute_ns);
  if (s.downlink_hop >= 0) p.downlink_ns = saturating_add(p.downlink_ns, s.reroute_ns);
  return p;
}

Promise others_reaction_to(const PromiseShape& s, TimeNs end_ns,
                           std::span<const std::uint8_t> psdu) {
  return others_of_reaction(s, reaction_to(s, end_ns, psdu));
}

}  // namespace ridanet::relay
