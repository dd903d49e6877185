#include "relay/scenario.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <sstream>

#include "relay/phy_constants.hpp"

namespace ridanet::relay {

std::string_view path_model_name(PathModel m) {
  switch (m) {
    case PathModel::pipe:
      return "pipe";
    case PathModel::free_space:
      return "free_space";
    case PathModel::log_distance:
      return "log_distance";
  }
  return "?";
}

std::vector<double> Scenario::hops_m() const {
  if (!hop_distances_m.empty()) return hop_distances_m;
  return std::vector<double>(static_cast<std::size_t>(std::max(0, stations - 1)), spacing_m);
}

double Scenario::frequency_hz() const {
  return phy::channel_centre_hz(channel);
}

Scenario default_scenario() {
  Scenario s;
  s.name = "flags";
  // API 5DP 5" 19.50 lb/ft: body ID 4.276"; NC50 tool joint ID 3.75" (API RP 7G, E75).
  s.pipe.body_id_m = 4.276 * 0.0254;
  s.pipe.tool_joint_id_m = 3.75 * 0.0254;
  s.pipe.tool_joint_length_m = 0.5;
  s.pipe.joint_length_m = 9.14;
  s.spacing_m = 9.14;
  return s;
}

namespace {

std::string location(const std::string& source, const toml::source_region& r) {
  return fmt::format("{}:{}:{}", source, r.begin.line, r.begin.column);
}

class Reader {
 public:
  Reader(std::string source, Scenario& s) : source_(std::move(source)), s_(s) {}

  [[noreturn]] void fail(const toml::node& n, std::string_view key, const std::string& what) const {
    throw ScenarioError(fmt::format("{}: {}: {}", location(source_, n.source()), key, what));
  }

  void check_keys(const toml::table& t, std::string_view table,
                  std::initializer_list<std::string_view> allowed) const {
    for (const auto& [k, v] : t) {
      if (std::find(allowed.begin(), allowed.end(), k.str()) != allowed.end()) continue;
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      const std::string full =
          table.empty() ? std::string(k.str()) : fmt::format("{}.{}", table, k.str());
      throw ScenarioError(
          fmt::format("{}: unknown key '{}'; allowed{}: {}", location(source_, k.source()), full,
                      table.empty() ? " at top level" : fmt::format(" in [{}]", table), list));
    }
  }

  const toml::table* table(const toml::table& root, std::string_view name) const {
    const toml::node* n = root.get(name);
    if (!n) return nullptr;
    if (!n->is_table()) fail(*n, name, "must be a table ([" + std::string(name) + "])");
    return n->as_table();
  }

  void number(const toml::table* t, std::string_view table, std::string_view key, double& out,
              const std::function<bool(double)>& ok, std::string_view requirement,
              double scale = 1.0) const {
    if (!t) return;
    const toml::node* n = t->get(key);
    if (!n) return;
    const std::string full = fmt::format("{}.{}", table, key);
    if (!n->is_number()) fail(*n, full, fmt::format("must be a number ({})", requirement));
    const double v = n->value<double>().value_or(0.0);
    if (!ok(v) || !std::isfinite(v))
      fail(*n, full, fmt::format("{} is invalid: must be {}", v, requirement));
    out = v * scale;
  }

  void integer(const toml::table* t, std::string_view table, std::string_view key, int& out,
               const std::function<bool(std::int64_t)>& ok, std::string_view requirement) const {
    if (!t) return;
    const toml::node* n = t->get(key);
    if (!n) return;
    const std::string full = fmt::format("{}.{}", table, key);
    if (!n->is_integer()) fail(*n, full, fmt::format("must be an integer ({})", requirement));
    const std::int64_t v = n->value<std::int64_t>().value_or(0);
    if (!ok(v)) fail(*n, full, fmt::format("{} is invalid: must be {}", v, requirement));
    out = static_cast<int>(v);
  }

  void boolean(const toml::table* t, std::string_view table, std::string_view key,
               bool& out) const {
    if (!t) return;
    const toml::node* n = t->get(key);
    if (!n) return;
    if (!n->is_boolean()) fail(*n, fmt::format("{}.{}", table, key), "must be true or false");
    out = n->value<bool>().value_or(false);
  }

