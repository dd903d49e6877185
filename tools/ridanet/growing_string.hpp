// The relay string while a well is drilled: the BHA radio at the bit's md, a relay every
// `spacing_m` above it (the scenario's chain.spacing_m) for as much string as is in the hole,
// and the surface radio at the rig. Stations are counted from the BHA (0) to the surface (last),
// as everywhere in ridanet. The top hop, from the highest relay to the surface, grows as the
// string goes down; when it would exceed the spacing, the next relay is in the hole (it joins).
// The link budget (relay/chain_budget.hpp) is re-checked for every length the string takes: at
// the start, just before each join (the top hop at its longest) and at TD. A hop that stops
// closing is found to the centimetre by bisection on the top hop's margin.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "relay/chain_budget.hpp"
#include "relay/scenario.hpp"

namespace ridanet::cli {

// The surface radio sits at least this far from the rotary table (the BHA radio at md 0 is
// still a hop away): a model choice, so a string started at the surface has a hop to budget.
inline constexpr double kMinimumSurfaceHop_m = 1.0;

struct StringAtDepth {
  double bha_md_m = 0.0;
  int relays = 0;              // between the BHA and the surface
  std::vector<double> hops_m;  // BHA -> first relay ... top relay -> surface
  [[nodiscard]] int stations() const { return relays + 2; }
};

StringAtDepth string_at_depth(double bha_md_m, double spacing_m);
// md at which relay `j` (1 = the lowest) enters the hole: the BHA has moved j spacings down.
inline double join_md_m(int j, double spacing_m) {
  return j * spacing_m;
}

// The scenario with this string's stations and hop distances.
relay::Scenario scenario_at_depth(const relay::Scenario& base, const StringAtDepth& string);

struct GrowthRefusal {
  double md_m = 0.0;  // the first depth at which the string does not close / carry the stream
  StringAtDepth string;
  int hop = -1;  // the hop that does not close (-1: the chain as a whole)
  relay::HopBudget budget;
  std::string why;
};

// Why a hop does not close, in the words an engineer checks first (pipe cutoff or path loss).
std::string why_hop_does_not_close(const relay::Scenario& s, const relay::HopBudget& h);

// Walks the string from start_md to td_md. nullopt: it closes and carries the stream at every
// length.
std::optional<GrowthRefusal> check_growing_string(const relay::Scenario& base, double start_md_m,
                                                  double td_md_m, std::uint64_t seed);

}  // namespace ridanet::cli
