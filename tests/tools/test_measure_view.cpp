// ridanet measure's pure view: the accounting check, the end-to-end figures, the per-hop table
// and the summary JSON, on hand-made stream/station samples whose expected figures are worked
// out here by hand (not by the code under test).
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "tools/ridanet/measure_view.hpp"

namespace ridanet::cli {
namespace {

StreamStats stream(uint32_t id, uint64_t sent, uint64_t delivered, uint64_t missing,
                   uint64_t in_flight) {
  StreamStats s;
  s.stream_id = id;
  s.sent = sent;
  s.delivered = delivered;
  s.missing = missing;
  s.in_flight = in_flight;
  s.corrupted_detected = 4;
  s.duplicates = 2;
  s.offered_bps = 12800.0;
  s.goodput_bps = 12672.0;
  s.latency_p50_ms = 11.5;
  s.latency_p99_ms = 38.4;
  s.latency_max_ms = 52.0;
  s.route_changes = 1;
  return s;
}

StationView station(uint32_t id, uint64_t retries, double age_s) {
  StationView v;
  v.stats.station_id = id;
  v.stats.frames_tx = 1000 + id;
  v.stats.frames_rx_ok = 990 + id;
  v.stats.frames_rx_fcs_error = 7;
  v.stats.retries = retries;
  v.stats.cca_failures = 3;
  v.stats.drops_queue_full = 1;
  v.stats.drops_retry_exhausted = 2;
  v.stats.forwarded = 980;
  v.stats.queue_depth = 5;
  v.stats.next_hop = id + 1;
  v.stats.route_changes = id == 2 ? 1 : 0;
  v.stats.rssi_dbm = -71.5f;
  v.stats.per_measured = 0.0125;
  v.stats.charge_used_mah = 1.25;
  v.stats.neighbours_heard = 2;
  v.stats.neighbours_expected = 2;
  v.age_s = age_s;
  return v;
}

TEST(MeasureView, BalancedLedgerPasses) {
  const auto c = check_accounting({stream(1, 1000, 990, 7, 3)});
  EXPECT_TRUE(c.balanced);
  EXPECT_TRUE(c.no_undetected_corruption);
  EXPECT_TRUE(c.ok());
  EXPECT_TRUE(c.problems.empty());
}

TEST(MeasureView, UnbalancedLedgerIsNamed) {
  // 990 + 7 + 3 = 1000, one short of the 1001 sent.
  const auto c = check_accounting({stream(1, 1000, 990, 7, 3), stream(2, 1001, 990, 7, 3)});
  EXPECT_FALSE(c.balanced);
  EXPECT_TRUE(c.no_undetected_corruption);
  ASSERT_EQ(c.problems.size(), 1u);
  EXPECT_NE(c.problems[0].find("stream 2"), std::string::npos) << c.problems[0];
  EXPECT_NE(c.problems[0].find("1 sequence"), std::string::npos) << c.problems[0];
}

TEST(MeasureView, UndetectedCorruptionFailsLoudly) {
  auto s = stream(1, 1000, 990, 7, 3);
  s.undetected_corrupted = 1;
  const auto c = check_accounting({s});
  EXPECT_TRUE(c.balanced);
  EXPECT_FALSE(c.no_undetected_corruption);
  const auto text = render_view({s}, {station(1, 0, 0.1)}, 3.0);
  EXPECT_NE(text.find("ACCOUNTING VIOLATED"), std::string::npos) << text;
  const auto j = summary_json({s}, {station(1, 0, 0.1)}, 3.0);
  EXPECT_FALSE(j["accounting"]["undetected_zero"].get<bool>());
  EXPECT_EQ(j["undetected_corrupted"].get<uint64_t>(), 1u);
}

TEST(MeasureView, SummaryHasTheUpSummaryKeysAndValues) {
  const auto j =
      summary_json({stream(1, 1000, 990, 7, 3)}, {station(3, 5, 0.2), station(1, 9, 0.3)}, 10.0);
  for (const char* k :
       {"sent", "delivered", "missing", "in_flight", "corrupted_detected", "undetected_corrupted",
        "duplicates", "goodput_bps", "latency_ms", "stations"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["sent"].get<uint64_t>(), 1000u);
  EXPECT_EQ(j["delivered"].get<uint64_t>(), 990u);
  EXPECT_EQ(j["missing"].get<uint64_t>(), 7u);
  EXPECT_EQ(j["in_flight"].get<uint64_t>(), 3u);
  EXPECT_EQ(j["corrupted_detected"].get<uint64_t>(), 4u);
  EXPECT_EQ(j["duplicates"].get<uint64_t>(), 2u);
  EXPECT_DOUBLE_EQ(j["goodput_bps"].get<double>(), 12672.0);
  EXPECT_DOUBLE_EQ(j["latency_ms"]["p50"].get<double>(), 11.5);
  EXPECT_DOUBLE_EQ(j["latency_ms"]["p99"].get<double>(), 38.4);
  EXPECT_DOUBLE_EQ(j["latency_ms"]["max"].get<double>(), 52.0);
  // 7 lost of 997 settled = 0.70210631895687...% (by hand); in-flight ones are not losses.
  EXPECT_NEAR(j["loss_pct"].get<double>(), 0.7021063189568706, 1e-12);
  EXPECT_EQ(j["retries"].get<uint64_t>(), 14u);  // 5 + 9
  EXPECT_TRUE(j["accounting"]["balanced"].get<bool>());
  ASSERT_EQ(j["stations"].size(), 2u);
  EXPECT_EQ(j["stations"][0]["station_id"].get<uint32_t>(), 1u);  // sorted by id
  EXPECT_EQ(j["stations"][1]["station_id"].get<uint32_t>(), 3u);
  EXPECT_EQ(j["stations"][1]["frames_tx"].get<uint64_t>(), 1003u);
  EXPECT_EQ(j["stations"][1]["retries"].get<uint64_t>(), 5u);
  EXPECT_EQ(j["stations"][1]["next_hop"].get<uint32_t>(), 4u);
  EXPECT_NEAR(j["stations"][1]["rssi_dbm"].get<double>(), -71.5, 1e-6);
  EXPECT_DOUBLE_EQ(j["stations"][1]["per_measured"].get<double>(), 0.0125);
}

TEST(MeasureView, SeveralStreamsSumCountersAndKeepWorstLatency) {
  auto up = stream(1, 1000, 990, 7, 3);
  auto down = stream(2, 20, 19, 1, 0);
  down.latency_p50_ms = 40.0;
  down.latency_p99_ms = 20.0;  // not a real stream, just checks each is a separate maximum
  down.goodput_bps = 100.0;
  const auto e = end_to_end({up, down}, {});
  EXPECT_EQ(e.sent, 1020u);
  EXPECT_EQ(e.delivered, 1009u);
  EXPECT_EQ(e.missing, 8u);
  EXPECT_EQ(e.in_flight, 3u);
  EXPECT_DOUBLE_EQ(e.goodput_bps, 12772.0);
  EXPECT_DOUBLE_EQ(e.latency_p50_ms, 40.0);
  EXPECT_DOUBLE_EQ(e.latency_p99_ms, 38.4);
  EXPECT_NEAR(e.loss_pct, 100.0 * 8.0 / 1017.0, 1e-12);
}

TEST(MeasureView, TableHasOneRowPerStationInIdOrderWithItsCounters) {
  const auto text = render_view({stream(1, 1000, 990, 7, 3)},
                                {station(2, 11, 0.5), station(0, 0, 0.4), station(1, 4, 2.5)}, 7.0);
  std::istringstream in(text);
  std::string line;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<std::string> f;
    for (std::string w; ls >> w;) f.push_back(w);
    // A station row starts with its id and has the 17 columns (+ SILENT).
    if (f.size() >= 17 && std::isdigit(static_cast<unsigned char>(f[0][0])) &&
        line.find("stream") == std::string::npos)
      rows.push_back(f);
  }
  ASSERT_EQ(rows.size(), 3u) << text;
  EXPECT_EQ(rows[0][0], "0");
  EXPECT_EQ(rows[1][0], "1");
  EXPECT_EQ(rows[2][0], "2");
  // station 2: tx 1002, rx_ok 992, fcs 7, retries 11, cca 3, drop_q 1, drop_rt 2, fwd 980,
  // queue 5, next 3, route 1, rssi -71.5, PER 0.01250, 1.250 mAh, heard 2/2.
  const std::vector<std::string> want{"2",     "1002",    "992",   "7",  "11", "3",
                                      "1",     "2",       "980",   "5",  "3",  "1",
                                      "-71.5", "0.01250", "1.250", "2/2"};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(rows[2][i], want[i]) << "column " << i;
  // Station 1 was last heard 2.5 s ago (> 2 s): shown silent; the others are not.
  EXPECT_EQ(rows[1].back(), "SILENT");
  EXPECT_NE(rows[0].back(), "SILENT");
  EXPECT_NE(text.find("offered 12.80 kb/s, delivered 12.67 kb/s"), std::string::npos) << text;
  EXPECT_NE(text.find("loss 0.70 %"), std::string::npos) << text;
  EXPECT_NE(text.find("p50 11.5 / p99 38.4 / max 52.0 ms"), std::string::npos) << text;
  EXPECT_NE(text.find("corrupted-and-caught 4"), std::string::npos) << text;
  EXPECT_NE(text.find("retries 15"), std::string::npos) << text;  // 11 + 0 + 4
  EXPECT_NE(text.find("accounting: OK"), std::string::npos) << text;
}

TEST(MeasureView, NoNextHopShowsAsDashAndNull) {
  auto surface = station(4, 0, 0.1);
  surface.stats.next_hop = 0xFFFFFFFFu;  // what the station host publishes for "none"
  const auto text = render_view({stream(1, 10, 10, 0, 0)}, {surface}, 1.0);
  EXPECT_EQ(text.find("4294967295"), std::string::npos) << text;
  const auto j = summary_json({stream(1, 10, 10, 0, 0)}, {surface}, 1.0);
  EXPECT_TRUE(j["stations"][0]["next_hop"].is_null());
}

TEST(MeasureView, SilenceThresholdIsPerStation) {
  auto quick = station(1, 0, 1.2);
  quick.silent_after_s = 1.0;  // reports every 0.33 s: 1.2 s without one is silence
  const auto text = render_view({stream(1, 10, 10, 0, 0)}, {quick, station(2, 0, 1.2)}, 1.0);
  EXPECT_EQ(text.find("SILENT"), text.rfind("SILENT")) << text;  // exactly one
  const auto j = summary_json({stream(1, 10, 10, 0, 0)}, {quick, station(2, 0, 1.2)}, 1.0);
  EXPECT_TRUE(j["stations"][0]["silent"].get<bool>());
  EXPECT_FALSE(j["stations"][1]["silent"].get<bool>());
}

TEST(MeasureView, NoStreamYetIsSaid) {
  const auto text = render_view({}, {station(1, 0, 0.1)}, 1.0);
  EXPECT_NE(text.find("no surface/stream_stats heard yet"), std::string::npos) << text;
}

TEST(MeasureView, LateFramesAreSummedAndFlaggedInTheView) {
  auto a = station(0, 0, 0.1);
  a.stats.frames_heard = 900;
  a.stats.frames_rx_late = 12;
  a.stats.frames_rx_late_decisive = 9;
  auto b = station(1, 0, 0.1);
  b.stats.frames_heard = 100;
  b.stats.frames_rx_late = 3;
  b.stats.frames_rx_late_decisive = 1;
  const std::vector<StationView> views = {a, b};
  const auto f = fidelity(views);
  EXPECT_EQ(f.frames_heard, 1000u);
  EXPECT_EQ(f.frames_late, 15u);
  EXPECT_EQ(f.frames_late_decisive, 10u);
  EXPECT_DOUBLE_EQ(f.late_share(), 0.01);
  const auto j = summary_json({stream(1, 10, 10, 0, 0)}, views, 1.0);
  EXPECT_EQ(j.at("fidelity").at("frames_late_decisive").get<uint64_t>(), 10u);
  EXPECT_NE(render_view({stream(1, 10, 10, 0, 0)}, views, 1.0).find("10 of 1000 frames heard"),
            std::string::npos);
  // Late but never after a decision: no fidelity warning in the view.
  a.stats.frames_rx_late_decisive = 0;
  b.stats.frames_rx_late_decisive = 0;
  EXPECT_EQ(render_view({stream(1, 10, 10, 0, 0)}, {a, b}, 1.0).find("fidelity"),
            std::string::npos);
}

}  // namespace
}  // namespace ridanet::cli
