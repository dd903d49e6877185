#include "tools/ridanet/sweep_plot.hpp"
#include "nav/xml_text.hpp"
#include "relay/median.hpp"
#include "relay/serial_throughput.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace ridanet::cli {
namespace {

using nav::xml_escape;

constexpr const char* kCsvFieldsV1 =
    "status,exit_code,sent,delivered,loss_pct,goodput_bps,latency_p50_ms,latency_p99_ms,retries,"
    "late_pct";
constexpr const char* kCsvFields =
    "status,exit_code,sent,delivered,loss_pct,goodput_bps,latency_p50_ms,latency_p99_ms,retries,"
    "late_pct,seeds,goodput_min_bps,goodput_max_bps,loss_min_pct,loss_max_pct";
constexpr const char* kCsvNavFields =
    "azimuth_error_deg,azimuth_sigma_deg,samples_lost_pct,backfilled_pct,azimuth_error_min_deg,"
    "azimuth_error_max_deg";
constexpr std::size_t kCsvNavFieldCount = 6;
// Added later to the navigation block: what backfill cost in time, and a drilled well's survey
// position error at TD (each empty where the run had none).
constexpr const char* kCsvNav2Fields =
    "backfill_delay_s,position_error_m,position_error_min_m,position_error_max_m";
constexpr std::size_t kCsvNav2FieldCount = 4;

// The panels under the main plot (azimuth with navigation, then position with a drilled well):
// each kNavPanel high, its data area from kNavTop to kNavBottom below the one above it.
constexpr double kNavPanel = 230, kNavTop = 470, kNavBottom = 620;
// Plot geometry (pixels): the data area and the whole picture.
constexpr double kWidth = 760, kHeight = 440;
constexpr double kLeft = 90, kRight = 670, kTop = 60, kBottom = 350;

std::optional<double> parse_number(const std::string& s) {
  double v = 0.0;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc{} || p != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

const nlohmann::json& need(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key))
    throw std::runtime_error(fmt::format("{}: summary has no `{}`", where, key));
  const auto& v = j.at(key);
  if (!v.is_number())
    throw std::runtime_error(fmt::format("{}: summary `{}` is not a number", where, key));
  return v;
}

std::string axis_label(const std::string& variable) {
  if (variable == "hops") return "hops (relay stations between BHA and surface)";
  if (variable == "spacing") return "station spacing (m)";
  if (variable == "rate") return "sample rate (Hz)";
  if (variable == "packing") return "samples per packet";
  if (variable == "vendor") return "DDS vendor";
  return variable;
}

std::string tick_text(double v) {
  // Ticks are multiples of 1, 2 or 5 x 10^k: a short fixed form reads back exactly enough.
  std::string s = fmt::format("{:.6g}", v);
  return s == "-0" ? "0" : s;
}

}  // namespace

