#include "tools/ridanet/growing_string.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace ridanet::cli {

namespace {
// Bisection on md stops at this resolution.
constexpr double kDepthResolution_m = 0.005;
}  // namespace

StringAtDepth string_at_depth(double bha_md_m, double spacing_m) {
  StringAtDepth s;
  s.bha_md_m = bha_md_m;
  // Relays in the hole: those more than zero metres below the surface. The relay at exactly
  // j spacings above the BHA enters when the BHA passes j * spacing (it is at the surface then).
  s.relays = std::max(0, static_cast<int>(std::ceil(bha_md_m / spacing_m - 1e-9)) - 1);
  s.hops_m.assign(static_cast<std::size_t>(s.relays), spacing_m);
  s.hops_m.push_back(std::max(kMinimumSurfaceHop_m, bha_md_m - s.relays * spacing_m));
  return s;
}

relay::Scenario scenario_at_depth(const relay::Scenario& base, const StringAtDepth& string) {
  relay::Scenario s = base;
  s.stations = string.stations();
  s.hop_distances_m = string.hops_m;
  return s;
}

std::string why_hop_does_not_close(const relay::Scenario& s, const relay::HopBudget& h) {
  if (s.path == relay::PathModel::pipe &&
      (!h.pipe.body.propagates || !h.pipe.tool_joint.propagates))
    return fmt::format(
        "the {} bore is below the TE11 cutoff ({:.2f} GHz) at {:.3f} GHz: the field "
        "decays, {:.0f} dB over {:.1f} m",
        h.pipe.body.propagates ? "tool-joint" : "pipe-body",
        (h.pipe.body.propagates ? h.pipe.tool_joint : h.pipe.body).cutoff_hz * 1e-9,
        s.frequency_hz() * 1e-9, h.path_loss_db, h.distance_m);
  return fmt::format(
      "path loss {:.1f} dB over {:.1f} m leaves {:.1f} dBm, {:.1f} dB under the radio's "
      "sensitivity",
      h.path_loss_db, h.distance_m, h.rx_power_dbm, -h.margin_db);
}

namespace {

// The top hop's margin alone (cheap: no MAC simulation), for the bisection.
double top_margin_db(const relay::Scenario& base, double md, double spacing) {
  const auto st = string_at_depth(md, spacing);
  const double d = st.hops_m.back();
  return base.radio.tx_power_dbm + 2.0 * base.radio.antenna_gain_dbi -
         (relay::hop_path_loss_db(base, d) + base.extra_loss_db) - base.radio.sensitivity_dbm;
}

std::optional<GrowthRefusal> verdict(const relay::Scenario& base, double md, std::uint64_t seed) {
  const auto st = string_at_depth(md, base.spacing_m);
  const auto s = scenario_at_depth(base, st);
  const auto b = relay::evaluate_chain(s, seed);
  for (const auto& h : b.hops) {
    if (h.closes) continue;
    return GrowthRefusal{md, st, h.index, h, why_hop_does_not_close(s, h)};
  }
  if (!b.carries_stream) {
    GrowthRefusal r{md, st, -1, {}, {}};
    r.why = fmt::format(
        "{} hops carry {:.0f} bit/s of the {:.0f} bit/s the stream needs (headroom {:.2f})",
        st.hops_m.size(), b.capacity_bps, b.required_bps, b.headroom);
    return r;
  }
  return std::nullopt;
}

}  // namespace

std::optional<GrowthRefusal> check_growing_string(const relay::Scenario& base, double start_md_m,
                                                  double td_md_m, std::uint64_t seed) {
  const double spacing = base.spacing_m;
  // The lengths to check: the start, just before each join (top hop = spacing), TD.
  std::vector<double> depths = {start_md_m};
  for (int j = 1; join_md_m(j, spacing) < td_md_m; ++j)
    if (join_md_m(j, spacing) > start_md_m) depths.push_back(join_md_m(j, spacing));
  depths.push_back(td_md_m);
  double previous = start_md_m;
  for (const double md : depths) {
    auto r = verdict(base, md, seed);
    if (!r) {
      previous = md;
      continue;
    }
    // The top hop stopped closing between `previous` and md: find where, to the centimetre.
    if (r->hop == static_cast<int>(r->string.hops_m.size()) - 1 && md > previous &&
        top_margin_db(base, previous, spacing) >= 0.0) {
      double lo = previous, hi = md;
      while (hi - lo > kDepthResolution_m) {
        const double mid = 0.5 * (lo + hi);
        (top_margin_db(base, mid, spacing) >= 0.0 ? lo : hi) = mid;
      }
      if (auto at = verdict(base, hi, seed)) return at;
    }
    return r;
  }
  return std::nullopt;
}

}  // namespace ridanet::cli
