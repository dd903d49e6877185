// Conservative synchronisation of stations that run apart (over DDS): what a station promises
// its neighbours about its own future transmissions, and what it needs from theirs. A station
// decides about model time t only once every neighbour has promised to start no frame before
// t (Chandy-Misra-Bryant null messages; the lookahead is the radio's own reaction time). See
// docs/station.md, "Conservative synchronisation", for the derivation and the deadlock argument.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>

#include "relay/phy_constants.hpp"

namespace ridanet::relay {

// Lower bounds (model ns) on the start of the next frame a station transmits that it has not
// published yet; kNever-like values (INT64_MAX) mean never.
struct Promise {
  TimeNs any_ns = 0;       // any PPDU: data or ACK
  TimeNs uplink_ns = 0;    // an uplink data frame (towards the surface)
  TimeNs downlink_ns = 0;  // a downlink data frame (towards the BHA)
  friend bool operator==(const Promise&, const Promise&) = default;
};

// What a station knows of its inputs when it computes its promise.
struct PromiseInputs {
  // Earliest start of an uplink data frame any neighbour below it (lower index) may still
  // send, and of a downlink data frame from any neighbour above it: only these can be
  // addressed to it (direction is the sign of the index difference, relay/station.cpp).
  TimeNs uplink_in_ns = 0;
  TimeNs downlink_in_ns = 0;
  // Earliest start of any frame a neighbour may still send (an awaited ACK included).
  TimeNs any_in_ns = 0;
  // Earliest model time the application above the radio may hand in a payload, per direction.
  TimeNs submit_uplink_ns = 0;
  TimeNs submit_downlink_ns = 0;
};

// The ACK a station's data frame awaits, and what it would do once that ACK is decoded
// (docs/station.md, "The ACK a neighbour can vouch for"). Whether an ACK is decoded is known
// to its addressee alone in general (its SINR, its receiver lock, its draw); but an ACK that
// no other frame overlaps at the addressee, received strong enough that the O-QPSK bit error
// rate is exactly zero (kCertainAckSinr), is decoded with no draw at all. A neighbour that
// holds that ACK, and knows every neighbour of the addressee stayed silent through it, knows
// the outcome as well as the addressee: it derives the addressee's promise after the ACK
// without being told.
struct AckExpectation {
  int from = -1;        // the station the ACK comes from (its hop); -1: none awaited
  TimeNs start_ns = 0;  // its start: a turnaround after the data frame's end
  std::uint8_t sequence = 0;
  int channel = 0;
  // The weakest transmit power at which that ACK, overlapped by nothing, is decoded for sure.
  double min_tx_power_dbm = 0.0;
  Promise own{INT64_MAX, INT64_MAX, INT64_MAX};  // its own bounds once the ACK is decoded
  bool in_flight = false;  // a frame of its own still in the MAC then (another one queued)
  friend bool operator==(const AckExpectation&, const AckExpectation&) = default;
};

// An ACK received at this SINR (linear; 19.03 dB) with nothing overlapping it has no bit
// error for sure: every term of the O-QPSK BER sum (relay/oqpsk_ber.cpp) underflows to zero
// in IEEE double (exp(-10 * 80) < 4.9e-324), so the receiver draws nothing
// (relay/receiver_channel.cpp skips a zero-BER piece); tests/relay/test_receiver_channel.cpp
// checks it.
inline constexpr double kCertainAckSinr = 80.0;

// A station's promise as a function of its inputs (docs/station.md, "Derived promises"): the
// part its own state fixes (pending events, submissions, the join cap, a death to come) and
// what it adds to its inputs' promises. A neighbour that knows the shape and fresher promises
// of the same inputs derives a later promise than the one published, without asking.
struct PromiseShape {
  Promise own{INT64_MAX, INT64_MAX,
              INT64_MAX};  // what no input moves: ACKs in any, data in up/down
  bool in_flight = false;  // a frame of its own in the MAC: an ACK heard may release the next
  bool digimesh = false;   // a frame addressed here may release data in either direction
  TimeNs min_data_ns = 0;  // shortest data frame a neighbour can address to it
  TimeNs forward_ns = 0;   // end of a data frame addressed here -> soonest data frame it releases
  std::uint16_t address = 0;  // its 16-bit short address (what frames addressed here carry)
  // Whom its data frames go to: its next hop up and down (-1: any neighbour, e.g. while a hop
  // is down and probes may go to it). A frame to another station needs a route change first,
  // and that only a MAC failure brings (all retries unanswered, relay/route_table.hpp) or a
  // liveliness change (a death is in `own`, a return comes after its horizon): at least
  // `reroute_ns` after the first attempt to the hop it has now.
  int uplink_hop = -1;
  int downlink_hop = -1;
  TimeNs reroute_ns = 0;
  AckExpectation ack;  // the ACK its data frame on the air awaits (ack.from -1: none)
  friend bool operator==(const PromiseShape&, const PromiseShape&) = default;
};

// The radio's minimum reaction times (802.15.4-2006 and the engine's event list):
// - every frame is released by an air decision at least aTurnaroundTime before its start (a
//   CCA's end -> data frame, a reception's end -> ACK; 6.4.1: 12 symbols = 192 us);
// - a payload handed in starts at the earliest after one CCA (8 symbols, 6.9.9) and the
//   turnaround: 320 us.
inline constexpr TimeNs kReactionLookahead_ns = phy::kTurnaround_ns;
inline constexpr TimeNs kSubmitLookahead_ns = phy::kCcaDuration_ns + phy::kTurnaround_ns;

// While a neighbour it could hear is absent (not discovered yet, or its liveliness lost), a
// station's promise cannot rest on that neighbour's: should it (re)join, it may start sending at
// once, and a promise published far ahead (promises are monotone) would be broken on every frame
// that follows. So such a station promises at most two join horizons past what it has decided
// (on a grid of one horizon, so an idle one re-publishes once a horizon, not on every step), and
// a station joining a running string starts two horizons past the run's current model time plus
// a delivery margin (services/relay_station/station_host.cpp): every promise its neighbours
// published before they hear it lies before its first frame. A choice, not a physical figure:
// 200 ms bounds the rejoin delay and costs an idle station with an absent neighbour 5 promise
// messages per model second.
inline constexpr TimeNs kJoinHorizon_ns = 200'000'000;

// a + b without overflowing past "never".
[[nodiscard]] constexpr TimeNs saturating_add(TimeNs a, TimeNs b) {
  constexpr TimeNs kMax = INT64_MAX;
  return a > kMax - b ? kMax : a + b;
}

// The promise of a station of this shape whose inputs promise `in` (the submissions are in
// shape.own already). Station::promise is exactly this, so a neighbour's derivation and the
// station's own computation cannot drift apart.
[[nodiscard]] Promise promise_of(const PromiseShape& shape, const PromiseInputs& in);

// Lower bounds on what a station of this shape can send because of a frame it may not have
// handled yet (it ends after what the station has decided): its ACK and what it forwards for
// a data frame addressed to it, the next frame after an ACK while a frame of its own is in the
// MAC. Frames addressed elsewhere only delay it (a busy CCA). Never for frames it will not
// react to.
[[nodiscard]] Promise reaction_to(const PromiseShape& shape, TimeNs frame_end_ns,
                                  std::span<const std::uint8_t> psdu);

// The same two bounds for its data frames to a station other than its next hop (uplink and
// downlink components; `any` as promise_of's): what its own state fixes stays, what its inputs
// and reactions bring comes a reroute later. Equal to promise_of where the hop is -1.
// `promise`: promise_of(shape, in), which the caller has already.
[[nodiscard]] Promise others_of(const PromiseShape& shape, const PromiseInputs& in,
                                const Promise& promise);
[[nodiscard]] Promise others_reaction_to(const PromiseShape& shape, TimeNs frame_end_ns,
                                         std::span<const std::uint8_t> psdu);
// The same from reaction_to's result for that frame (one parse of the frame for both).
[[nodiscard]] Promise others_of_reaction(const PromiseShape& shape, const Promise& reaction);

// Its data frames to station `to` (it is station `from`), given its promise and others_of:
// up when from < to, down otherwise. Inline: the derivation reads it for every input.
[[nodiscard]] inline TimeNs data_to(const PromiseShape& s, const Promise& promise,
                                    const Promise& others, int from, int to) {
  if (from < to)
    return s.uplink_hop < 0 || s.uplink_hop == to ? promise.uplink_ns : others.uplink_ns;
  return s.downlink_hop < 0 || s.downlink_hop == to ? promise.downlink_ns : others.downlink_ns;
}

}  // namespace ridanet::relay