SweepRow row_from_summary(const std::string& value, int exit_code, const nlohmann::json& summary) {
  const std::string where = fmt::format("run with value {}", value);
  SweepRow r;
  r.value = value;
  r.exit_code = exit_code;
  r.ok = true;
  r.sent = need(summary, "sent", where).get<uint64_t>();
  r.delivered = need(summary, "delivered", where).get<uint64_t>();
  const auto missing = need(summary, "missing", where).get<uint64_t>();
  const uint64_t settled = r.delivered + missing;
  r.loss_pct =
      settled == 0 ? 0.0 : 100.0 * static_cast<double>(missing) / static_cast<double>(settled);
  r.goodput_bps = need(summary, "goodput_bps", where).get<double>();
  if (!summary.contains("latency_ms") || !summary["latency_ms"].is_object())
    throw std::runtime_error(where + ": summary has no `latency_ms` object");
  r.latency_p50_ms = need(summary["latency_ms"], "p50", where + " latency_ms").get<double>();
  r.latency_p99_ms = need(summary["latency_ms"], "p99", where + " latency_ms").get<double>();
  if (summary.contains("stations") && summary["stations"].is_array()) {
    for (const auto& s : summary["stations"])
      if (s.contains("retries") && s["retries"].is_number())
        r.retries += s["retries"].get<uint64_t>();
  } else if (summary.contains("retries") && summary["retries"].is_number()) {
    r.retries = summary["retries"].get<uint64_t>();
  }
  // Runs from before the stations counted late frames have no fidelity block: 0.
  if (summary.contains("fidelity") && summary["fidelity"].is_object() &&
      summary["fidelity"].contains("late_share") && summary["fidelity"]["late_share"].is_number())
    r.late_pct = 100.0 * summary["fidelity"]["late_share"].get<double>();
  r.goodput_min_bps = r.goodput_max_bps = r.goodput_bps;
  r.loss_min_pct = r.loss_max_pct = r.loss_pct;
  // The capsule source: navigation scored against the truth, accounting against the log.
  const auto object = [&](const char* k) -> const nlohmann::json* {
    return summary.contains(k) && summary[k].is_object() ? &summary[k] : nullptr;
  };
  const auto* nav = object("nav");
  const auto* verify = object("verify");
  const auto* drilling = object("drilling");
  std::optional<double> error, sigma;
  if (drilling && drilling->contains("max_azi_error_deg") &&
      (*drilling)["max_azi_error_deg"].is_number() && (*drilling)["surveys"].is_array() &&
      !(*drilling)["surveys"].empty()) {
    error = (*drilling)["max_azi_error_deg"].get<double>();
    sigma = (*drilling)["surveys"].back().at("azi_sigma_deg").get<double>();
  } else if (nav && nav->contains("final_azimuth_error_deg") &&
             (*nav)["final_azimuth_error_deg"].is_number()) {
    error = std::abs((*nav)["final_azimuth_error_deg"].get<double>());
    sigma = need(*nav, "final_azimuth_sigma_deg", where + " nav").get<double>();
  }
  if (error && verify) {
    const auto logged = need(*verify, "capsule_samples", where + " verify").get<uint64_t>();
    if (logged > 0) {
      r.has_nav = true;
      r.azimuth_error_deg = r.azimuth_error_min_deg = r.azimuth_error_max_deg = *error;
      r.azimuth_sigma_deg = *sigma;
      const double n = static_cast<double>(logged);
      r.samples_lost_pct =
          100.0 * static_cast<double>(need(*verify, "missing", where).get<uint64_t>()) / n;
      r.backfilled_pct =
          100.0 * static_cast<double>(need(*verify, "backfilled", where).get<uint64_t>()) / n;
    }
    if (verify->contains("backfill_delay_s") && (*verify)["backfill_delay_s"].is_object()) {
      r.has_backfill_delay = true;
      r.backfill_delay_s =
          need((*verify)["backfill_delay_s"], "p50", where + " verify backfill_delay_s")
              .get<double>();
    }
  }
  if (drilling && drilling->contains("position_error_at_td_m") &&
      (*drilling)["position_error_at_td_m"].is_number()) {
    r.has_position = true;
    r.position_error_m = r.position_error_min_m = r.position_error_max_m =
        (*drilling)["position_error_at_td_m"].get<double>();
  }
  return r;
}

SweepRow aggregate_seed_rows(const std::string& value, const std::vector<SweepRow>& runs) {
  SweepRow out;
  out.value = value;
  std::vector<double> g, l, p50, p99, late, az, azs, lost, back, pos, delay;
  for (const auto& r : runs) {
    if (!r.ok) {
      if (out.exit_code == 0) out.exit_code = r.exit_code;
      continue;
    }
    if (r.has_nav) {
      az.push_back(r.azimuth_error_deg);
      azs.push_back(r.azimuth_sigma_deg);
      lost.push_back(r.samples_lost_pct);
      back.push_back(r.backfilled_pct);
    }
    if (r.has_position) pos.push_back(r.position_error_m);
    if (r.has_backfill_delay) delay.push_back(r.backfill_delay_s);
    g.push_back(r.goodput_bps);
    l.push_back(r.loss_pct);
    p50.push_back(r.latency_p50_ms);
    p99.push_back(r.latency_p99_ms);
    late.push_back(r.late_pct);
    out.sent += r.sent;
    out.delivered += r.delivered;
    out.retries += r.retries;
  }
  if (g.empty()) {
    out.ok = false;
    out.seeds = 0;
    if (out.exit_code == 0) out.exit_code = 1;
    return out;
  }
  out.ok = true;
  out.exit_code = 0;
  out.seeds = static_cast<int>(g.size());
  out.goodput_bps = relay::median(g);
  out.loss_pct = relay::median(l);
  out.latency_p50_ms = relay::median(p50);
  out.latency_p99_ms = relay::median(p99);
  out.late_pct = relay::median(late);
  out.goodput_min_bps = *std::min_element(g.begin(), g.end());
  out.goodput_max_bps = *std::max_element(g.begin(), g.end());
  out.loss_min_pct = *std::min_element(l.begin(), l.end());
  out.loss_max_pct = *std::max_element(l.begin(), l.end());
  if (!az.empty()) {
    out.has_nav = true;
    out.azimuth_error_deg = relay::median(az);
    out.azimuth_sigma_deg = relay::median(azs);
    out.samples_lost_pct = relay::median(lost);
    out.backfilled_pct = relay::median(back);
    out.azimuth_error_min_deg = *std::min_element(az.begin(), az.end());
    out.azimuth_error_max_deg = *std::max_element(az.begin(), az.end());
  }
  if (!delay.empty()) {
    out.has_backfill_delay = true;
    out.backfill_delay_s = relay::median(delay);
  }
  if (!pos.empty()) {
    out.has_position = true;
    out.position_error_m = relay::median(pos);
    out.position_error_min_m = *std::min_element(pos.begin(), pos.end());
    out.position_error_max_m = *std::max_element(pos.begin(), pos.end());
  }
  return out;
}

