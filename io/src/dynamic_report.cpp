#include "gyronoise/io/dynamic_report.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/io/atomic_file.hpp"
#include "gyronoise/io/output_target.hpp"

namespace gyronoise::io {
namespace {

using nlohmann::ordered_json;
using validation::DynamicMethodScore;
using validation::DynamicStudyResult;

constexpr const char* kFormat = "gyronoise-dynamic-results";
constexpr int kFormatVersion = 1;

ordered_json optional_number(const std::optional<double>& v) { return v ? ordered_json(*v) : ordered_json(nullptr); }

// ---- results.json ----------------------------------------------------------------

ordered_json options_json(const validation::DynamicStudyOptions& o) {
  ordered_json methods = ordered_json::array();
  for (const auto& m : o.methods) methods.push_back(m.name());
  ordered_json terms = ordered_json::array();
  for (NoiseTerm t : o.track_terms) terms.push_back(std::string(symbol(t)));
  return {{"trials", o.trials},
          {"seed", o.seed},
          {"trial_seeds", "splitmix64(seed, trial)"},
          {"methods", methods},
          {"duration_override_s", o.duration_s ? ordered_json(*o.duration_s) : ordered_json(nullptr)},
          {"step_s", o.step_s},
          {"trace", "overlapping ADEV at tau0 per window"},
          {"tracks", o.tracks},
          {"track_step_s", o.track_step_s},
          {"track_terms", terms},
          {"margins_s", o.scoring.margins_s},
          {"error_margin_s", o.scoring.error_margin_s}};
}

ordered_json reference_json(const validation::ReferenceEdge& e) {
  return {{"time_s", e.time_s},
          {"direction", std::string(analysis::name(e.direction))},
          {"event", e.event == validation::EdgeEvent::burst ? "burst" : "step"},
          {"event_index", e.event_index},
          {"ramp_s", e.ramp_s}};
}

ordered_json edge_score_json(const validation::EdgeStudyScore& s) {
  ordered_json per_edge = ordered_json::array();
  for (const auto& e : s.per_edge)
    per_edge.push_back({{"reference_s", e.reference.time_s},
                        {"direction", std::string(analysis::name(e.reference.direction))},
                        {"trials", e.trials},
                        {"found", e.found},
                        {"mean_time_s", optional_number(e.mean_time_s)},
                        {"sd_time_s", optional_number(e.sd_time_s)},
                        {"mean_error_s", optional_number(e.mean_error_s)},
                        {"median_abs_error_s", optional_number(e.median_abs_error_s)}});
  ordered_json margins = ordered_json::array();
  for (const auto& m : s.margins)
    margins.push_back({{"margin_s", m.margin_s},
                       {"trials_with_f1", m.trials_with_f1},
                       {"mean_f1", optional_number(m.mean_f1)},
                       {"f1_standard_error", optional_number(m.f1_standard_error)},
                       {"mean_precision", optional_number(m.mean_precision)},
                       {"mean_recall", optional_number(m.mean_recall)},
                       {"false_alarms", m.false_alarms},
                       {"false_alarms_per_hour", m.false_alarms_per_hour}});
  return {{"trials", s.trials},
          {"hours", s.hours},
          {"matched", s.matched},
          {"median_abs_error_s", optional_number(s.median_abs_error_s)},
          {"mean_signed_error_s", optional_number(s.mean_signed_error_s)},
          {"intervals", s.intervals},
          {"covered", s.covered},
          {"coverage", optional_number(s.coverage)},
          {"coverage_ci_low", optional_number(s.coverage_ci_low)},
          {"coverage_ci_high", optional_number(s.coverage_ci_high)},
          {"false_alarms", s.false_alarms},
          {"false_alarms_per_hour", s.false_alarms_per_hour},
          {"false_alarms_per_hour_upper", s.false_alarms_per_hour_upper},
          {"per_edge", per_edge},
          {"margins", margins}};
}

ordered_json tracking_json(const validation::TrackingScore& t) {
  ordered_json scores = ordered_json::array();
  for (const auto& s : t.scores)
    scores.push_back({{"term", std::string(symbol(s.term))},
                      {"class", std::string(validation::name(s.where))},
                      {"windows", s.windows},
                      {"estimates", s.estimates},
                      {"unresolved", s.unresolved},
                      {"mean_estimate", optional_number(s.mean_estimate)},
                      {"mean_truth", optional_number(s.mean_truth)},
                      {"bias", optional_number(s.bias)},
                      {"rmse", optional_number(s.rmse)},
                      {"relative_bias", optional_number(s.relative_bias)},
                      {"relative_rmse", optional_number(s.relative_rmse)},
                      {"intervals", s.intervals},
                      {"covered", s.covered},
                      {"coverage", optional_number(s.coverage)},
                      {"coverage_ci_low", optional_number(s.coverage_ci_low)},
                      {"coverage_ci_high", optional_number(s.coverage_ci_high)}});
  return {{"static_windows", t.static_windows},
          {"burst_windows", t.burst_windows},
          {"straddling_windows", t.straddling_windows},
          {"scores", scores}};
}

ordered_json method_json(const DynamicMethodScore& m) {
  return {{"method", m.method.name()},
          {"trials", m.trials},
          {"failures", m.failures},
          {"first_error", m.first_error.empty() ? ordered_json(nullptr) : ordered_json(m.first_error)},
          {"edges", edge_score_json(m.edges)},
          {"tracking", m.tracking ? tracking_json(*m.tracking) : ordered_json(nullptr)}};
}

ordered_json trials_json(const DynamicStudyResult& r) {
  ordered_json trials = ordered_json::array();
  for (const auto& t : r.trials) {
    ordered_json methods = ordered_json::array();
    for (std::size_t j = 0; j < t.methods.size(); ++j) {
      const auto& m = t.methods[j];
      ordered_json edges = ordered_json::array();
      for (const auto& e : m.edges)
        edges.push_back({{"time_s", e.time_s},
                         {"ci_low_s", e.ci_low_s},
                         {"ci_high_s", e.ci_high_s},
                         {"direction", std::string(analysis::name(e.direction))},
                         {"contrast", e.contrast}});
      methods.push_back({{"method", r.options.methods[j].name()},
                         {"ok", m.ok},
                         {"error", m.ok ? ordered_json(nullptr) : ordered_json(m.error)},
                         {"edges", edges}});
    }
    trials.push_back({{"index", t.index}, {"seed", t.seed}, {"methods", methods}});
  }
  return trials;
}

// ---- report.md -------------------------------------------------------------------

std::string seconds_cell(const std::optional<double>& v, int decimals = 2) {
  return v ? text::fixed(*v, decimals) : std::string("-");
}
std::string percent(double fraction) { return text::fixed(100.0 * fraction, 1) + " %"; }
std::string optional_percent(const std::optional<double>& v) { return v ? percent(*v) : std::string("-"); }

std::string milliseconds(double s) { return text::fixed(1000.0 * s, 1) + " ms"; }

std::string table_row(const std::vector<std::string>& cells) {
  std::string line = "|";
  for (const auto& c : cells) line += " " + c + " |";
  return line + "\n";
}

std::string table_rule(std::size_t columns) {
  std::string line = "|";
  for (std::size_t i = 0; i < columns; ++i) line += "---|";
  return line + "\n";
}

/// Table 2: a column per reference edge, the reference first, then per method the mean
/// and spread of the matched detections, found / trials, and the method's time.
std::string table2(const DynamicStudyResult& r) {
  std::vector<std::string> header{"Method"};
  for (const auto& e : r.reference)
    header.push_back(std::string(e.direction == analysis::EdgeDirection::onset ? "start" : "end") + " " +
                     std::to_string(e.event_index + 1) + " (s)");
  header.push_back("time per record");
  std::string out = table_row(header) + table_rule(header.size());
  std::vector<std::string> ref{"reference"};
  for (const auto& e : r.reference) ref.push_back(text::fixed(e.time_s, 2));
  ref.push_back("");
  out += table_row(ref);
  for (const auto& m : r.methods) {
    std::vector<std::string> row{m.method.name()};
    for (const auto& e : m.edges.per_edge) {
      std::string cell = seconds_cell(e.mean_time_s);
      if (e.sd_time_s) cell += " +- " + text::fixed(*e.sd_time_s, 2);
      cell += " (" + std::to_string(e.found) + "/" + std::to_string(e.trials) + ")";
      row.push_back(cell);
    }
    for (std::size_t k = m.edges.per_edge.size(); k < r.reference.size(); ++k) row.push_back("-");
    row.push_back(milliseconds(m.timing.mean_s));
    out += table_row(row);
  }
  return out + "\n";
}

const validation::MarginSummary* margin_at(const validation::EdgeStudyScore& s, double margin) {
  for (const auto& m : s.margins)
    if (std::abs(m.margin_s - margin) < 1e-9) return &m;
  return nullptr;
}

std::string f1_cell(const validation::EdgeStudyScore& s, double margin) {
  const auto* m = margin_at(s, margin);
  if (m == nullptr || !m->mean_f1) return "-";
  std::string cell = text::fixed(*m->mean_f1, 3);
  if (m->f1_standard_error) cell += " +- " + text::fixed(*m->f1_standard_error, 3);
  return cell;
}

std::string edge_scores_table(const DynamicStudyResult& r) {
  std::vector<std::string> header{"Method", "matched", "median abs error (s)", "mean signed error (s)"};
  for (double margin : r.options.scoring.margins_s) header.push_back("F1 at " + text::number(margin) + " s");
  header.insert(header.end(), {"interval coverage [95 % CI]", "false alarms / h [95 % upper]", "failures"});
  std::string out = table_row(header) + table_rule(header.size());
  for (const auto& m : r.methods) {
    const auto& s = m.edges;
    std::vector<std::string> row{m.method.name(), std::to_string(s.matched), seconds_cell(s.median_abs_error_s, 3),
                                 seconds_cell(s.mean_signed_error_s, 3)};
    for (double margin : r.options.scoring.margins_s) row.push_back(f1_cell(s, margin));
    std::string coverage = "-";
    if (s.coverage)
      coverage = percent(*s.coverage) + " (" + std::to_string(s.covered) + "/" + std::to_string(s.intervals) + ") [" +
                 optional_percent(s.coverage_ci_low) + ", " + optional_percent(s.coverage_ci_high) + "]";
    row.push_back(coverage);
    row.push_back(text::fixed(s.false_alarms_per_hour, 2) + " [" + text::fixed(s.false_alarms_per_hour_upper, 2) + "]");
    row.push_back(std::to_string(m.failures));
    out += table_row(row);
  }
  return out + "\n";
}

std::string conventional(NoiseTerm term, const std::optional<double>& v) {
  return v ? text::number(to_conventional(term, *v), 4) : std::string("-");
}

/// Table 3 for one class of windows: per DAVAR method and term, the time-averaged
/// estimate against the truth.
std::string table3(const DynamicStudyResult& r, validation::WindowClass where) {
  std::vector<std::string> header{"Method", "term", "windows", "mean estimate", "mean truth", "bias", "RMSE",
                                  "relative RMSE", "coverage", "unresolved"};
  std::string out = table_row(header) + table_rule(header.size());
  bool any = false;
  for (const auto& m : r.methods) {
    if (!m.tracking) continue;
    for (const auto& s : m.tracking->scores) {
      if (s.where != where || s.windows == 0) continue;
      any = true;
      std::string coverage = "-";
      if (s.coverage)
        coverage = percent(*s.coverage) + " [" + optional_percent(s.coverage_ci_low) + ", " +
                   optional_percent(s.coverage_ci_high) + "]";
      out += table_row({m.method.name(), std::string(symbol(s.term)) + " (" + std::string(conventional_unit_symbol(s.term)) + ")",
                        std::to_string(s.windows), conventional(s.term, s.mean_estimate),
                        conventional(s.term, s.mean_truth), conventional(s.term, s.bias), conventional(s.term, s.rmse),
                        optional_percent(s.relative_rmse), coverage,
                        std::to_string(s.unresolved) + "/" + std::to_string(s.estimates)});
    }
  }
  return any ? out + "\n" : std::string("No tracked window of this class.\n\n");
}

std::string study_description(const DynamicStudyResult& r, const DynamicProvenance& p) {
  std::string out;
  if (!p.scenario_file.empty()) out += "- Scenario file: `" + p.scenario_file + "`\n";
  out += "- Scenario: " + r.scenario_name + " (" + r.scenario_description + "), axis " + r.axis_name + ", " +
         text::number(r.sample_rate_hz) + " Hz, " + text::number(r.duration_s) + " s (" +
         std::to_string(r.samples_per_trial) + " samples per trial)\n";
  out += "- Trials: " + std::to_string(r.options.trials) + ", master seed " + std::to_string(r.options.seed) +
         " (trial seeds splitmix64(seed, trial))\n";
  out += "- DAVAR: windows every " + std::to_string(r.step_samples) + " samples; trace: the overlapping ADEV at tau0 "
         "of each window; tracks of every " + std::to_string(r.track_stride) + "th window\n";
  if (!p.command.empty()) out += "- Command: `" + p.command + "`\n";
  out += "- Generator: " + r.generator_version + "\n\n";
  return out;
}

std::string timing_text(const DynamicStudyResult& r) {
  std::string out = table_row({"Method", "mean per record", "median", "max", "of which tracks (mean)"}) + table_rule(5);
  for (const auto& m : r.methods)
    out += table_row({m.method.name(), milliseconds(m.timing.mean_s), milliseconds(m.timing.median_s),
                      milliseconds(m.timing.max_s), milliseconds(m.timing.mean_track_s)});
  out += "\nStudy wall time " + text::fixed(r.wall_seconds, 2) + " s on " + std::to_string(r.options.threads) +
         " thread(s). Times are wall times on a shared machine; they are not in results.json (timing.json).\n\n";
  return out;
}

std::string failures_text(const DynamicStudyResult& r) {
  std::string out;
  for (const auto& m : r.methods)
    if (m.failures > 0)
      out += "- " + m.method.name() + " failed in " + std::to_string(m.failures) + " trial(s); the first: " +
             m.first_error + "\n";
  return out.empty() ? out : "Failures:\n\n" + out + "\n";
}

}  // namespace

std::string dynamic_results_json(const DynamicStudyResult& r, const DynamicProvenance& provenance) {
  ordered_json reference = ordered_json::array();
  for (const auto& e : r.reference) reference.push_back(reference_json(e));
  ordered_json methods = ordered_json::array();
  for (const auto& m : r.methods) methods.push_back(method_json(m));
  ordered_json doc = {
      {"format", kFormat},
      {"format_version", kFormatVersion},
      {"scenario",
       {{"name", r.scenario_name},
        {"file", provenance.scenario_file.empty() ? ordered_json(nullptr) : ordered_json(provenance.scenario_file)},
        {"description", r.scenario_description},
        {"generator_version", r.generator_version},
        {"axis", r.axis_name},
        {"sample_rate_hz", r.sample_rate_hz},
        {"duration_s", r.duration_s},
        {"samples_per_trial", r.samples_per_trial}}},
      {"options", options_json(r.options)},
      {"step_samples", r.step_samples},
      {"track_stride", r.track_stride},
      {"reference_edges", reference},
      {"methods", methods},
      {"trials", trials_json(r)}};
  return doc.dump(2) + "\n";
}

std::string dynamic_timing_json(const DynamicStudyResult& r) {
  ordered_json methods = ordered_json::array();
  for (const auto& m : r.methods)
    methods.push_back({{"method", m.method.name()},
                       {"mean_s", m.timing.mean_s},
                       {"median_s", m.timing.median_s},
                       {"max_s", m.timing.max_s},
                       {"mean_track_s", m.timing.mean_track_s}});
  ordered_json doc = {{"format", "gyronoise-dynamic-timing"},
                      {"format_version", 1},
                      {"threads", r.options.threads},
                      {"trials", r.options.trials},
                      {"wall_s", r.wall_seconds},
                      {"methods", methods}};
  return doc.dump(2) + "\n";
}

std::string dynamic_summary_markdown(const DynamicStudyResult& r) {
  std::string out = "Edges (layout of the seed's Table 2: the reference first; mean +- SD of the matched detections, "
                    "found / trials, at a " + text::number(r.options.scoring.error_margin_s) + " s margin):\n\n";
  out += table2(r);
  out += "Edge scores:\n\n" + edge_scores_table(r);
  out += "Tracks, static stretches (seed's Table 3 layout):\n\n" + table3(r, validation::WindowClass::static_stretch);
  out += "Tracks, bursts:\n\n" + table3(r, validation::WindowClass::burst);
  out += "Tracks, windows straddling an edge:\n\n" + table3(r, validation::WindowClass::straddling);
  out += "Time per method:\n\n" + timing_text(r);
  out += failures_text(r);
  return out;
}

std::string dynamic_report_markdown(const DynamicStudyResult& r, const DynamicProvenance& provenance) {
  std::string out = "# Dynamic validation: " + r.scenario_name + "\n\n" + study_description(r, provenance);
  out += "## Table 2: edges\n\nThe reference edge is the time the scripted change is half done "
         "(docs/dynamic-validation.md). Each cell: mean +- SD of the detections matched to it, and in how many "
         "trials it was found; the last column the mean wall time of the method per record.\n\n";
  out += table2(r);
  out += "## Edge scores\n\nF1 with its Monte Carlo standard error (sd / sqrt(trials)); coverage of the detectors' "
         "95 % intervals with its Clopper-Pearson interval; false alarms per hour with Garwood's 95 % upper bound.\n\n";
  out += edge_scores_table(r);
  out += "## Table 3: tracks against the truth\n\nTime averages over the tracked windows of every trial, in "
         "conventional units; coverage of the tracks' 95 % intervals (an unresolved term's one-sided bound covers "
         "when the truth is below it).\n\n";
  out += "### Static stretches\n\n" + table3(r, validation::WindowClass::static_stretch);
  out += "### Bursts\n\n" + table3(r, validation::WindowClass::burst);
  out += "### Windows straddling an edge\n\nTruth: the rms of the segments' coefficients over the window.\n\n" +
         table3(r, validation::WindowClass::straddling);
  out += "## Time per method\n\n" + timing_text(r);
  out += failures_text(r);
  return out;
}

void check_dynamic_outputs(const std::filesystem::path& directory) {
  check_output_directory(directory);
  for (const char* name : {"results.json", "timing.json", "report.md"}) check_output_target(directory / name);
  check_distinct_run_files({{"results.json", (directory / "results.json").string()},
                            {"timing.json", (directory / "timing.json").string()},
                            {"report.md", (directory / "report.md").string()}});
}

void write_dynamic_outputs(const std::filesystem::path& directory, const DynamicStudyResult& result,
                           const DynamicProvenance& provenance) {
  check_dynamic_outputs(directory);
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw InputError("cannot create the output directory: " + ec.message(), {.source = directory.string()});
  write_file_atomically(directory / "results.json", dynamic_results_json(result, provenance));
  write_file_atomically(directory / "timing.json", dynamic_timing_json(result));
  write_file_atomically(directory / "report.md", dynamic_report_markdown(result, provenance));
}

}  // namespace gyronoise::io
