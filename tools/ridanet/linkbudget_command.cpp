// ridanet linkbudget: per-hop link budget of a relay chain (pipe, free space or corridor) and
// whether the chain carries the IMU stream at its sample rate. Scenario from a TOML file
// (--scenario) and/or flags; flags override the file. Bad input exits 2 with file:line.
#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "relay/chain_budget.hpp"
#include "relay/scenario.hpp"
#include "relay/scenario_writer.hpp"
#include "relay/serial_throughput.hpp"
#include "tools/ridanet/commands.hpp"
#include "tools/ridanet/scenario_options.hpp"

namespace ridanet::cli {

namespace {
using relay::ChainBudget;
using relay::Scenario;

struct LinkbudgetOptions {
  ScenarioOptions scenario;
  std::string save_scenario_file;
  bool json = false;
  bool no_sustained = false;
  std::uint64_t seed = 1;
};

// The rate the model sustains: the virtual air (MAC + UART) with this scenario, the seed's
// stations, `ridanet up`'s default routes; every packet of the stream delivered.
std::optional<relay::SustainedRate> sustained(const Scenario& s, const LinkbudgetOptions& o,
                                              const ChainBudget& c) {
  if (o.no_sustained || !c.connected) return std::nullopt;
  relay::SustainedRateOptions so;
  so.stations.seed = o.seed;
  return relay::find_sustained_rate(s, so);
}

nlohmann::json to_json(const Scenario& s, const ChainBudget& c,
                       const std::optional<relay::SustainedRate>& sr) {
  nlohmann::json hops = nlohmann::json::array();
  for (const auto& h : c.hops) {
    nlohmann::json j{{"index", h.index},
                     {"distance_m", h.distance_m},
                     {"path_loss_db", h.path_loss_db},
                     {"rx_power_dbm", h.rx_power_dbm},
                     {"margin_db", h.margin_db},
                     {"snr_db", h.snr_db},
                     {"per", h.per},
                     {"closes", h.closes},
                     {"expected_transmissions", h.expected_transmissions},
                     {"expected_retries", h.expected_retries},
                     {"delivery_probability", h.delivery_probability},
                     {"goodput_bps", h.goodput_bps},
                     {"charge_per_hour_mah", h.charge_per_hour_mah},
                     {"battery_life_h", h.battery_life_h}};
    if (s.path == relay::PathModel::pipe) {
      j["pipe"] = {{"cutoff_body_hz", h.pipe.body.cutoff_hz},
                   {"cutoff_tool_joint_hz", h.pipe.tool_joint.cutoff_hz},
                   {"body_propagates", h.pipe.body.propagates},
                   {"tool_joint_propagates", h.pipe.tool_joint.propagates},
                   {"body_db_per_m", h.pipe.body.total_db_per_m()},
                   {"connections", h.pipe.connections},
                   {"body_db", h.pipe.body_db},
                   {"tool_joint_db", h.pipe.tool_joint_db},
                   {"steps_db", h.pipe.steps_db},
                   {"connection_extra_db", h.pipe.connection_extra_db},
                   {"coupling_db", h.pipe.coupling_db}};
    }
    hops.push_back(j);
  }
  const auto& o = c.overhead;
  return {{"scenario", s.name},
          {"path_model", std::string(relay::path_model_name(s.path))},
          {"fluid", s.fluid.name},
          {"radio", s.radio.name},
          {"channel", s.channel},
          {"frequency_hz", c.frequency_hz},
          {"tx_power_dbm", s.radio.tx_power_dbm},
          {"sensitivity_dbm", s.radio.sensitivity_dbm},
          {"noise_floor_dbm", c.noise_floor_dbm},
          {"sample_rate_hz", s.sample_rate_hz},
          {"encoding", std::string(relay::sample_encoding_name(s.packing.encoding))},
          {"ack", s.ack},
          {"overhead",
           {{"samples_per_packet", o.samples},
            {"sample_octets", o.sample_octets},
            {"packet_header_octets", o.packet_header_octets},
            {"rf_payload_octets", o.rf_payload_octets},
            {"mac_octets", o.mac_octets},
            {"psdu_octets", o.psdu_octets},
            {"phy_octets", o.phy_octets},
            {"ack_on_air_octets", o.ack_on_air_octets},
            {"uart_octets", o.uart_octets},
            {"air_efficiency", o.air_efficiency()}}},
          {"hops", hops},
          {"connected", c.connected},
          {"end_to_end",
           {{"packets_per_s", c.packets_per_s},
            {"required_bps", c.required_bps},
            {"radio_capacity_bps", c.radio_capacity_bps},
            {"uart_capacity_bps", c.uart_capacity_bps},
            {"capacity_bps", c.capacity_bps},
            {"headroom", c.headroom},
            {"delivery_probability", c.end_to_end_delivery},
            {"carries_stream", c.carries_stream},
            {"capacity_kind", "analytic upper bound (hop goodput / min(hops, 3), UART 8N1)"},
            {"sustained_bps", sr ? nlohmann::json(sr->payload_bps) : nlohmann::json(nullptr)},
            {"sustained_packets_per_s",
             sr ? nlohmann::json(sr->packets_per_s) : nlohmann::json(nullptr)},
            {"sustained_sample_rate_hz",
             sr ? nlohmann::json(sr->sample_rate_hz) : nlohmann::json(nullptr)},
            {"sustained_kind",
             "virtual air (MAC + queued UART model, `ridanet up`'s default route-around), highest "
             "rate with every packet delivered, one seed"},
            {"carries_stream_sustained",
             sr ? nlohmann::json(sr->payload_bps >= c.required_bps) : nlohmann::json(nullptr)}}}};
}

void print_table(const Scenario& s, const ChainBudget& c,
                 const std::optional<relay::SustainedRate>& sr) {
  std::printf("%s\n", s.name.c_str());
  if (!s.description.empty()) std::printf("  %s\n", s.description.c_str());
  std::printf("  %s, %s, ch %d (%.0f MHz), %.1f dBm, sensitivity %.1f dBm, noise floor %.1f dBm\n",
              std::string(relay::path_model_name(s.path)).c_str(), s.radio.name.c_str(), s.channel,
              c.frequency_hz / 1e6, s.radio.tx_power_dbm, s.radio.sensitivity_dbm,
              c.noise_floor_dbm);
  if (s.path == relay::PathModel::pipe && !c.hops.empty()) {
    const auto& p = c.hops.front().pipe;
    std::printf(
        "  pipe: body ID %.1f mm (TE11 cutoff %.3f GHz, %s, %.3g dB/m), connection bore %.1f mm "
        "(cutoff %.3f GHz), fluid %s (eps %.3g - j%.3g)\n",
        s.pipe.body_id_m * 1e3, p.body.cutoff_hz / 1e9,
        p.body.propagates ? "propagates" : "below cutoff", p.body.total_db_per_m(),
        s.pipe.tool_joint_id_m * 1e3, p.tool_joint.cutoff_hz / 1e9, s.fluid.name.c_str(),
        s.fluid.eps_real, s.fluid.eps_imag);
  }
  const auto& o = c.overhead;
  std::printf(
      "  packet: %zu samples x %zu B (%s) + %zu B header/CRC-32 = %zu B RF payload; MAC +%zu B, "
      "PHY +%zu B -> %zu B on air%s; UART API frame %zu B; air efficiency %.1f %%\n",
      o.samples, s.packing.sample_octets(),
      std::string(relay::sample_encoding_name(s.packing.encoding)).c_str(), o.packet_header_octets,
      o.rf_payload_octets, o.mac_octets, o.phy_octets, o.on_air_octets,
      s.ack ? fmt::format(" + ACK {} B", o.ack_on_air_octets).c_str() : "", o.uart_octets,
      100.0 * o.air_efficiency());
  std::printf("\n%4s %9s %10s %10s %9s %8s %10s %6s %8s %10s %8s %8s\n", "hop", "dist_m", "loss_dB",
              "rx_dBm", "margin", "snr_dB", "PER", "retry", "deliv", "goodput", "mAh/h", "life_d");
  for (const auto& h : c.hops) {
    std::printf("%4d %9.2f %10.1f %10.1f %9.1f %8.1f %10.3g %6.2f %8.4f %8.1fk %8.1f %8.1f%s\n",
                h.index + 1, h.distance_m, h.path_loss_db, h.rx_power_dbm, h.margin_db, h.snr_db,
                h.per, h.expected_retries, h.delivery_probability, h.goodput_bps / 1e3,
                h.charge_per_hour_mah, h.battery_life_h / 24.0, h.closes ? "" : "  NO LINK");
  }
  std::printf(
      "\nend to end: %s; stream %.1f Hz = %.2f packets/s = %.0f b/s; chain capacity %.0f b/s "
      "(radio %.0f, UART %.0f); headroom x%.1f; delivery %.4f -> %s\n",
      c.connected ? "every hop closes" : "at least one hop does NOT close", s.sample_rate_hz,
      c.packets_per_s, c.required_bps, c.capacity_bps, c.radio_capacity_bps, c.uart_capacity_bps,
      c.headroom, c.end_to_end_delivery,
      c.carries_stream ? "CARRIES the stream" : "does NOT carry the stream");
  // The radio capacity assumes air reused every 3 hops; stations that hear further (as in low-
  // loss pipe) share more air, and the relays' UARTs queue: the model sustains less.
  std::printf("analytic bound (upper): chain capacity %.0f b/s\n", c.capacity_bps);
  if (sr) {
    std::printf(
        "sustained by the model (virtual air, MAC + queued UART, route-around as `ridanet up`, "
        "every packet delivered, --seed's stations): %.0f b/s = %.2f packets/s = %.1f Hz sample "
        "rate -> %s\n",
        sr->payload_bps, sr->packets_per_s, sr->sample_rate_hz,
        sr->payload_bps >= c.required_bps ? "carries the stream" : "does NOT carry the stream");
  } else {
    std::printf("sustained by the model: not computed (%s)\n",
                c.connected ? "--no-sustained" : "a hop does not close");
  }
}
}  // namespace

void add_linkbudget_command(CLI::App& app) {
  auto opts = std::make_shared<LinkbudgetOptions>();
  auto* cmd = app.add_subcommand(
      "linkbudget",
      "Per-hop link budget of a ZigBee relay chain (pipe waveguide, free space or corridor): path "
      "loss, received power, margin, SNR, PER, retries, goodput, charge, battery life, and "
      "whether the chain carries the IMU stream. Flags override --scenario.");
  add_scenario_options(*cmd, opts->scenario);
  cmd->add_option("--seed", opts->seed, "Seed of the MAC goodput simulation [1]");
  cmd->add_flag("--json", opts->json, "One JSON object on stdout instead of the table");
  cmd->add_flag("--no-sustained", opts->no_sustained,
                "Skip the virtual-air search for the rate the model sustains (faster)");
  cmd->add_option("--save-scenario", opts->save_scenario_file,
                  "Also write the effective scenario (file + flags) as TOML to FILE; "
                  "--scenario FILE reproduces this run");
  cmd->callback([opts] {
    Scenario s;
    try {
      s = build_scenario(opts->scenario);
      if (!opts->save_scenario_file.empty())
        relay::write_scenario_file(s, opts->save_scenario_file);
    } catch (const relay::ScenarioError& e) {
      std::fprintf(stderr, "ridanet linkbudget: %s\n", e.what());
      throw Exit{2};
    }
    const ChainBudget c = relay::evaluate_chain(s, opts->seed);
    const auto sr = sustained(s, *opts, c);
    if (opts->json) {
      std::printf("%s\n", to_json(s, c, sr).dump(2).c_str());
    } else {
      print_table(s, c, sr);
    }
  });
}

}  // namespace ridanet::cli