std::string sweep_csv(const std::string& variable, const std::vector<SweepRow>& rows) {
  if (variable.find_first_of(",\"\n\r") != std::string::npos)
    throw std::runtime_error(
        fmt::format("sweep CSV: variable name `{}` contains a comma, quote "
                    "or newline",
                    variable));
  const bool nav = std::any_of(rows.begin(), rows.end(), [](const SweepRow& r) {
    return r.has_nav || r.has_position || r.has_backfill_delay;
  });
  std::string out = variable + "," + kCsvFields +
                    (nav ? std::string(",") + kCsvNavFields + "," + kCsvNav2Fields : "") + "\n";
  for (const auto& r : rows) {
    if (r.value.find_first_of(",\"\n\r") != std::string::npos)
      throw std::runtime_error(
          fmt::format("sweep CSV: value `{}` contains a comma, quote or newline", r.value));
    const std::string nav_fields =
        !nav                ? ""
        : r.ok && r.has_nav ? fmt::format(",{},{},{},{},{},{}", r.azimuth_error_deg,
                                          r.azimuth_sigma_deg, r.samples_lost_pct, r.backfilled_pct,
                                          r.azimuth_error_min_deg, r.azimuth_error_max_deg)
                            : std::string(kCsvNavFieldCount, ',');
    const auto opt = [](bool has, double v) { return has ? fmt::format("{}", v) : std::string(); };
    const std::string nav2_fields =
        !nav   ? ""
        : r.ok ? fmt::format(",{},{},{},{}", opt(r.has_backfill_delay, r.backfill_delay_s),
                             opt(r.has_position, r.position_error_m),
                             opt(r.has_position, r.position_error_min_m),
                             opt(r.has_position, r.position_error_max_m))
               : std::string(kCsvNav2FieldCount, ',');
    if (r.ok)
      out +=
          fmt::format("{},ok,{},{},{},{},{},{},{},{},{},{},{},{},{},{}{}{}\n", r.value, r.exit_code,
                      r.sent, r.delivered, r.loss_pct, r.goodput_bps, r.latency_p50_ms,
                      r.latency_p99_ms, r.retries, r.late_pct, r.seeds, r.goodput_min_bps,
                      r.goodput_max_bps, r.loss_min_pct, r.loss_max_pct, nav_fields, nav2_fields);
    else
      out += fmt::format("{},failed,{},,,,,,,,,,,,,{}{}\n", r.value, r.exit_code, nav_fields,
                         nav2_fields);
  }
  return out;
}