  const toml::node* string(const toml::table* t, std::string_view table, std::string_view key,
                           std::string& out) const {
    if (!t) return nullptr;
    const toml::node* n = t->get(key);
    if (!n) return nullptr;
    if (!n->is_string())
      fail(*n, table.empty() ? std::string(key) : fmt::format("{}.{}", table, key),
           "must be a string");
    out = n->value<std::string>().value_or("");
    return n;
  }

  void number_array(const toml::table* t, std::string_view table, std::string_view key,
                    std::vector<double>& out, const std::function<bool(double)>& ok,
                    std::string_view requirement, bool non_empty) const {
    if (!t) return;
    const toml::node* n = t->get(key);
    if (!n) return;
    const std::string full = fmt::format("{}.{}", table, key);
    if (!n->is_array())
      fail(*n, full, fmt::format("must be an array of numbers ({})", requirement));
    const toml::array& a = *n->as_array();
    if (non_empty && a.empty()) fail(*n, full, "must not be empty");
    std::vector<double> v;
    for (const toml::node& e : a) {
      if (!e.is_number())
        fail(e, full, fmt::format("every element must be a number ({})", requirement));
      const double x = e.value<double>().value_or(0.0);
      if (!ok(x) || !std::isfinite(x))
        fail(e, full, fmt::format("element {} is invalid: must be {}", x, requirement));
      v.push_back(x);
    }
    out = std::move(v);
  }

 private:
  std::string source_;
  Scenario& s_;
};

const auto positive = [](double v) { return v > 0.0; };
const auto non_negative = [](double v) { return v >= 0.0; };

}  // namespace

Scenario parse_scenario_toml(std::string_view text, const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(fmt::format("{}: TOML syntax error: {}", location(source_name, e.source()),
                                    e.description()));
  }
  Scenario s = default_scenario();
  s.source = source_name;
  s.name = source_name;
  Reader r(source_name, s);
  r.check_keys(root, "",
               {"name", "description", "chain", "path", "pipe", "log_distance", "radio", "stream",
                "mac", "energy", "drilling"});
  // [drilling] is the drilling schedule's (tools/ridanet/drilling_scenario.hpp reads and checks
  // it); the radio string does not depend on it.
  r.string(&root, "", "name", s.name);
  r.string(&root, "", "description", s.description);

  const toml::table* chain = r.table(root, "chain");
  if (chain) {
    r.check_keys(*chain, "chain", {"stations", "spacing_m", "hop_distances_m"});
    r.integer(
        chain, "chain", "stations", s.stations, [](std::int64_t v) { return v >= 2 && v <= 1000; },
        "2 to 1000 radios, BHA and surface included");
    r.number(chain, "chain", "spacing_m", s.spacing_m, positive, "> 0 m");
    r.number_array(chain, "chain", "hop_distances_m", s.hop_distances_m, positive, "> 0 m", true);
    if (!s.hop_distances_m.empty()) {
      if (chain->get("stations") &&
          static_cast<std::size_t>(s.stations) != s.hop_distances_m.size() + 1) {
        r.fail(*chain->get("stations"), "chain.stations",
               fmt::format(
                   "{} disagrees with hop_distances_m ({} hops need {} stations); drop one of them",
                   s.stations, s.hop_distances_m.size(), s.hop_distances_m.size() + 1));
      }
      s.stations = static_cast<int>(s.hop_distances_m.size() + 1);
    }
  }

  const toml::table* path = r.table(root, "path");
  if (path) {
    r.check_keys(*path, "path", {"model"});
    std::string model;
    if (const toml::node* n = r.string(path, "path", "model", model)) {
      if (model == "pipe") {
        s.path = PathModel::pipe;
      } else if (model == "free_space") {
        s.path = PathModel::free_space;
      } else if (model == "log_distance") {
        s.path = PathModel::log_distance;
      } else {
        r.fail(
            *n, "path.model",
            fmt::format("'{}' is not a path model; use pipe, free_space or log_distance", model));
      }
    }
  }

