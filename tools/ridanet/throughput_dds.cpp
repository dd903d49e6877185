#include "tools/ridanet/throughput_dds.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "relay/median.hpp"
#include "relay/scenario_writer.hpp"
#include "relay/station_config.hpp"
#include "relay/synthetic_source.hpp"
#include "tools/ridanet/commands.hpp"
#include "tools/ridanet/process_group.hpp"

namespace ridanet::cli {

namespace fs = std::filesystem;

namespace {

relay::ThroughputRun run_one(const relay::Scenario& s, const DdsThroughputOptions& o,
                             const std::string& scenario_file, std::uint64_t seed) {
  const fs::path dir = fs::path(o.work_dir) / fmt::format("seed-{}", seed);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string summary = (dir / "summary.json").string();
  ChildSpec up;
  up.name = fmt::format("up-seed-{}", seed);
  up.log_path = (dir / "up.log").string();
  up.argv = {fs::read_symlink("/proc/self/exe").string(),
             "up",
             "--scenario",
             scenario_file,
             "--source",
             "synthetic",
             "--saturate-packets",
             std::to_string(o.packets),
             "--pace",
             "max",
             "--dds",
             o.dds,
             "--domain",
             std::to_string(o.domain),
             "--firmware",
             o.firmware,
             "--api-mode",
             std::to_string(o.api_mode),
             "--fixed-routes",  // the 802.15.4 firmware's DH/DL; DigiMesh routes by itself
             "--seed",
             std::to_string(seed),
             "--duration",
             fmt::format("{}", o.duration_s),
             "--quiet",
             "--summary",
             summary,
             "--run-dir",
             (dir / "run").string()};
  if (o.host_waits_tx_status) up.argv.emplace_back("--host-waits-tx-status");
  ProcessGroup group;
  group.start(up);
  while (group.wait_any(std::chrono::seconds(1)) < 0) {
  }
  const int status = group.children().front().status;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::exists(summary)) {
    fmt::print(stderr, "ridanet throughput: the DDS run of seed {} failed (status {}); see {}\n",
               seed, status, up.log_path);
    throw Exit{1};
  }
  std::stringstream text;
  text << std::ifstream(summary).rdbuf();
  const auto j = nlohmann::json::parse(text.str());
  const auto& stream = j.at("streams").at(0);
  relay::Scenario fitted = s;  // as every relay fits it (ridanet-relay --firmware)
  relay::fit_scenario_to_firmware(fitted, *relay::parse_firmware(o.firmware));
  const relay::SyntheticSource probe(relay::synthetic_stream_for(fitted));
  relay::ThroughputRun run;
  run.seed = seed;
  run.packet_octets = probe.packet_octets();
  run.packets = o.packets;
  run.delivered_packets = stream.at("delivered").get<std::uint64_t>();
  run.complete = run.delivered_packets >= run.packets;
  run.elapsed_s = stream.at("last_delivery_s").get<double>();
  run.goodput_bps = run.elapsed_s > 0.0
                        ? static_cast<double>(run.delivered_packets) *
                              static_cast<double>(run.packet_octets) * 8.0 / run.elapsed_s
                        : 0.0;
  return run;
}

}  // namespace

relay::ThroughputSummary measure_throughput_over_dds(const relay::Scenario& s,
                                                     const DdsThroughputOptions& o) {
  fs::create_directories(o.work_dir);
  const std::string scenario_file = (fs::path(o.work_dir) / "scenario.toml").string();
  relay::write_scenario_file(s, scenario_file);
  relay::ThroughputSummary out;
  std::vector<double> g;
  std::vector<double> e;
  for (int k = 1; k <= o.seeds; ++k) {
    out.runs.push_back(run_one(s, o, scenario_file, static_cast<std::uint64_t>(k)));
    g.push_back(out.runs.back().goodput_bps);
    e.push_back(out.runs.back().elapsed_s);
  }
  out.goodput_median_bps = relay::median(g);
  out.goodput_min_bps = *std::min_element(g.begin(), g.end());
  out.goodput_max_bps = *std::max_element(g.begin(), g.end());
  out.elapsed_median_s = relay::median(e);
  return out;
}

}  // namespace ridanet::cli