std::vector<SweepRow> parse_sweep_csv(const std::string& text, std::string* variable) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("sweep CSV: empty (no header line)");
  const auto header = split(line, ',');
  const auto expected = split(kCsvFields, ',');
  const auto expected_v1 = split(kCsvFieldsV1, ',');
  const bool v2 = header.size() == expected.size() + 1 &&
                  std::equal(expected.begin(), expected.end(), header.begin() + 1);
  const bool v1 = header.size() == expected_v1.size() + 1 &&
                  std::equal(expected_v1.begin(), expected_v1.end(), header.begin() + 1);
  auto expected_v3 = expected;
  for (const auto& f : split(kCsvNavFields, ',')) expected_v3.push_back(f);
  const bool v3 = header.size() == expected_v3.size() + 1 &&
                  std::equal(expected_v3.begin(), expected_v3.end(), header.begin() + 1);
  auto expected_v4 = expected_v3;
  for (const auto& f : split(kCsvNav2Fields, ',')) expected_v4.push_back(f);
  const bool v4 = header.size() == expected_v4.size() + 1 &&
                  std::equal(expected_v4.begin(), expected_v4.end(), header.begin() + 1);
  const bool with_nav = v3 || v4;
  if (!v1 && !v2 && !v3 && !v4)
    throw std::runtime_error(
        fmt::format("sweep CSV line 1: header `{}` is not `<variable>,{}`", line, kCsvFields));
  if (variable) *variable = header[0];
  std::vector<SweepRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const auto f = split(line, ',');
    if (f.size() != header.size())
      throw std::runtime_error(fmt::format("sweep CSV line {}: {} fields, expected {}", line_no,
                                           f.size(), header.size()));
    auto num = [&](std::size_t i) {
      const auto v = parse_number(f[i]);
      if (!v)
        throw std::runtime_error(
            fmt::format("sweep CSV line {}, field {} (`{}`): `{}` is not a "
                        "number",
                        line_no, i + 1, header[i], f[i]));
      return *v;
    };
    auto count = [&](std::size_t i) {
      uint64_t v = 0;
      auto [p, ec] = std::from_chars(f[i].data(), f[i].data() + f[i].size(), v);
      if (ec != std::errc{} || p != f[i].data() + f[i].size())
        throw std::runtime_error(
            fmt::format("sweep CSV line {}, field {} (`{}`): `{}` is not a "
                        "count",
                        line_no, i + 1, header[i], f[i]));
      return v;
    };
    SweepRow r;
    r.value = f[0];
    if (f[1] != "ok" && f[1] != "failed")
      throw std::runtime_error(
          fmt::format("sweep CSV line {}: status `{}` is neither ok nor "
                      "failed",
                      line_no, f[1]));
    r.ok = f[1] == "ok";
    r.exit_code = static_cast<int>(num(2));
    if (r.ok) {
      r.sent = count(3);
      r.delivered = count(4);
      r.loss_pct = num(5);
      r.goodput_bps = num(6);
      r.latency_p50_ms = num(7);
      r.latency_p99_ms = num(8);
      r.retries = count(9);
      r.late_pct = num(10);
      if (with_nav && !f[16].empty()) {
        r.has_nav = true;
        r.azimuth_error_deg = num(16);
        r.azimuth_sigma_deg = num(17);
        r.samples_lost_pct = num(18);
        r.backfilled_pct = num(19);
        r.azimuth_error_min_deg = num(20);
        r.azimuth_error_max_deg = num(21);
      }
      if (v4 && !f[22].empty()) {
        r.has_backfill_delay = true;
        r.backfill_delay_s = num(22);
      }
      if (v4 && !f[23].empty()) {
        r.has_position = true;
        r.position_error_m = num(23);
        r.position_error_min_m = num(24);
        r.position_error_max_m = num(25);
      }
      if (v2 || with_nav) {
        r.seeds = static_cast<int>(count(11));
        r.goodput_min_bps = num(12);
        r.goodput_max_bps = num(13);
        r.loss_min_pct = num(14);
        r.loss_max_pct = num(15);
      } else {
        r.goodput_min_bps = r.goodput_max_bps = r.goodput_bps;
        r.loss_min_pct = r.loss_max_pct = r.loss_pct;
      }
    }
    rows.push_back(r);
  }
  return rows;
}