  const toml::table* pipe = r.table(root, "pipe");
  if (pipe) {
    r.check_keys(*pipe, "pipe",
                 {"body_id_mm", "tool_joint_id_mm", "tool_joint_length_m", "joint_length_m",
                  "fluid", "fluid_eps_real", "fluid_eps_imag", "wall_conductivity_s_per_m",
                  "wall_relative_permeability", "connection_extra_loss_db", "coupling_loss_db"});
    r.number(pipe, "pipe", "body_id_mm", s.pipe.body_id_m, positive,
             "> 0 mm (inner diameter of the pipe body)", 1e-3);
    s.pipe.tool_joint_id_m = s.pipe.body_id_m;
    r.number(pipe, "pipe", "tool_joint_id_mm", s.pipe.tool_joint_id_m, positive,
             "> 0 mm (bore through a connection)", 1e-3);
    if (!pipe->get("tool_joint_id_mm")) s.pipe.tool_joint_length_m = 0.0;
    r.number(pipe, "pipe", "tool_joint_length_m", s.pipe.tool_joint_length_m, non_negative,
             ">= 0 m");
    r.number(pipe, "pipe", "joint_length_m", s.pipe.joint_length_m, positive, "> 0 m (one joint)");
    std::string fluid;
    if (const toml::node* n = r.string(pipe, "pipe", "fluid", fluid)) {
      const auto f = parse_fluid(fluid);
      if (!f)
        r.fail(*n, "pipe.fluid",
               fmt::format("'{}' is not a known fluid; use air, gas, obm or wbm", fluid));
      s.fluid = fluid_properties(*f);
    }
    r.number(
        pipe, "pipe", "fluid_eps_real", s.fluid.eps_real, [](double v) { return v >= 1.0; },
        ">= 1");
    r.number(pipe, "pipe", "fluid_eps_imag", s.fluid.eps_imag, non_negative, ">= 0 (loss)");
    r.number(pipe, "pipe", "wall_conductivity_s_per_m", s.pipe.wall.conductivity_s_per_m, positive,
             "> 0 S/m");
    r.number(
        pipe, "pipe", "wall_relative_permeability", s.pipe.wall.relative_permeability,
        [](double v) { return v >= 1.0; }, ">= 1");
    r.number(pipe, "pipe", "connection_extra_loss_db", s.pipe.connection_extra_loss_db,
             non_negative, ">= 0 dB");
    r.number(pipe, "pipe", "coupling_loss_db", s.pipe.coupling_loss_db, non_negative,
             ">= 0 dB per antenna");
  }

  const toml::table* ld = r.table(root, "log_distance");
  if (ld) {
    r.check_keys(*ld, "log_distance", {"exponent", "reference_distance_m", "wall_losses_db"});
    r.number(
        ld, "log_distance", "exponent", s.log_distance.exponent,
        [](double v) { return v >= 1.0 && v <= 8.0; }, "1 to 8");
    r.number(ld, "log_distance", "reference_distance_m", s.log_distance.reference_distance_m,
             positive, "> 0 m");
    r.number_array(ld, "log_distance", "wall_losses_db", s.log_distance.wall_losses_db,
                   non_negative, ">= 0 dB", false);
  }

  const toml::table* radio = r.table(root, "radio");
  if (radio) {
    r.check_keys(
        *radio, "radio",
        {"preset", "channel", "tx_power_dbm", "antenna_gain_dbi", "extra_loss_db", "uart_baud"});
    std::string preset;
    if (const toml::node* n = r.string(radio, "radio", "preset", preset)) {
      const RadioPreset* p = find_radio_preset(preset);
      if (!p)
        r.fail(*n, "radio.preset",
               fmt::format("'{}' is not a radio preset; use xbee-pro-s1 or xbee-s1", preset));
      s.radio = *p;
      s.channel = p->default_channel;
    }
    r.integer(
        radio, "radio", "channel", s.channel,
        [&](std::int64_t v) { return v >= s.radio.first_channel && v <= s.radio.last_channel; },
        fmt::format("{} to {} for {}", s.radio.first_channel, s.radio.last_channel, s.radio.name));
    r.number(
        radio, "radio", "tx_power_dbm", s.radio.tx_power_dbm,
        [](double v) { return v >= -30 && v <= 30; }, "-30 to 30 dBm");
    r.number(
        radio, "radio", "antenna_gain_dbi", s.radio.antenna_gain_dbi,
        [](double v) { return v >= -30 && v <= 30; }, "-30 to 30 dBi");
    r.number(radio, "radio", "extra_loss_db", s.extra_loss_db, non_negative, ">= 0 dB per hop");
    r.integer(
        radio, "radio", "uart_baud", s.uart_baud,
        [](std::int64_t v) { return v >= 1200 && v <= 1'000'000; }, "1200 to 1000000 baud");
  }

