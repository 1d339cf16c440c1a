#include "gyronoise/io/davar_output.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <utility>

#include <nlohmann/json.hpp>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/io/atomic_file.hpp"
#include "bag_axes_output.hpp"

namespace gyronoise::io {
namespace {

using analysis::AllanPoint;
using analysis::TermEstimate;
using analysis::TrackPoint;
using Json = nlohmann::ordered_json;


double window_centre_s(const DavarReport& r, std::size_t k) {
  const analysis::DavarWindow& w = r.surface.windows[k];
  // The time of the window's middle sample, as t_s is the time of the analysis sample.
  return r.time_offset_s + static_cast<double>(w.start + (w.length - 1) / 2) * r.sample_interval_s;
}

const TermEstimate& estimate(const TrackPoint& p, NoiseTerm t) { return p.terms[static_cast<std::size_t>(t)]; }

/// A coefficient cell is written when the window's fit succeeded and the term was in its model.
bool has_value(const TrackPoint& p, NoiseTerm t) { return p.ok && estimate(p, t).fitted; }

std::string unit_suffix(NoiseTerm t) { return " [" + std::string(conventional_unit_symbol(t)) + "]"; }

std::string pad_left(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

// Appends cells right-aligned in their widths (appending, rather than chaining
// "literal" + temporary, avoids a GCC 12 -Wrestrict false positive).
void append_row(std::string& out, char lead, std::initializer_list<std::pair<std::string, std::size_t>> cells) {
  out += lead;
  for (const auto& [text, width] : cells) out += pad_left(text, width);
  out += '\n';
}

double median(std::vector<double> v) {
  GYRONOISE_EXPECTS(!v.empty());
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

// -------- table

std::string run_lines(const DavarReport& r) {
  const bool numbered = r.data_column.starts_with("column ");
  std::string out = "# gyronoise davar: " + r.source + ", " + (numbered ? "" : "column ") + r.data_column + "\n";
  out += "# " + std::string(r.input_kind == SampleKind::rate ? "rate" : "angle (phase)") + " record in " +
         r.input_unit + ", " + std::to_string(r.samples) + " samples, tau0 = " + text::number(r.sample_interval_s, 6) +
         " s\n";
  out += "# " + std::string(analysis::name(r.surface.estimator)) + " in " + r.deviation_unit + ", confidence " +
         text::number(r.confidence, 4) + " (two-sided)\n";
  return out;
}

std::string window_lines(const DavarReport& r) {
  const auto& w = r.surface.windows;
  long shortest = w.front().length, longest = w.front().length;
  for (const auto& x : w) {
    shortest = std::min(shortest, x.length);
    longest = std::max(longest, x.length);
  }
  std::string out = "# windows: " + r.window_rule + ", placement " + std::string(analysis::name(r.placement)) +
                    "; lengths " + std::to_string(shortest) + " .. " + std::to_string(longest) + " samples (" +
                    text::number(static_cast<double>(shortest) * r.sample_interval_s, 6) + " .. " +
                    text::number(static_cast<double>(longest) * r.sample_interval_s, 6) + " s)\n";
  out += "# " + std::to_string(w.size()) + " analysis times every " + std::to_string(r.step_samples) + " samples (" +
         text::number(static_cast<double>(r.step_samples) * r.sample_interval_s, 6) + " s), t = " +
         text::number(r.time_s(0), 8) + " .. " + text::number(r.time_s(w.size() - 1), 8) + " s\n";
  if (!r.index.empty()) {
    const auto [lo, hi] = std::minmax_element(r.index.begin(), r.index.end());
    out += "# fluctuation index " + r.index_name + ": " + text::number(*lo, 4) + " .. " + text::number(*hi, 4) +
           ", median " + text::number(median(r.index), 4) + "\n";
  }
  return out;
}

/// Per tau (by m) the median, least and largest deviation over the windows that have it.
std::string tau_block(const DavarReport& r) {
  std::vector<long> ms;
  std::vector<std::vector<double>> values;
  std::vector<double> taus;
  r.surface.for_each_point([&](std::size_t, std::size_t, const AllanPoint& p) {
    const auto at = std::lower_bound(ms.begin(), ms.end(), p.m);
    const auto i = static_cast<std::size_t>(at - ms.begin());
    if (at == ms.end() || *at != p.m) {
      ms.insert(at, p.m);
      taus.insert(taus.begin() + static_cast<std::ptrdiff_t>(i), p.tau_s);
      values.insert(values.begin() + static_cast<std::ptrdiff_t>(i), std::vector<double>{});
    }
    values[i].push_back(p.deviation);
  });
  const std::string u = " [" + r.deviation_unit + "]";
  std::string out = "\n# deviation over the windows, per tau\n";
  append_row(out, '#', {{"tau [s]", 12}, {"m", 9}, {"windows", 9}, {"least" + u, 18}, {"median" + u, 18},
                        {"largest" + u, 18}});
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const auto [lo, hi] = std::minmax_element(values[i].begin(), values[i].end());
    append_row(out, ' ',
               {{text::scientific(taus[i], 4), 12}, {std::to_string(ms[i]), 9}, {std::to_string(values[i].size()), 9},
                {text::scientific(*lo, 4), 18}, {text::scientific(median(values[i]), 4), 18},
                {text::scientific(*hi, 4), 18}});
  }
  return out;
}

std::string tracks_block(const analysis::CoefficientTracks& tracks) {
  std::size_t failed = 0;
  for (const TrackPoint& p : tracks.points) failed += p.ok ? 0 : 1;
  std::string out = "\n# coefficient tracks (weighted fit of each window's curve, " +
                    text::number(100 * tracks.confidence, 4) + " % intervals); " + std::to_string(failed) +
                    " of " + std::to_string(tracks.points.size()) + " windows could not be fitted\n";
  append_row(out, '#', {{"term", 5}, {"unit", 14}, {"median", 13}, {"least", 13}, {"largest", 13}, {"resolved in", 22}});
  for (const NoiseTerm t : tracks.terms) {
    std::vector<double> resolved;
    std::size_t fitted = 0;
    for (const TrackPoint& p : tracks.points) {
      if (!has_value(p, t)) continue;
      ++fitted;
      if (estimate(p, t).resolved) resolved.push_back(to_conventional(t, estimate(p, t).value));
    }
    std::string med = "-", lo = "-", hi = "-";
    if (!resolved.empty()) {
      const auto [l, h] = std::minmax_element(resolved.begin(), resolved.end());
      med = text::number(median(resolved), 4);
      lo = text::number(*l, 4);
      hi = text::number(*h, 4);
    }
    append_row(out, ' ',
               {{std::string(symbol(t)), 5}, {std::string(conventional_unit_symbol(t)), 14}, {med, 13}, {lo, 13}, {hi, 13},
                {std::to_string(resolved.size()) + " of " + std::to_string(fitted) + " windows", 22}});
  }
  out += "# median, least and largest over the windows that resolve the term; an unresolved window "
         "gives only an upper bound (tracks.csv)\n";
  return out;
}

// -------- CSV cells

std::string cell(double v) { return text::number(v); }

void append_coefficient_cells(std::string& row, const TrackPoint& p, NoiseTerm t) {
  if (!has_value(p, t)) {
    row += ",,,,";
    return;
  }
  const TermEstimate& e = estimate(p, t);
  for (const double v : {e.value, e.ci_low, e.ci_high}) {
    row += ',';
    row += cell(to_conventional(t, v));
  }
  row += e.resolved ? ",1" : ",0";
}

// -------- JSON columns

Json coefficient_json(const analysis::CoefficientTracks& tracks, NoiseTerm t) {
  Json value = Json::array(), low = Json::array(), high = Json::array(), resolved = Json::array();
  for (const TrackPoint& p : tracks.points) {
    if (!has_value(p, t)) {
      value.push_back(nullptr);
      low.push_back(nullptr);
      high.push_back(nullptr);
      resolved.push_back(nullptr);
      continue;
    }
    const TermEstimate& e = estimate(p, t);
    value.push_back(to_conventional(t, e.value));
    low.push_back(to_conventional(t, e.ci_low));
    high.push_back(to_conventional(t, e.ci_high));
    resolved.push_back(e.resolved);
  }
  Json j;
  j["unit"] = std::string(conventional_unit_symbol(t));
  j["value"] = std::move(value);
  j["ci_low"] = std::move(low);
  j["ci_high"] = std::move(high);
  j["resolved"] = std::move(resolved);
  return j;
}

Json tracks_json(const analysis::CoefficientTracks& tracks) {
  Json j;
  j["confidence"] = tracks.confidence;
  Json terms = Json::object();
  for (const NoiseTerm t : tracks.terms) terms[std::string(symbol(t))] = coefficient_json(tracks, t);
  j["terms"] = std::move(terms);
  Json ok = Json::array(), chi2 = Json::array();
  for (const TrackPoint& p : tracks.points) {
    ok.push_back(p.ok);
    if (p.ok) chi2.push_back(p.chi2_per_dof);
    else chi2.push_back(nullptr);
  }
  j["fit_ok"] = std::move(ok);
  j["chi2_per_dof"] = std::move(chi2);
  return j;
}

Json windows_json(const DavarReport& r) {
  Json t = Json::array(), length = Json::array(), index = Json::array(), centre = Json::array();
  for (std::size_t k = 0; k < r.surface.windows.size(); ++k) {
    t.push_back(r.time_s(k));
    length.push_back(r.surface.windows[k].length);
    index.push_back(r.index[k]);
    centre.push_back(window_centre_s(r, k));
  }
  Json j;
  j["t_s"] = std::move(t);
  j["window_samples"] = std::move(length);
  j["index"] = std::move(index);
  j["window_centre_s"] = std::move(centre);
  return j;
}

Json surface_json(const DavarReport& r) {
  Json t = Json::array(), length = Json::array(), tau = Json::array(), m = Json::array(), n = Json::array(),
       dev = Json::array(), low = Json::array(), high = Json::array(), edf = Json::array(), alpha = Json::array();
  for (std::size_t k = 0; k < r.surface.windows.size(); ++k)
    for (const AllanPoint& p : r.surface.window_points(k)) {
      t.push_back(r.time_s(k));
      length.push_back(r.surface.windows[k].length);
      tau.push_back(p.tau_s);
      m.push_back(p.m);
      n.push_back(p.n_terms);
      dev.push_back(p.deviation);
      low.push_back(p.ci_low);
      high.push_back(p.ci_high);
      edf.push_back(p.edf);
      alpha.push_back(p.alpha);
    }
  Json j;
  j["t_s"] = std::move(t);
  j["window_samples"] = std::move(length);
  j["tau_s"] = std::move(tau);
  j["m"] = std::move(m);
  j["n"] = std::move(n);
  j["deviation"] = std::move(dev);
  j["ci_low"] = std::move(low);
  j["ci_high"] = std::move(high);
  j["edf"] = std::move(edf);
  j["alpha"] = std::move(alpha);
  return j;
}

bool finite_estimate(const TermEstimate& e) {
  return std::isfinite(e.value) && std::isfinite(e.ci_low) && std::isfinite(e.ci_high);
}

}  // namespace

double DavarReport::time_s(std::size_t k) const {
  return time_offset_s + static_cast<double>(surface.windows[k].centre) * sample_interval_s;
}

void DavarReport::check() const {
  const std::size_t windows = surface.windows.size();
  GYRONOISE_EXPECTS(windows > 0 && surface.first_point.size() == windows + 1);
  GYRONOISE_EXPECTS(surface.deviations.size() == surface.ms.size() * windows);
  GYRONOISE_EXPECTS(index.size() == windows);
  for (const double v : index) GYRONOISE_EXPECTS(std::isfinite(v));
  surface.for_each_point([](std::size_t, std::size_t, const AllanPoint& p) {
    GYRONOISE_EXPECTS(std::isfinite(p.tau_s) && std::isfinite(p.deviation) && std::isfinite(p.ci_low) &&
                      std::isfinite(p.ci_high) && std::isfinite(p.edf));
  });
  if (!tracks) return;
  GYRONOISE_EXPECTS(tracks->points.size() == windows);
  for (const TrackPoint& p : tracks->points) {
    if (!p.ok) continue;
    GYRONOISE_EXPECTS(std::isfinite(p.chi2_per_dof));
    for (const NoiseTerm t : tracks->terms)
      if (estimate(p, t).fitted) GYRONOISE_EXPECTS(finite_estimate(estimate(p, t)));
  }
}

std::string_view name(DavarOutputFormat format) {
  switch (format) {
    case DavarOutputFormat::table: return "table";
    case DavarOutputFormat::csv: return "csv";
    case DavarOutputFormat::json: return "json";
  }
  return "?";
}

DavarOutputFormat parse_davar_output_format(std::string_view text) {
  for (auto f : {DavarOutputFormat::table, DavarOutputFormat::csv, DavarOutputFormat::json})
    if (text == name(f)) return f;
  throw InputError("unknown output format; choose table, csv or json", {.key = "--output", .value = std::string(text)});
}

std::string davar_surface_csv(const DavarReport& r) {
  r.check();
  const std::string u = " [" + r.deviation_unit + "]";
  std::string out = "t_s,window_samples,tau_s,m,n,deviation" + u + ",ci_low" + u + ",ci_high" + u + ",edf,alpha\n";
  out.reserve(out.size() + 96 * r.surface.size());
  for (std::size_t k = 0; k < r.surface.windows.size(); ++k) {
    const std::string lead = cell(r.time_s(k)) + "," + std::to_string(r.surface.windows[k].length) + ",";
    for (const AllanPoint& p : r.surface.window_points(k))
      out += lead + cell(p.tau_s) + "," + std::to_string(p.m) + "," + std::to_string(p.n_terms) + "," +
             cell(p.deviation) + "," + cell(p.ci_low) + "," + cell(p.ci_high) + "," + cell(p.edf) + "," +
             std::to_string(p.alpha) + "\n";
  }
  return out;
}

std::string davar_windows_csv(const DavarReport& r) {
  r.check();
  std::string out = "t_s,window_samples,index,window_centre_s\n";
  for (std::size_t k = 0; k < r.surface.windows.size(); ++k)
    out += cell(r.time_s(k)) + "," + std::to_string(r.surface.windows[k].length) + "," + cell(r.index[k]) + "," +
           cell(window_centre_s(r, k)) + "\n";
  return out;
}

std::string davar_tracks_csv(const DavarReport& r) {
  GYRONOISE_EXPECTS(r.tracks.has_value());
  r.check();
  std::string out = "t_s,window_s";
  for (const NoiseTerm t : r.tracks->terms) {
    const std::string s(symbol(t)), u = unit_suffix(t);
    out += "," + s + u + "," + s + "_ci_low" + u + "," + s + "_ci_high" + u + "," + s + "_resolved";
  }
  out += ",fit_ok,chi2_per_dof\n";
  for (std::size_t k = 0; k < r.surface.windows.size(); ++k) {
    const TrackPoint& p = r.tracks->points[k];
    std::string row = cell(r.time_s(k)) + "," + cell(static_cast<double>(r.surface.windows[k].length) * r.sample_interval_s);
    for (const NoiseTerm t : r.tracks->terms) append_coefficient_cells(row, p, t);
    row += p.ok ? ",1," + cell(p.chi2_per_dof) : std::string(",0,");
    out += row + "\n";
  }
  return out;
}

namespace {
Json davar_json_object(const DavarReport& r) {
  r.check();
  Json root;
  root["source"] = r.source;
  root["data_column"] = r.data_column;
  root["input_kind"] = r.input_kind == SampleKind::rate ? "rate" : "angle";
  root["input_unit"] = r.input_unit;
  root["samples"] = r.samples;
  root["sample_interval_s"] = r.sample_interval_s;
  root["time_offset_s"] = r.time_offset_s;
  root["estimator"] = std::string(analysis::name(r.surface.estimator));
  root["deviation_unit"] = r.deviation_unit;
  root["confidence"] = r.confidence;
  Json window;
  window["rule"] = r.window_rule;
  window["placement"] = std::string(analysis::name(r.placement));
  window["step_samples"] = r.step_samples;
  root["window"] = std::move(window);
  root["index"] = r.index_name;
  root["windows"] = windows_json(r);
  root["surface"] = surface_json(r);
  if (r.tracks) root["tracks"] = tracks_json(*r.tracks);
  return root;
}
}  // namespace

std::string davar_json(const DavarReport& r) { return davar_json_object(r).dump(1) + "\n"; }

std::string davar_table(const DavarReport& r) {
  r.check();
  std::string out = run_lines(r) + window_lines(r) + tau_block(r);
  if (r.tracks) out += tracks_block(*r.tracks);
  return out;
}

std::string format_davar(const DavarReport& report, DavarOutputFormat format) {
  switch (format) {
    case DavarOutputFormat::table: return davar_table(report);
    case DavarOutputFormat::csv: return davar_surface_csv(report);
    case DavarOutputFormat::json: return davar_json(report);
  }
  return {};
}

// -------- bags: one report per axis

namespace {
detail::BagHeading heading_of(const BagDavarReport& bag) { return {bag.source, bag.format, bag.topic, bag.stamps}; }

/// Each axis's single-record output by `single` (bag_axes_output.hpp's forms).
template <class Single>
auto axis_outputs(const BagDavarReport& bag, Single&& single) {
  std::vector<detail::AxisOutput<decltype(single(bag.axes.front().report))>> out;
  for (const AxisDavarReport& a : bag.axes) out.push_back({a.axis, single(a.report)});
  return out;
}

std::string bag_davar_table(const BagDavarReport& bag) {
  return detail::bag_table("davar", heading_of(bag), axis_outputs(bag, davar_table));
}

std::string bag_davar_csv(const BagDavarReport& bag) {
  // The header names the deviation unit: one for all rows.
  return detail::bag_csv(axis_outputs(bag, davar_surface_csv), [&](std::size_t k) {
    return InputError("a CSV surface holds one deviation unit, but the axes' units differ (" +
                          bag.axes.front().report.deviation_unit + ", " + bag.axes[k].report.deviation_unit +
                          "); use --output json, or --axis gyro / accel",
                      {.source = "--output", .value = "csv"});
  });
}

std::string bag_davar_json(const BagDavarReport& bag) {
  return detail::bag_json(heading_of(bag), axis_outputs(bag, davar_json_object)).dump(1) + "\n";
}
}  // namespace

std::string format_davar_bag(const BagDavarReport& bag, DavarOutputFormat format) {
  switch (format) {
    case DavarOutputFormat::table: return bag_davar_table(bag);
    case DavarOutputFormat::csv: return bag_davar_csv(bag);
    case DavarOutputFormat::json: return bag_davar_json(bag);
  }
  return {};
}

std::vector<std::filesystem::path> davar_file_paths(const std::filesystem::path& directory, bool with_tracks) {
  std::vector<std::filesystem::path> paths{directory / "surface.csv", directory / "windows.csv"};
  if (with_tracks) paths.push_back(directory / "tracks.csv");
  paths.push_back(directory / "davar.json");
  return paths;
}

void write_davar_directory(const std::filesystem::path& directory, const DavarReport& report) {
  const std::vector<std::filesystem::path> paths = davar_file_paths(directory, report.tracks.has_value());
  std::vector<std::string> contents{davar_surface_csv(report), davar_windows_csv(report)};
  if (report.tracks) contents.push_back(davar_tracks_csv(report));
  contents.push_back(davar_json(report));
  // Every file complete in its temporary before the first rename: a failure (disk full)
  // while writing leaves every old file as it was.
  std::vector<std::unique_ptr<AtomicFile>> files;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    files.push_back(std::make_unique<AtomicFile>(paths[i]));
    files.back()->stream() << contents[i];
    files.back()->finish();
  }
  for (auto& f : files) f->commit();
}

}  // namespace gyronoise::io