LinearAxis nice_axis(double data_min, double data_max, double px_lo, double px_hi,
                     int target_ticks) {
  if (!(data_min <= data_max)) std::swap(data_min, data_max);
  if (data_max - data_min <= 0.0) {
    const double pad = data_max == 0.0 ? 1.0 : std::abs(data_max) * 0.1;
    data_min -= data_min == 0.0 ? 0.0 : pad;
    data_max += pad;
  }
  const double raw = (data_max - data_min) / std::max(1, target_ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double step = (norm <= 1.0 ? 1.0 : norm <= 2.0 ? 2.0 : norm <= 5.0 ? 5.0 : 10.0) * mag;
  LinearAxis a;
  const double first = std::floor(data_min / step + 1e-9);
  const double last = std::ceil(data_max / step - 1e-9);
  a.lo = first * step;
  a.hi = last * step;
  a.px_lo = px_lo;
  a.px_hi = px_hi;
  const auto n = static_cast<int>(std::lround(last - first));
  for (int i = 0; i <= n; ++i) a.ticks.push_back((first + i) * step);
  return a;
}

// One line of a panel: a value per row (the median over seeds) and, when `lo`/`hi` are given,
// its spread as error bars.
struct PanelLine {
  const char* id;      // polyline id (tests and readers find the data by it)
  const char* legend;  // legend text
  const char* colour;
  const char* dash;  // stroke-dasharray, "" for a solid line
  double (*mid)(const SweepRow&);
  double (*lo)(const SweepRow&) = nullptr;
  double (*hi)(const SweepRow&) = nullptr;
};

// A panel under the main plot, data area from `top` to `bottom` (pixels), for the rows in `order`
// at x_px that `has` selects; `spread_class` names the error bars' group.
std::string series_panel(const std::vector<SweepRow>& rows, const std::vector<std::size_t>& order,
                         const std::vector<double>& x_px, double top, double bottom,
                         const char* y_label, const char* tick_class, const char* spread_class,
                         bool (*has)(const SweepRow&), const std::vector<PanelLine>& lines) {
  double data_max = 0.0;
  for (std::size_t i : order)
    if (has(rows[i]))
      for (const auto& l : lines)
        data_max = std::max({data_max, l.mid(rows[i]), l.hi ? l.hi(rows[i]) : 0.0});
  const auto ay = nice_axis(0.0, std::max(data_max, 0.1), bottom, top);
  const char* colour = lines.front().colour;
  std::string out = fmt::format(
      "<rect x=\"{0}\" y=\"{1}\" width=\"{2}\" height=\"{3}\" fill=\"none\" stroke=\"#000\"/>\n"
      "<text x=\"22\" y=\"{4}\" text-anchor=\"middle\" transform=\"rotate(-90 22 {4})\" "
      "fill=\"{5}\">{6}</text>\n",
      kLeft, top, kRight - kLeft, bottom - top, (top + bottom) / 2, colour, y_label);
  for (double t : ay.ticks)
    out += fmt::format(
        "<line x1=\"{0}\" y1=\"{1:.2f}\" x2=\"{2}\" y2=\"{1:.2f}\" stroke=\"#000\"/>\n"
        "<line x1=\"{2}\" y1=\"{1:.2f}\" x2=\"{3}\" y2=\"{1:.2f}\" stroke=\"#ddd\"/>\n"
        "<text class=\"{6}\" x=\"{4}\" y=\"{1:.2f}\" text-anchor=\"end\" "
        "dominant-baseline=\"middle\">{5}</text>\n",
        kLeft - 5, ay.to_px(t), kLeft, kRight, kLeft - 8, tick_text(t), tick_class);
  // Legend entries right-aligned on the data area: a 30 px sample, then the text at ~7 px a
  // character (12 px sans-serif).
  const auto legend_w = [](const PanelLine& l) {
    return 50.0 + 7.0 * static_cast<double>(std::strlen(l.legend));
  };
  double legend_x = kRight;
  for (const auto& l : lines) legend_x -= legend_w(l);
  for (const auto& l : lines) {
    std::string pts;
    for (std::size_t i : order) {
      if (!has(rows[i])) continue;
      const double x = x_px[i], y = ay.to_px(l.mid(rows[i]));
      pts += fmt::format("{}{:.2f},{:.2f}", pts.empty() ? "" : " ", x, y);
      if (!l.lo) continue;
      out += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3.5\" fill=\"{}\"/>\n", x, y,
                         l.colour);
      const double lo = l.lo(rows[i]), hi = l.hi(rows[i]);
      if (hi > lo)
        out += fmt::format(
            "<g class=\"{5}\" stroke=\"{6}\" stroke-width=\"1.5\"><line "
            "x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{0:.2f}\" y2=\"{2:.2f}\"/><line x1=\"{3:.2f}\" "
            "y1=\"{1:.2f}\" x2=\"{4:.2f}\" y2=\"{1:.2f}\"/><line x1=\"{3:.2f}\" y1=\"{2:.2f}\" "
            "x2=\"{4:.2f}\" y2=\"{2:.2f}\"/></g>\n",
            x, ay.to_px(lo), ay.to_px(hi), x - 4, x + 4, spread_class, l.colour);
    }
    out += fmt::format(
        "<polyline id=\"{}\" points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{}/>\n"
        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"2\"{}/>\n"
        "<text x=\"{}\" y=\"{}\">{}</text>\n",
        l.id, pts, l.colour, l.lo ? 2.0 : 1.5,
        *l.dash ? fmt::format(" stroke-dasharray=\"{}\"", l.dash) : std::string(), legend_x,
        top - 10, legend_x + 30, top - 10, l.colour,
        *l.dash ? fmt::format(" stroke-dasharray=\"{}\"", l.dash) : std::string(), legend_x + 36,
        top - 6, l.legend);
    legend_x += legend_w(l);
  }
  return out;
}