  const toml::table* stream = r.table(root, "stream");
  if (stream) {
    r.check_keys(*stream, "stream", {"sample_rate_hz", "encoding", "encoder"});
    r.number(
        stream, "stream", "sample_rate_hz", s.sample_rate_hz,
        [](double v) { return v > 0 && v <= 10000; }, "> 0 and <= 10000 Hz");
    std::string enc;
    if (const toml::node* n = r.string(stream, "stream", "encoding", enc)) {
      const auto e = parse_sample_encoding(enc);
      if (!e)
        r.fail(*n, "stream.encoding",
               fmt::format("'{}' is not an encoding; use adis16488a-16, adis16488a-32 or float32",
                           enc));
      s.packing.encoding = *e;
    }
    r.boolean(stream, "stream", "encoder", s.packing.encoder);
  }

  const toml::table* mac = r.table(root, "mac");
  if (mac) {
    r.check_keys(*mac, "mac",
                 {"ack", "mac_min_be", "mac_max_be", "mac_max_csma_backoffs",
                  "mac_max_frame_retries", "application_retries"});
    r.boolean(mac, "mac", "ack", s.ack);
    r.integer(
        mac, "mac", "mac_min_be", s.csma.mac_min_be,
        [](std::int64_t v) { return v >= 0 && v <= 8; }, "0 to 8 (XBee RN: 0 to 3)");
    r.integer(
        mac, "mac", "mac_max_be", s.csma.mac_max_be,
        [](std::int64_t v) { return v >= 3 && v <= 8; }, "3 to 8");
    r.integer(
        mac, "mac", "mac_max_csma_backoffs", s.csma.mac_max_csma_backoffs,
        [](std::int64_t v) { return v >= 0 && v <= 5; }, "0 to 5");
    r.integer(
        mac, "mac", "mac_max_frame_retries", s.csma.mac_max_frame_retries,
        [](std::int64_t v) { return v >= 0 && v <= 7; }, "0 to 7");
    r.integer(
        mac, "mac", "application_retries", s.csma.application_retries,
        [](std::int64_t v) { return v >= 0 && v <= 6; }, "0 to 6 (XBee RR)");
    if (s.csma.mac_min_be > s.csma.mac_max_be) {
      r.fail(*mac->get(mac->get("mac_min_be") ? "mac_min_be" : "mac_max_be"), "mac.mac_min_be",
             "must not exceed mac_max_be");
    }
  }

  const toml::table* energy = r.table(root, "energy");
  if (energy) {
    r.check_keys(*energy, "energy", {"battery_capacity_ah", "battery_voltage_v", "sleep_fraction"});
    r.number(energy, "energy", "battery_capacity_ah", s.battery.capacity_ah, positive, "> 0 Ah");
    r.number(energy, "energy", "battery_voltage_v", s.battery.voltage_v, positive, "> 0 V");
    r.number(
        energy, "energy", "sleep_fraction", s.sleep_fraction,
        [](double v) { return v >= 0 && v < 1; }, "0 <= x < 1");
  }
  validate_scenario(s);
  return s;
}

Scenario load_scenario_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open scenario file (check the path)", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario_toml(ss.str(), path);
}

void validate_scenario(const Scenario& s) {
  const std::string where = s.source.empty() ? std::string("command line") : s.source;
  auto bad = [&](const std::string& what) {
    throw ScenarioError(fmt::format("{}: {}", where, what));
  };
  if (s.stations < 2 && s.hop_distances_m.empty())
    bad("stations must be >= 2 (BHA and surface at least)");
  if (!(s.spacing_m > 0.0)) bad(fmt::format("spacing_m = {} must be > 0 m", s.spacing_m));
  if (s.path == PathModel::pipe) {
    if (!(s.pipe.body_id_m > 0.0))
      bad(fmt::format("pipe inner diameter {} mm must be > 0", s.pipe.body_id_m * 1e3));
    if (!(s.pipe.tool_joint_id_m > 0.0)) bad("tool-joint bore must be > 0 mm");
    if (s.pipe.tool_joint_length_m >= s.pipe.joint_length_m)
      bad("tool_joint_length_m must be shorter than joint_length_m");
  }
  if (s.channel < s.radio.first_channel || s.channel > s.radio.last_channel) {
    bad(fmt::format("channel {} is outside {}'s range {}..{}", s.channel, s.radio.name,
                    s.radio.first_channel, s.radio.last_channel));
  }
  if (samples_per_packet(s.packing, static_cast<std::size_t>(s.radio.max_rf_payload_bytes)) == 0) {
    bad("one sample does not fit the radio's RF payload");
  }
}

}  // namespace ridanet::relay
