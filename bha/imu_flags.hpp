// The bits of ImuSample.flags (idl/ridanet.idl), one definition for the capsule, the radio
// bridges, the navigator and `ridanet verify`.
#pragma once

#include <cstdint>

namespace ridanet::bha {

// The sample is in increment form: mean rate and mean specific force over interval_ns
// (nav/increment_integrator.hpp gives the frame convention). Carried by the radio.
inline constexpr uint32_t kImuFlagIncrement = 1u << 0;
// A copy re-sent from the capsule's log on a backfill request (not compared by verify).
inline constexpr uint32_t kImuFlagBackfill = 1u << 1;
// Set by the surface: an encoder count was latched with this sample at the BHA and is published
// on surface/encoder with the same sequence number.
inline constexpr uint32_t kImuFlagEncoderLatched = 1u << 2;

}  // namespace ridanet::bha