// Azimuth error (median, min..max over seeds) and its 1 sigma.
std::string azimuth_panel(const std::vector<SweepRow>& rows, const std::vector<std::size_t>& order,
                          const std::vector<double>& x_px) {
  return series_panel(rows, order, x_px, kNavTop, kNavBottom, "azimuth (deg)", "tick-azimuth",
                      "spread-azimuth", [](const SweepRow& r) { return r.has_nav; },
                      {{"azimuth-error", "|azimuth error|", "#2ca02c", "",
                        [](const SweepRow& r) { return r.azimuth_error_deg; },
                        [](const SweepRow& r) { return r.azimuth_error_min_deg; },
                        [](const SweepRow& r) { return r.azimuth_error_max_deg; }},
                       {"azimuth-sigma", "1 sigma", "#9467bd", "4 3",
                        [](const SweepRow& r) { return r.azimuth_sigma_deg; }}});
}

// The last survey's position error against the well path (median, min..max over seeds), in the
// panel below the azimuth's.
std::string position_panel(const std::vector<SweepRow>& rows, const std::vector<std::size_t>& order,
                           const std::vector<double>& x_px) {
  return series_panel(rows, order, x_px, kNavTop + kNavPanel, kNavBottom + kNavPanel,
                      "position at TD (m)", "tick-position", "spread-position",
                      [](const SweepRow& r) { return r.has_position; },
                      {{"position-error", "survey position error at TD", "#8c564b", "",
                        [](const SweepRow& r) { return r.position_error_m; },
                        [](const SweepRow& r) { return r.position_error_min_m; },
                        [](const SweepRow& r) { return r.position_error_max_m; }}});
}

