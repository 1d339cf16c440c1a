#include "gyronoise/io/changes_output.hpp"

#include <cmath>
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

using analysis::DetectedEdge;
using analysis::TermEstimate;
using validation::EdgeMatch;
using Json = nlohmann::ordered_json;

/// The JSON key of a coefficient in its conventional unit (truth.json's keys).
std::string_view json_key(NoiseTerm t) {
  switch (t) {
    case NoiseTerm::Q: return "Q_arcsec";
    case NoiseTerm::N: return "N_deg_per_sqrt_h";
    case NoiseTerm::B: return "B_deg_per_h";
    case NoiseTerm::K: return "K_deg_per_h_sqrt_h";
    case NoiseTerm::R: return "R_deg_per_h2";
  }
  return "";
}

const TermEstimate& estimate(const ChangesSegment& s, NoiseTerm t) { return s.terms[static_cast<std::size_t>(t)]; }
bool has_value(const ChangesSegment& s, NoiseTerm t) { return s.fit_ok && estimate(s, t).fitted; }
std::string unit_suffix(NoiseTerm t) { return " [" + std::string(conventional_unit_symbol(t)) + "]"; }
std::string cell(double v) { return text::number(v); }

/// The match of detected edge `d`, if it has one.
const EdgeMatch* match_of(const ChangesMethodResult& m, std::size_t d) {
  if (!m.score) return nullptr;
  for (const EdgeMatch& x : m.score->matching.matches)
    if (x.detected == d) return &x;
  return nullptr;
}

