// Per-station configuration of a relay string, derived from a Scenario: who the station is
// (index, role, MAC address, position along the string), which other stations it can hear and
// how strongly (from the same link budget `ridanet linkbudget` prints), its radio, CSMA
// parameters, queue capacity, route-around policy and RNG seed. The engine (relay/station.hpp)
// takes one of these and nothing else, so a DDS process and the in-process virtual air build
// identical stations from one scenario.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "relay/csma_ca.hpp"
#include "relay/digimesh.hpp"
#include "relay/phy_constants.hpp"
#include "relay/radio_preset.hpp"
#include "relay/scenario.hpp"
#include "relay/xbee_serial.hpp"

namespace ridanet::relay {

enum class StationRole { bha, relay, surface };
// The XBee firmware the string runs: `xbee_802154` (fixed DH/DL, an MCU at every relay reads RX
// frames and writes TX requests) or `digimesh` (the module routes by itself: relays have no
// MCU in the data path; network header, network ACKs and retries, route discovery;
// relay/digimesh.hpp).
enum class Firmware { xbee_802154, digimesh };
std::string_view firmware_name(Firmware f);
std::optional<Firmware> parse_firmware(std::string_view name);  // "802.15.4" | "digimesh"
// The scenario's RF payload limit as the firmware allows it (DigiMesh: 73 octets, 90002277
// "Maximum payload"), so the stream packed from it fits every frame.
void fit_scenario_to_firmware(Scenario& s, Firmware f);
std::string_view station_role_name(StationRole r);
std::optional<StationRole> parse_station_role(std::string_view name);

// Another station this one hears (rx power at the nominal TX power of the preset).
struct Neighbour {
  int index = 0;
  std::uint16_t address = 0;
  double distance_m = 0.0;
  double rx_power_dbm = -200.0;
  bool reachable = false;  // rx power at or above the radio's sensitivity: usable as a next hop
};

// How a station gives up on a next hop and comes back to it. Both numbers are model choices
// (no standard sets them): two failed frames tell a dead hop from a burst of bad luck on a
// marginal one (4 transmissions each), and a 1 s probe costs one frame a second at most.
struct RoutePolicy {
  // Consecutive frames whose MAC gave up (no ACK after macMaxFrameRetries) before the hop is
  // declared down and the next reachable station further along is used.
  int failures_before_reroute = 2;
  // While a nearer hop is down, one frame every probe interval is offered to it first.
  TimeNs probe_interval_ns = 1'000'000'000;
  // The XBee 802.15.4 firmware's own behaviour: each radio sends to one fixed destination
  // (DH/DL) and never routes around it. Goodput against hop count is measured this way.
  [[nodiscard]] static RoutePolicy fixed() {
    RoutePolicy p;
    p.failures_before_reroute = std::numeric_limits<int>::max();
    return p;
  }
};

inline constexpr std::size_t kUartApiFramingOctets = 9;  // 0x7E, length 2, API id, frame
                                                         // id/RSSI, address 2, options, checksum

struct StationConfig {
  int index = 0;  // 0 = BHA, stations - 1 = surface
  int stations = 2;
  StationRole role = StationRole::relay;
  std::uint16_t address = 1;  // 802.15.4 short address
  std::uint16_t pan_id = kDefaultPanId;
  double position_m = 0.0;  // along the string, measured up from the BHA radio
  RadioPreset radio;
  int channel = 12;
  double noise_floor_dbm = -101.0;
  // CCA mode 1 (energy above threshold). IEEE 802.15.4-2006 clause 6.9.9: the ED threshold
  // shall be at most 10 dB above the receiver sensitivity; we take exactly that. (XBee S1's CA
  // command defaults to -44 dBm; set cca_threshold_dbm to -44 to model an unmodified module.)
  double cca_threshold_dbm = -90.0;
  // A receiver cannot synchronise on a preamble this weak (model choice: 3 dB under the
  // sensitivity, where the O-QPSK formula already gives PER ~ 1 for any PSDU); weaker frames
  // are interference only.
  double sync_threshold_dbm = -103.0;
  std::vector<Neighbour> neighbours;  // sorted by index
  CsmaParams csma;
  bool ack = true;
  // Payloads the relay MCU can hold (model choice: 32 x <= 100 octets, a few KB of RAM).
  std::size_t queue_capacity = 32;
  // The MCU <-> XBee UART: time of one octet on the wire (10 bits at the baud rate, 8N1). Each
  // payload crosses it as an API frame with 9 octets of framing (TX16 0x01 into the radio at
  // the sending end, RX16 0x81 out of it at a receiving end; XBee 802.15.4 manual, API
  // frames), so a relay adds RX16 + TX16 transfer time per hop. 0: a radio that forwards by
  // itself. Each direction is a serial resource: frames queue behind one another, the MCU
  // writes only while the module's CTS is asserted, and TX status frames share the line out
  // (relay/xbee_serial.hpp, `serial`).
  TimeNs uart_octet_ns = 0;
  XbeeSerialConfig serial;
  RoutePolicy route;
  // Duplicate detection window for (source, MAC sequence): a frame repeating the last sequence
  // of its source within this time is a retransmission after a lost ACK (the longest MAC retry
  // series with macMaxBE 5 is ~0.2 s); an older repeat is a restarted station's new frame.
  TimeNs duplicate_window_ns = 1'000'000'000;
  // Extra settlement for ACK-timeout decisions. Across processes an ACK is published only after
  // its receiver has decided the data frame (one guard after the frame's end), so it reaches the
  // sender up to one guard later than a frame the MAC starts by itself; the DDS host sets this
  // to its guard. 0 in the in-process virtual air.
  TimeNs ack_decision_extra_ns = 0;
  Firmware firmware = Firmware::xbee_802154;
  DigiMeshParams digimesh;  // with firmware digimesh
  std::uint64_t seed = 1;

  static constexpr std::uint16_t kDefaultPanId = 0x3332;  // XBee ID default
  [[nodiscard]] const Neighbour* neighbour(int other_index) const;
};

struct StationConfigOptions {
  std::size_t queue_capacity = 32;
  RoutePolicy route;
  std::uint64_t seed = 1;  // station k gets seed + k
  // Stations weaker than noise floor - this are not listed (they add < 0.5 dB of interference).
  double hearing_below_noise_db = 10.0;
  std::optional<double> cca_threshold_dbm;  // default: sensitivity + 10 dB
  bool uart = true;         // model the MCU <-> XBee UART at the scenario's baud rate
  XbeeSerialConfig serial;  // API mode, buffers, flow control, TX status (manual defaults)
  // digimesh: only the BHA and the surface keep a UART (a relay's module forwards by itself),
  // MAC retries are RR and the RF payload limit is the firmware's 73 octets.
  Firmware firmware = Firmware::xbee_802154;
  DigiMeshParams digimesh;
};

// Short address of station `index` (1-based so that 0x0000 stays unused, XBee MY default).
std::uint16_t station_address(int index);

// One config per station of the scenario's string (BHA first, surface last). Received power
// between any two stations is the scenario's path loss over their separation (pipe model with
// its joints and couplings, free space or log-distance) plus extra_loss_db.
std::vector<StationConfig> derive_station_configs(const Scenario& s,
                                                  const StationConfigOptions& options = {});

// Adds `loss_db` to the link between stations a and b in both directions (a marginal hop for a
// test, a washout, a damaged joint) and recomputes reachability.
void add_link_loss(std::vector<StationConfig>& configs, int a, int b, double loss_db);

}  // namespace ridanet::relay