std::string sweep_svg(const std::string& variable, const std::vector<SweepRow>& rows) {
  // x positions: numeric when every value is a number, else one slot per row.
  std::vector<double> xs;
  bool numeric = !rows.empty();
  for (const auto& r : rows) {
    const auto v = parse_number(r.value);
    if (!v) numeric = false;
    xs.push_back(v.value_or(0.0));
  }
  std::vector<double> x_px(rows.size());
  std::string x_ticks;
  if (numeric) {
    const auto [mn, mx] = std::minmax_element(xs.begin(), xs.end());
    const auto ax = nice_axis(*mn, *mx, kLeft, kRight);
    for (std::size_t i = 0; i < rows.size(); ++i) x_px[i] = ax.to_px(xs[i]);
    for (double t : ax.ticks)
      x_ticks += fmt::format(
          "<line x1=\"{0:.2f}\" y1=\"{1}\" x2=\"{0:.2f}\" y2=\"{2}\" stroke=\"#000\"/>\n"
          "<text class=\"tick-x\" x=\"{0:.2f}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>\n",
          ax.to_px(t), kBottom, kBottom + 5, kBottom + 20, tick_text(t));
  } else {
    const double n = static_cast<double>(std::max<std::size_t>(rows.size(), 1));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      x_px[i] = kLeft + (static_cast<double>(i) + 0.5) / n * (kRight - kLeft);
      x_ticks += fmt::format(
          "<line x1=\"{0:.2f}\" y1=\"{1}\" x2=\"{0:.2f}\" y2=\"{2}\" stroke=\"#000\"/>\n"
          "<text class=\"tick-x\" x=\"{0:.2f}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>\n",
          x_px[i], kBottom, kBottom + 5, kBottom + 20, xml_escape(rows[i].value));
    }
  }

  double g_max = 0.0, l_max = 0.0;
  for (const auto& r : rows)
    if (r.ok) {
      g_max = std::max({g_max, r.goodput_bps / 1000.0, r.goodput_max_bps / 1000.0});
      l_max = std::max({l_max, r.loss_pct, r.loss_max_pct});
    }
  const auto gy = nice_axis(0.0, g_max, kBottom, kTop);
  const auto ly = nice_axis(0.0, std::max(l_max, 1.0), kBottom, kTop);

  // Successful runs in x order (numeric) or given order (categories).
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].ok) order.push_back(i);
  if (numeric)
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return xs[a] < xs[b]; });
  std::string g_pts, l_pts, marks;
  for (std::size_t i : order) {
    const double gx = x_px[i], gyp = gy.to_px(rows[i].goodput_bps / 1000.0);
    const double lyp = ly.to_px(rows[i].loss_pct);
    g_pts += fmt::format("{}{:.2f},{:.2f}", g_pts.empty() ? "" : " ", gx, gyp);
    l_pts += fmt::format("{}{:.2f},{:.2f}", l_pts.empty() ? "" : " ", gx, lyp);
    marks += fmt::format(
        "<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3.5\" fill=\"#1f77b4\"/>\n"
        "<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"7\" height=\"7\" fill=\"#d62728\"/>\n",
        gx, gyp, gx - 3.5, lyp - 3.5);
    // The spread over seeds: a bar from min to max with caps.
    auto bar = [&](const char* cls, const char* colour, double lo_px, double hi_px, double dx) {
      marks += fmt::format(
          "<g class=\"{0}\" stroke=\"{1}\" stroke-width=\"1.5\"><line x1=\"{2:.2f}\" "
          "y1=\"{3:.2f}\" x2=\"{2:.2f}\" y2=\"{4:.2f}\"/><line x1=\"{5:.2f}\" y1=\"{3:.2f}\" "
          "x2=\"{6:.2f}\" y2=\"{3:.2f}\"/><line x1=\"{5:.2f}\" y1=\"{4:.2f}\" x2=\"{6:.2f}\" "
          "y2=\"{4:.2f}\"/></g>\n",
          cls, colour, gx + dx, lo_px, hi_px, gx + dx - 4, gx + dx + 4);
    };
    if (rows[i].goodput_max_bps > rows[i].goodput_min_bps)
      bar("spread-goodput", "#1f77b4", gy.to_px(rows[i].goodput_min_bps / 1000.0),
          gy.to_px(rows[i].goodput_max_bps / 1000.0), -2.0);
    if (rows[i].loss_max_pct > rows[i].loss_min_pct)
      bar("spread-loss", "#d62728", ly.to_px(rows[i].loss_min_pct), ly.to_px(rows[i].loss_max_pct),
          2.0);
  }
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (!rows[i].ok)
      marks += fmt::format(
          "<text class=\"failed\" x=\"{0:.2f}\" y=\"{1:.2f}\" text-anchor=\"middle\" "
          "fill=\"#d62728\" font-weight=\"bold\">&#215;</text>\n"
          "<text x=\"{0:.2f}\" y=\"{2:.2f}\" text-anchor=\"middle\" fill=\"#d62728\" "
          "font-size=\"10\">failed (exit {3})</text>\n",
          x_px[i], kBottom - 4, kBottom + 34, rows[i].exit_code);

  std::string y_ticks;
  for (double t : gy.ticks)
    y_ticks += fmt::format(
        "<line x1=\"{0}\" y1=\"{1:.2f}\" x2=\"{2}\" y2=\"{1:.2f}\" stroke=\"#000\"/>\n"
        "<line x1=\"{3}\" y1=\"{1:.2f}\" x2=\"{4}\" y2=\"{1:.2f}\" stroke=\"#ddd\"/>\n"
        "<text class=\"tick-goodput\" x=\"{5}\" y=\"{1:.2f}\" text-anchor=\"end\" "
        "dominant-baseline=\"middle\">{6}</text>\n",
        kLeft - 5, gy.to_px(t), kLeft, kLeft, kRight, kLeft - 8, tick_text(t));
  for (double t : ly.ticks)
    y_ticks += fmt::format(
        "<line x1=\"{0}\" y1=\"{1:.2f}\" x2=\"{2}\" y2=\"{1:.2f}\" stroke=\"#000\"/>\n"
        "<text class=\"tick-loss\" x=\"{3}\" y=\"{1:.2f}\" text-anchor=\"start\" "
        "dominant-baseline=\"middle\">{4}</text>\n",
        kRight, ly.to_px(t), kRight + 5, kRight + 8, tick_text(t));

  const bool nav =
      std::any_of(rows.begin(), rows.end(), [](const SweepRow& r) { return r.ok && r.has_nav; });
  const bool drill = std::any_of(rows.begin(), rows.end(),
                                 [](const SweepRow& r) { return r.ok && r.has_position; });
  const int panels = drill ? 2 : nav ? 1 : 0;  // the position panel sits below the azimuth's place
  std::string svg = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"{0}\" height=\"{1}\" "
      "viewBox=\"0 0 {0} {1}\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<title>ridanet sweep: goodput and loss against {2}</title>\n"
      "<rect x=\"0\" y=\"0\" width=\"{0}\" height=\"{1}\" fill=\"#fff\"/>\n"
      "<text x=\"{3}\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">ridanet sweep: goodput "
      "and loss against {2}</text>\n",
      kWidth, kHeight + kNavPanel * panels, xml_escape(variable), (kLeft + kRight) / 2);
  svg += y_ticks;
  svg += x_ticks;
  svg += fmt::format(
      "<rect x=\"{0}\" y=\"{1}\" width=\"{2}\" height=\"{3}\" fill=\"none\" stroke=\"#000\"/>\n",
      kLeft, kTop, kRight - kLeft, kBottom - kTop);
  svg += fmt::format(
      "<text x=\"{0}\" y=\"{1}\" text-anchor=\"middle\">{2}</text>\n"
      "<text x=\"22\" y=\"{3}\" text-anchor=\"middle\" transform=\"rotate(-90 22 {3})\" "
      "fill=\"#1f77b4\">goodput (kb/s)</text>\n"
      "<text x=\"{4}\" y=\"{3}\" text-anchor=\"middle\" transform=\"rotate(90 {4} {3})\" "
      "fill=\"#d62728\">loss (%)</text>\n",
      (kLeft + kRight) / 2, kHeight - 30, xml_escape(axis_label(variable)), (kTop + kBottom) / 2,
      kWidth - 30);
  if (!g_pts.empty())
    svg += fmt::format(
        "<polyline id=\"goodput\" points=\"{}\" fill=\"none\" stroke=\"#1f77b4\" "
        "stroke-width=\"2\"/>\n<polyline id=\"loss\" points=\"{}\" fill=\"none\" "
        "stroke=\"#d62728\" stroke-width=\"2\" stroke-dasharray=\"6 4\"/>\n",
        g_pts, l_pts);
  else
    svg += fmt::format(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"#d62728\">no "
        "successful run</text>\n",
        (kLeft + kRight) / 2, (kTop + kBottom) / 2);
  svg += marks;
  // Legend, above the data area on the right.
  svg += fmt::format(
      "<line x1=\"{0}\" y1=\"44\" x2=\"{1}\" y2=\"44\" stroke=\"#1f77b4\" stroke-width=\"2\"/>\n"
      "<text x=\"{2}\" y=\"48\">goodput</text>\n"
      "<line x1=\"{3}\" y1=\"44\" x2=\"{4}\" y2=\"44\" stroke=\"#d62728\" stroke-width=\"2\" "
      "stroke-dasharray=\"6 4\"/>\n<text x=\"{5}\" y=\"48\">loss</text>\n",
      kRight - 190, kRight - 160, kRight - 154, kRight - 90, kRight - 60, kRight - 54);
  if (nav) svg += azimuth_panel(rows, order, x_px);
  if (drill) svg += position_panel(rows, order, x_px);
  svg += "</svg>\n";
  return svg;
}

}  // namespace ridanet::cli