std::string pad_left(const std::string& s, std::size_t width) {
  return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

void append_row(std::string& out, char lead, std::initializer_list<std::pair<std::string, std::size_t>> cells) {
  out += lead;
  for (const auto& [text, width] : cells) out += pad_left(text, width);
  out += '\n';
}

void append_cells(std::string& row, std::initializer_list<std::string> cells) {
  for (const std::string& c : cells) {
    row += ',';
    row += c;
  }
}

// -------- table

std::string run_lines(const ChangesReport& r) {
  const bool numbered = r.data_column.starts_with("column ");
  std::string out = "# gyronoise changes: " + r.source + ", " + (numbered ? "" : "column ") + r.data_column + "\n";
  out += "# " + std::to_string(r.samples) + " samples, tau0 = " + text::number(r.sample_interval_s, 6) + " s, t = " +
         text::number(r.time_offset_s, 8) + " .. " +
         text::number(r.time_offset_s + static_cast<double>(r.samples) * r.sample_interval_s, 8) + " s\n";
  out += "# edge intervals " + text::number(100 * r.edge_confidence, 4) + " %; coefficients: weighted fit of each "
         "segment's OADEV curve (edges' intervals left out), " + text::number(100 * r.fit_confidence, 4) +
         " % intervals, an unresolved one as its upper bound [0, hi]\n";
  if (!r.truth_source.empty()) out += "# truth: " + r.truth_source + ", axis " + r.truth_axis + "\n";
  return out;
}

std::string edge_block(const ChangesMethodResult& m) {
  std::string out = "\n# edges (" + std::to_string(m.edges.size()) + ")\n";
  if (m.edges.empty()) return out;
  if (m.score)
    append_row(out, '#', {{"time [s]", 12}, {"ci_low [s]", 12}, {"ci_high [s]", 12}, {"direction", 10},
                          {"contrast", 10}, {"reference [s]", 15}, {"error [s]", 11}, {"covered", 9}});
  else
    append_row(out, '#', {{"time [s]", 12}, {"ci_low [s]", 12}, {"ci_high [s]", 12}, {"direction", 10}, {"contrast", 10}});
  for (std::size_t i = 0; i < m.edges.size(); ++i) {
    const DetectedEdge& e = m.edges[i];
    const std::string dir(analysis::name(e.direction));
    if (!m.score) {
      append_row(out, ' ', {{text::fixed(e.time_s, 3), 12}, {text::fixed(e.ci_low_s, 3), 12},
                            {text::fixed(e.ci_high_s, 3), 12}, {dir, 10}, {text::number(e.contrast, 4), 10}});
      continue;
    }
    const EdgeMatch* x = match_of(m, i);
    append_row(out, ' ',
               {{text::fixed(e.time_s, 3), 12}, {text::fixed(e.ci_low_s, 3), 12}, {text::fixed(e.ci_high_s, 3), 12},
                {dir, 10}, {text::number(e.contrast, 4), 10},
                {x ? text::fixed(m.reference[x->reference].time_s, 3) : "false alarm", 15},
                {x ? text::fixed(x->error_s, 3, text::Sign::always) : "-", 11},
                {x ? (x->covered ? "yes" : "no") : "-", 9}});
  }
  return out;
}

std::string coefficient_text(const ChangesSegment& s, NoiseTerm t) {
  if (!has_value(s, t)) return "-";
  const TermEstimate& e = estimate(s, t);
  const double v = to_conventional(t, e.value), hi = to_conventional(t, e.ci_high);
  if (!e.resolved) return "< " + text::number(hi, 3);
  if (!e.has_interval) return text::number(v, 4);
  return text::number(v, 4) + " [" + text::number(to_conventional(t, e.ci_low), 3) + ", " + text::number(hi, 3) + "]";
}

std::string segment_block(const ChangesReport& r, const ChangesMethodResult& m) {
  std::string out = "\n# segments (" + std::to_string(m.segments.size()) + ")\n";
  std::string header = "#" + pad_left("start [s]", 11) + pad_left("end [s]", 11) + pad_left("fitted [s]", 20);
  for (NoiseTerm t : r.terms) header += pad_left(std::string(symbol(t)) + unit_suffix(t), 32);
  out += header + "\n";
  for (const ChangesSegment& s : m.segments) {
    // Built by appending: GCC 12's -Wrestrict misfires on `" " + std::string&&` here.
    std::string row(1, ' ');
    row += pad_left(text::fixed(s.start_s, 3), 11) + pad_left(text::fixed(s.end_s, 3), 11) +
           pad_left(text::fixed(s.fit_start_s, 2) + " .. " + text::fixed(s.fit_end_s, 2), 20);
    if (!s.fit_ok) {
      out += row + "  not fitted: " + s.failure + "\n";
      continue;
    }
    for (NoiseTerm t : r.terms) row += pad_left(coefficient_text(s, t), 32);
    out += row + "\n";
  }
  return out;
}

std::string optional_text(const std::optional<double>& v) { return v ? text::fixed(*v, 3) : "-"; }

std::string score_block(const ChangesMethodResult& m) {
  const validation::RecordEdgeScore& s = *m.score;
  std::string out = "\n# against the truth: " + std::to_string(s.reference_edges) + " reference edges, " +
                    std::to_string(s.detected_edges) + " detected; " +
                    std::to_string(s.matching.matches.size()) + " matched within " +
                    "the error margin, " + std::to_string(s.matching.missed.size()) + " missed, " +
                    std::to_string(s.matching.false_alarms.size()) + " false alarms\n";
  append_row(out, '#', {{"margin [s]", 11}, {"matched", 9}, {"missed", 8}, {"false", 7}, {"false/h", 10},
                        {"precision", 11}, {"recall", 8}, {"F1", 7}});
  for (const validation::MarginScore& g : s.margins)
    append_row(out, ' ',
               {{text::number(g.margin_s), 11}, {std::to_string(g.matched), 9}, {std::to_string(g.missed), 8},
                {std::to_string(g.false_alarms), 7}, {text::number(g.false_alarms_per_hour, 4), 10},
                {optional_text(g.precision), 11}, {optional_text(g.recall), 8}, {optional_text(g.f1), 7}});
  return out;
}

std::string method_block(const ChangesReport& r, const ChangesMethodResult& m) {
  std::string out = "\n# method " + m.method;
  if (m.penalty) out += ", penalty " + text::number(*m.penalty, 6) + " per change";
  out += "\n";
  out += edge_block(m);
  out += segment_block(r, m);
  if (m.score) out += score_block(m);
  return out;
}

// -------- CSV

std::string csv_header(const ChangesReport& r) {
  std::string h = "method,segment,start_s,end_s,fit_start_s,fit_end_s,fit_samples";
  for (NoiseTerm t : r.terms) {
    const std::string s(symbol(t)), u = unit_suffix(t);
    append_cells(h, {s + u, s + "_ci_low" + u, s + "_ci_high" + u, s + "_resolved"});
  }
  h += ",fit_ok,chi2_per_dof,edge_time_s,edge_ci_low_s,edge_ci_high_s,edge_direction,edge_contrast";
  if (!r.truth_source.empty()) h += ",reference_s,error_s,covered";
  return h + "\n";
}

void append_coefficient_cells(std::string& row, const ChangesSegment& s, NoiseTerm t) {
  if (!has_value(s, t)) {
    row += ",,,,";
    return;
  }
  const TermEstimate& e = estimate(s, t);
  append_cells(row, {cell(to_conventional(t, e.value)), cell(to_conventional(t, e.ci_low)),
                     cell(to_conventional(t, e.ci_high)), e.resolved ? "1" : "0"});
}

void append_edge_cells(std::string& row, const ChangesMethodResult& m, std::size_t segment, bool truth) {
  if (segment == 0) {
    row += truth ? ",,,,,,,," : ",,,,,";
    return;
  }
  const DetectedEdge& e = m.edges[segment - 1];
  append_cells(row, {cell(e.time_s), cell(e.ci_low_s), cell(e.ci_high_s), std::string(analysis::name(e.direction)),
                     cell(e.contrast)});
  if (!truth) return;
  const EdgeMatch* x = match_of(m, segment - 1);
  if (x == nullptr) {
    row += ",,,";
    return;
  }
  append_cells(row, {cell(m.reference[x->reference].time_s), cell(x->error_s), x->covered ? "1" : "0"});
}

// -------- JSON

Json term_json(const ChangesSegment& s, NoiseTerm t) {
  if (!has_value(s, t)) return nullptr;
  const TermEstimate& e = estimate(s, t);
  Json j;
  j["value"] = to_conventional(t, e.value);
  j["ci_low"] = to_conventional(t, e.ci_low);
  j["ci_high"] = to_conventional(t, e.ci_high);
  j["resolved"] = e.resolved;
  return j;
}

Json segment_json(const ChangesReport& r, const ChangesSegment& s) {
  Json j;
  j["start_s"] = s.start_s;
  j["end_s"] = s.end_s;
  j["fit_start_s"] = s.fit_start_s;
  j["fit_end_s"] = s.fit_end_s;
  j["fit_samples"] = s.fit_samples;
  j["fit_ok"] = s.fit_ok;
  j["failure"] = s.fit_ok ? Json(nullptr) : Json(s.failure);
  j["chi2_per_dof"] = s.fit_ok ? Json(s.chi2_per_dof) : Json(nullptr);
  for (NoiseTerm t : r.terms) j[std::string(json_key(t))] = term_json(s, t);
  return j;
}

Json edge_json(const DetectedEdge& e) {
  Json j;
  j["time_s"] = e.time_s;
  j["ci_low_s"] = e.ci_low_s;
  j["ci_high_s"] = e.ci_high_s;
  j["direction"] = std::string(analysis::name(e.direction));
  j["contrast"] = e.contrast;
  return j;
}

Json optional_json(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

Json score_json(const ChangesMethodResult& m) {
  const validation::RecordEdgeScore& s = *m.score;
  Json j;
  j["reference_edges"] = s.reference_edges;
  j["detected_edges"] = s.detected_edges;
  j["duration_s"] = s.duration_s;
  Json matches = Json::array(), missed = Json::array(), alarms = Json::array(), margins = Json::array();
  for (const EdgeMatch& x : s.matching.matches) {
    Json mj;
    mj["reference_s"] = m.reference[x.reference].time_s;
    mj["detected_s"] = m.edges[x.detected].time_s;
    mj["direction"] = std::string(analysis::name(m.reference[x.reference].direction));
    mj["error_s"] = x.error_s;
    mj["covered"] = x.covered;
    matches.push_back(std::move(mj));
  }
  for (std::size_t i : s.matching.missed) missed.push_back(m.reference[i].time_s);
  for (std::size_t i : s.matching.false_alarms) alarms.push_back(m.edges[i].time_s);
  for (const validation::MarginScore& g : s.margins) {
    Json gj;
    gj["margin_s"] = g.margin_s;
    gj["matched"] = g.matched;
    gj["missed"] = g.missed;
    gj["false_alarms"] = g.false_alarms;
    gj["false_alarms_per_hour"] = g.false_alarms_per_hour;
    gj["precision"] = optional_json(g.precision);
    gj["recall"] = optional_json(g.recall);
    gj["f1"] = optional_json(g.f1);
    margins.push_back(std::move(gj));
  }
  j["matches"] = std::move(matches);
  j["missed_s"] = std::move(missed);
  j["false_alarms_s"] = std::move(alarms);
  j["margins"] = std::move(margins);
  return j;
}

Json method_json(const ChangesReport& r, const ChangesMethodResult& m) {
  Json j;
  j["method"] = m.method;
  j["penalty"] = optional_json(m.penalty);
  Json edges = Json::array(), segments = Json::array();
  for (const DetectedEdge& e : m.edges) edges.push_back(edge_json(e));
  for (const ChangesSegment& s : m.segments) segments.push_back(segment_json(r, s));
  j["edges"] = std::move(edges);
  j["segments"] = std::move(segments);
  if (m.score) j["score"] = score_json(m);
  return j;
}

bool finite_term(const TermEstimate& e) {
  return std::isfinite(e.value) && std::isfinite(e.ci_low) && std::isfinite(e.ci_high);
}

}  // namespace

void ChangesReport::check() const {
  GYRONOISE_EXPECTS(samples > 0 && sample_interval_s > 0.0 && std::isfinite(time_offset_s));
  for (const ChangesMethodResult& m : methods) {
    GYRONOISE_EXPECTS(m.segments.size() == m.edges.size() + 1);
    GYRONOISE_EXPECTS(m.score.has_value() == !truth_source.empty());
    for (const DetectedEdge& e : m.edges)
      GYRONOISE_EXPECTS(std::isfinite(e.time_s) && std::isfinite(e.ci_low_s) && std::isfinite(e.ci_high_s) &&
                        std::isfinite(e.contrast));
    for (const ChangesSegment& s : m.segments) {
      GYRONOISE_EXPECTS(std::isfinite(s.start_s) && std::isfinite(s.end_s) && std::isfinite(s.chi2_per_dof));
      for (NoiseTerm t : terms) GYRONOISE_EXPECTS(!has_value(s, t) || finite_term(estimate(s, t)));
    }
  }
}

std::string_view name(ChangesOutputFormat format) {
  switch (format) {
    case ChangesOutputFormat::table: return "table";
    case ChangesOutputFormat::csv: return "csv";
    case ChangesOutputFormat::json: return "json";
  }
  return "table";
}

ChangesOutputFormat parse_changes_output_format(std::string_view text) {
  if (text == "table") return ChangesOutputFormat::table;
  if (text == "csv") return ChangesOutputFormat::csv;
  if (text == "json") return ChangesOutputFormat::json;
  throw InputError("unknown output format; choose table, csv or json", {.key = "output", .value = std::string(text)});
}

std::string changes_table(const ChangesReport& report) {
  report.check();
  std::string out = run_lines(report);
  for (const ChangesMethodResult& m : report.methods) out += method_block(report, m);
  return out;
}

std::string changes_csv(const ChangesReport& report) {
  report.check();
  const bool truth = !report.truth_source.empty();
  std::string out = csv_header(report);
  for (const ChangesMethodResult& m : report.methods)
    for (std::size_t k = 0; k < m.segments.size(); ++k) {
      const ChangesSegment& s = m.segments[k];
      std::string row = m.method;
      append_cells(row, {std::to_string(k), cell(s.start_s), cell(s.end_s), cell(s.fit_start_s), cell(s.fit_end_s),
                         std::to_string(s.fit_samples)});
      for (NoiseTerm t : report.terms) append_coefficient_cells(row, s, t);
      append_cells(row, {s.fit_ok ? "1" : "0", s.fit_ok ? cell(s.chi2_per_dof) : ""});
      append_edge_cells(row, m, k, truth);
      out += row + "\n";
    }
  return out;
}

namespace {
Json changes_json_object(const ChangesReport& report) {
  report.check();
  Json j;
  j["source"] = report.source;
  j["data_column"] = report.data_column;
  j["samples"] = report.samples;
  j["sample_interval_s"] = report.sample_interval_s;
  j["time_offset_s"] = report.time_offset_s;
  j["edge_confidence"] = report.edge_confidence;
  j["fit_confidence"] = report.fit_confidence;
  if (!report.truth_source.empty()) j["truth"] = {{"source", report.truth_source}, {"axis", report.truth_axis}};
  Json methods = Json::array();
  for (const ChangesMethodResult& m : report.methods) methods.push_back(method_json(report, m));
  j["methods"] = std::move(methods);
  return j;
}
}  // namespace

std::string changes_json(const ChangesReport& report) { return changes_json_object(report).dump(2) + "\n"; }

std::string format_changes(const ChangesReport& report, ChangesOutputFormat format) {
  switch (format) {
    case ChangesOutputFormat::table: return changes_table(report);
    case ChangesOutputFormat::csv: return changes_csv(report);
    case ChangesOutputFormat::json: return changes_json(report);
  }
  return changes_table(report);
}

// -------- bags: one report per axis (bag_axes_output.hpp's forms)

namespace {
detail::BagHeading heading_of(const BagChangesReport& bag) { return {bag.source, bag.format, bag.topic, bag.stamps}; }

template <class Single>
auto axis_outputs(const BagChangesReport& bag, Single&& single) {
  std::vector<detail::AxisOutput<decltype(single(bag.axes.front().report))>> out;
  for (const AxisChangesReport& a : bag.axes) out.push_back({a.axis, single(a.report)});
  return out;
}
}  // namespace

std::string format_changes_bag(const BagChangesReport& bag, ChangesOutputFormat format) {
  switch (format) {
    case ChangesOutputFormat::table: return detail::bag_table("changes", heading_of(bag), axis_outputs(bag, changes_table));
    case ChangesOutputFormat::csv:
      // One header for every axis: the same methods and truth, coefficients in the gyro's units.
      return detail::bag_csv(axis_outputs(bag, changes_csv), [](std::size_t) -> std::logic_error {
        return std::logic_error("changes CSV headers differ between axes");
      });
    case ChangesOutputFormat::json:
      return detail::bag_json(heading_of(bag), axis_outputs(bag, changes_json_object)).dump(2) + "\n";
  }
  return {};
}

}  // namespace gyronoise::io
