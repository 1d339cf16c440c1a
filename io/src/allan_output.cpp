#include "gyronoise/io/allan_output.hpp"

#include "gyronoise/analysis/noise_id.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <stdexcept>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "bag_axes_output.hpp"

namespace gyronoise::io {
namespace {

using analysis::AllanPoint;

// The Allan engine guarantees finite results; a NaN here is a bug upstream, not bad input.
void expect_finite(const AllanPoint& p) {
  GYRONOISE_EXPECTS(std::isfinite(p.tau_s) && std::isfinite(p.deviation) &&
                    std::isfinite(p.ci_low) && std::isfinite(p.ci_high) && std::isfinite(p.edf));
}

std::string kind_name(SampleKind kind) { return kind == SampleKind::rate ? "rate" : "angle"; }

using NoiseIdMode = analysis::NoiseIdPolicy::Mode;

std::string noise_id_text(const AllanReport& r) {
  switch (r.noise_id) {
    case NoiseIdMode::automatic:
      return "automatic (lag-1 autocorrelation; where fewer than " + std::to_string(analysis::kTrustedAverages) +
             " tau-averages remain, never above the shorter taus' alpha)";
    case NoiseIdMode::stable32: return "Stable32's (lag-1 autocorrelation at each tau alone)";
    case NoiseIdMode::per_tau: return "given per tau";
    case NoiseIdMode::fixed: break;
  }
  return "fixed alpha = " + std::to_string(r.fixed_alpha);
}

std::string noise_id_key(NoiseIdMode mode) {
  switch (mode) {
    case NoiseIdMode::automatic: return "auto";
    case NoiseIdMode::stable32: return "stable32";
    case NoiseIdMode::per_tau: return "per_tau";
    case NoiseIdMode::fixed: break;
  }
  return "fixed";
}

std::string pad_left(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

// -------- table

std::string table_preamble(const AllanReport& r) {
  std::string out;
  // Headerless files name their columns "column N" already.
  const bool numbered = r.data_column.starts_with("column ");
  out += "# gyronoise allan: " + r.source + ", " + (numbered ? "" : "column ") + r.data_column + "\n";
  out += "# " + std::string(r.input_kind == SampleKind::rate ? "rate" : "angle (phase)") +
         " record in " + r.input_unit + ", " +
         std::to_string(r.samples) + " samples, tau0 = " + text::number(r.sample_interval_s, 6) +
         " s\n";
  out += "# confidence " + text::number(r.confidence, 4) + " (two-sided), noise id " +
         noise_id_text(r) + "\n";
  return out;
}

// Appends cells right-aligned in their widths (appending, rather than chaining
// "literal" + temporary, also avoids a GCC 12 -Wrestrict false positive).
void append_row(std::string& out, char lead, std::initializer_list<std::pair<std::string, std::size_t>> cells) {
  out += lead;
  for (const auto& [text, width] : cells) out += pad_left(text, width);
  out += '\n';
}

std::string table_block(const ReportedCurve& c) {
  const std::string u = " [" + c.unit + "]";
  std::string out = "\n# ";
  out += analysis::name(c.curve.estimator);
  out += ": ";
  out += analysis::title(c.curve.estimator);
  out += ", in ";
  out += c.unit;
  out += '\n';
  // Columns are at least as wide as their header, which carries the unit.
  const std::string h_low = "ci_low" + u, h_dev = "deviation" + u, h_high = "ci_high" + u;
  const std::size_t w_low = std::max<std::size_t>(13, h_low.size() + 2);
  const std::size_t w_dev = std::max<std::size_t>(13, h_dev.size() + 2);
  const std::size_t w_high = std::max<std::size_t>(13, h_high.size() + 2);
  append_row(out, '#', {{"tau [s]", 13}, {"m", 10}, {"n", 10}, {"alpha", 7}, {"edf", 11},
                        {h_low, w_low}, {h_dev, w_dev}, {h_high, w_high}});
  for (const AllanPoint& p : c.curve.points) {
    expect_finite(p);
    append_row(out, ' ',
               {{text::scientific(p.tau_s, 4), 13}, {std::to_string(p.m), 10},
                {std::to_string(p.n_terms), 10}, {std::to_string(p.alpha), 7},
                {text::number(p.edf, 4), 11}, {text::scientific(p.ci_low, 4), w_low},
                {text::scientific(p.deviation, 4), w_dev}, {text::scientific(p.ci_high, 4), w_high}});
  }
  return out;
}

// -------- json

nlohmann::ordered_json point_json(const AllanPoint& p) {
  expect_finite(p);
  nlohmann::ordered_json j;
  j["tau_s"] = p.tau_s;
  j["m"] = p.m;
  j["n"] = p.n_terms;
  j["deviation"] = p.deviation;
  j["ci_low"] = p.ci_low;
  j["ci_high"] = p.ci_high;
  j["edf"] = p.edf;
  j["alpha"] = p.alpha;
  return j;
}

}  // namespace

std::string_view name(AllanOutputFormat format) {
  switch (format) {
    case AllanOutputFormat::table: return "table";
    case AllanOutputFormat::csv: return "csv";
    case AllanOutputFormat::json: return "json";
  }
  return "?";
}

AllanOutputFormat parse_allan_output_format(std::string_view text) {
  for (auto f : {AllanOutputFormat::table, AllanOutputFormat::csv, AllanOutputFormat::json})
    if (text == name(f)) return f;
  throw InputError("unknown output format; choose table, csv or json",
                   {.source = "--output", .value = std::string(text)});
}

std::string format_allan_table(const AllanReport& report) {
  std::string out = table_preamble(report);
  for (const ReportedCurve& c : report.curves) out += table_block(c);
  return out;
}

std::string format_allan_csv(const AllanReport& report) {
  std::string out = "estimator,unit,tau_s,m,n,deviation,ci_low,ci_high,edf,alpha\n";
  for (const ReportedCurve& c : report.curves) {
    const std::string prefix = std::string(analysis::name(c.curve.estimator)) + "," + c.unit + ",";
    for (const AllanPoint& p : c.curve.points) {
      expect_finite(p);
      out += prefix + text::number(p.tau_s) + "," + std::to_string(p.m) + "," +
             std::to_string(p.n_terms) + "," + text::number(p.deviation) + "," + text::number(p.ci_low) +
             "," + text::number(p.ci_high) + "," + text::number(p.edf) + "," + std::to_string(p.alpha) + "\n";
    }
  }
  return out;
}

namespace {
nlohmann::ordered_json allan_json(const AllanReport& report) {
  nlohmann::ordered_json root;
  root["source"] = report.source;
  root["data_column"] = report.data_column;
  root["input_kind"] = kind_name(report.input_kind);
  root["input_unit"] = report.input_unit;
  root["samples"] = report.samples;
  root["sample_interval_s"] = report.sample_interval_s;
  root["confidence"] = report.confidence;
  root["noise_id"] = noise_id_key(report.noise_id);
  if (report.noise_id == NoiseIdMode::fixed) root["alpha"] = report.fixed_alpha;
  nlohmann::ordered_json estimators = nlohmann::ordered_json::object();
  for (const ReportedCurve& c : report.curves) {
    nlohmann::ordered_json entry;
    entry["title"] = std::string(analysis::title(c.curve.estimator));
    entry["unit"] = c.unit;
    entry["points"] = nlohmann::ordered_json::array();
    for (const AllanPoint& p : c.curve.points) entry["points"].push_back(point_json(p));
    estimators[std::string(analysis::name(c.curve.estimator))] = std::move(entry);
  }
  root["estimators"] = std::move(estimators);
  return root;
}
}  // namespace

std::string format_allan_json(const AllanReport& report) { return allan_json(report).dump(2) + "\n"; }

// -------- bags: one report per axis

namespace {
detail::BagHeading heading_of(const BagAllanReport& bag) { return {bag.source, bag.format, bag.topic, bag.stamps}; }

/// Each axis's single-record output by `single` (bag_axes_output.hpp's forms).
template <class Single>
auto axis_outputs(const BagAllanReport& bag, Single&& single) {
  std::vector<detail::AxisOutput<decltype(single(bag.axes.front().report))>> out;
  for (const AxisAllanReport& a : bag.axes) out.push_back({a.axis, single(a.report)});
  return out;
}
}  // namespace

std::string format_allan_bag_table(const BagAllanReport& bag) {
  return detail::bag_table("allan", heading_of(bag), axis_outputs(bag, format_allan_table));
}

std::string format_allan_bag_csv(const BagAllanReport& bag) {
  // One fixed header: the axes' CSVs cannot disagree.
  return detail::bag_csv(axis_outputs(bag, format_allan_csv), [](std::size_t) -> std::logic_error {
    return std::logic_error("allan CSV headers differ");
  });
}

std::string format_allan_bag_json(const BagAllanReport& bag) {
  return detail::bag_json(heading_of(bag), axis_outputs(bag, allan_json)).dump(2) + "\n";
}

std::string format_allan_bag(const BagAllanReport& bag, AllanOutputFormat format) {
  switch (format) {
    case AllanOutputFormat::table: return format_allan_bag_table(bag);
    case AllanOutputFormat::csv: return format_allan_bag_csv(bag);
    case AllanOutputFormat::json: return format_allan_bag_json(bag);
  }
  return {};
}

std::string format_allan(const AllanReport& report, AllanOutputFormat format) {
  switch (format) {
    case AllanOutputFormat::table: return format_allan_table(report);
    case AllanOutputFormat::csv: return format_allan_csv(report);
    case AllanOutputFormat::json: return format_allan_json(report);
  }
  return {};
}

}  // namespace gyronoise::io
