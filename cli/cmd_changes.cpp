// gyronoise changes: where the noise of a record changes (mutation points), the segments
// between them with the noise coefficients fitted on each, and, given a simulator's
// truth, the edges scored against it (docs/changes.md, "The changes command").
//
// Loads the record as `gyronoise allan` does (record_options.hpp, load_axes: a CSV, text
// or f64 record, or a bag's gyro axes, each analysed as its own record and written in one
// document, docs/bags.md "Outputs of several axes"), runs each --method:
//  * pelt, binseg: penalised segmentation of the rate samples (analysis::segment_record,
//    docs/changes.md "Segmentation"), --penalty and --min-segment passed to it;
//  * davar:L, davar:adaptive: the short-tau trace of DAVAR windows (fixed of L samples, or
//    the PID-DAVAR law) read by analysis::detect_edges_on_trace, as the dynamic study runs
//    them (docs/dynamic-validation.md, "The trace"); --min-segment is the shortest
//    disturbance kept there;
// fits each segment's OADEV curve (the stretch between the intervals of its edges) with
// the weighted fit of the coefficient tracks (analysis/davar_tracks.hpp: N, B, K, one
// window per segment, a coefficient the stretch does not resolve flagged with its upper
// bound), scores the edges against a truth (validation/edge_scoring.hpp), and writes
// the table, CSV or JSON of io/changes_output.hpp and the picture of
// plots/changes_plot.hpp. Outputs are checked before the work and written atomically.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "gyronoise/analysis/changes.hpp"
#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/davar_adaptive.hpp"
#include "gyronoise/analysis/davar_tracks.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/io/atomic_file.hpp"
#include "gyronoise/io/changes_output.hpp"
#include "gyronoise/io/output_target.hpp"
#include "gyronoise/io/truth_json.hpp"
#include "gyronoise/plots/changes_plot.hpp"
#include "gyronoise/validation/dynamic_study.hpp"
#include "gyronoise/validation/edge_scoring.hpp"
#include "option_checks.hpp"
#include "record_truth.hpp"
#include "record_options.hpp"

namespace gyronoise::cli {
namespace {

/// Time between the analysis times of the DAVAR methods, s: the dynamic study's default
/// (validation::DynamicStudyOptions::step_s), so both read the same traces.
constexpr double kDavarStepS = 0.1;

struct ChangesArgs {
  RecordOptions record;
  std::string methods = "pelt";
  std::string penalty = "mbic";
  std::optional<double> min_segment_s;
  double confidence = 0.95;
  double fit_confidence = 0.95;
  std::string truth_file;
  std::string output = "table";
  std::string out_file;
  std::string plot_file;
  int threads = 1;
};

// -------- option values

/// --penalty: bic, mbic, or a number > 0 (the penalty per change, manual).
analysis::SegmentationOptions parse_penalty(const std::string& text) {
  analysis::SegmentationOptions o;
  const std::string t = text::lower(text::trim(text));
  if (t == "bic") {
    o.penalty = analysis::PenaltyKind::bic;
    return o;
  }
  if (t == "mbic") return o;
  double v = 0.0;
  const char* last = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), last, v);
  if (t.empty() || ptr != last || ec != std::errc{} || !std::isfinite(v) || !(v > 0.0))
    throw InputError("a penalty is bic, mbic or a finite number > 0 (the penalty per change)",
                     {.key = "--penalty", .value = text});
  o.penalty = analysis::PenaltyKind::manual;
  o.penalty_value = v;
  return o;
}

std::vector<validation::DynamicMethod> methods_of(const ChangesArgs& a) {
  return validation::parse_dynamic_methods(a.methods);
}

// -------- the record

/// The rate samples: a rate record's samples, an angle record's differences over tau0.
std::vector<double> rate_samples(const LoadedRecord& r) {
  const TimeSeries& s = r.series();
  if (s.kind == SampleKind::rate) return s.values;
  std::vector<double> rate(s.values.size() - 1);
  for (std::size_t i = 0; i + 1 < s.values.size(); ++i) rate[i] = (s.values[i + 1] - s.values[i]) / s.sample_interval_s;
  return rate;
}

double time_offset_s(const LoadedRecord& r) { return static_cast<double>(r.first_sample) * r.series().sample_interval_s; }

/// An InputError of a detector names the record (and keeps its key and value).
[[noreturn]] void rethrow_naming(const InputError& e, const std::string& source, const std::string& method) {
  ErrorContext c = e.context();
  if (c.source.empty()) c.source = source + " [" + method + "]";
  throw InputError(e.rule(), c);
}

/// --min-segment past the record: two segments of it must fit.
void check_min_segment(const ChangesArgs& a, const LoadedRecord& r, std::size_t samples) {
  if (!a.min_segment_s) return;
  const double duration = static_cast<double>(samples) * r.series().sample_interval_s;
  if (2.0 * *a.min_segment_s > duration)
    throw InputError("two segments of this length do not fit in the record (" + r.source() + ", " +
                         text::number(duration, 8) + " s)",
                     {.source = r.source(), .key = "--min-segment", .value = text::number(*a.min_segment_s)});
}

// -------- detectors

struct Detection {
  std::vector<analysis::DetectedEdge> edges;
  std::optional<double> penalty;
};

Detection run_segmentation(const ChangesArgs& a, const validation::DynamicMethod& m, std::span<const double> rate,
                           double tau0, double t0) {
  analysis::SegmentationOptions o = parse_penalty(a.penalty);
  o.method = m.kind == validation::DynamicMethod::Kind::pelt ? analysis::SegmentationMethod::pelt
                                                             : analysis::SegmentationMethod::binseg;
  o.confidence = a.confidence;
  if (a.min_segment_s) {
    const double unit_s = static_cast<double>(analysis::segmentation_block(o)) * tau0;
    o.min_segment = std::max<long>(1, std::lround(std::ceil(*a.min_segment_s / unit_s - 1e-9)));
  }
  analysis::Segmentation s = analysis::segment_record(rate, tau0, t0, o);
  return {std::move(s.edges), s.penalty};
}

/// The overlapping deviation at tau0 of each window at the middle of its span, the trace
/// the dynamic study reads (docs/dynamic-validation.md, "The trace").
analysis::DavarTrace short_tau_trace(std::span<const double> phase, double tau0, double t0,
                                     std::span<const analysis::DavarWindow> windows, int threads) {
  analysis::DavarOptions o;
  o.estimator = analysis::Estimator::oadev;
  o.taus.kind = analysis::TauGrid::Kind::list;
  o.taus.taus_s = {tau0};
  o.threads = threads;
  const analysis::DavarSurface surface = analysis::davar(phase, tau0, units::si_unit(units::Dimension::rate), windows, o);
  analysis::DavarTrace trace;
  for (std::size_t k = 0; k < surface.windows.size(); ++k) {
    const analysis::DavarWindow& w = surface.windows[k];
    GYRONOISE_EXPECTS(surface.count(k) > 0);
    trace.time_s.push_back(t0 + (static_cast<double>(w.start) + 0.5 * static_cast<double>(w.length)) * tau0);
    trace.value.push_back(surface.deviation(k, 0));
    trace.window_s.push_back(static_cast<double>(w.length) * tau0);
  }
  return trace;
}

Detection run_davar(const ChangesArgs& a, const validation::DynamicMethod& m, std::span<const double> rate,
                    std::span<const double> phase, double tau0, double t0, const std::string& source) {
  const auto n = static_cast<long>(rate.size());
  const long step = std::max<long>(1, std::lround(kDavarStepS / tau0));
  std::vector<analysis::DavarWindow> windows;
  if (m.kind == validation::DynamicMethod::Kind::davar_fixed) {
    if (m.window > n)
      throw InputError("the window is longer than the record (" + std::to_string(n) + " samples)",
                       {.source = source, .key = "--method", .value = m.name()});
    windows = analysis::fixed_windows(n, m.window, step, analysis::WindowPlacement::inside);
  } else {
    analysis::AdaptiveWindowOptions o;
    o.step = step;
    windows = analysis::adaptive_windows(rate, tau0, o).windows;
  }
  analysis::TraceEdgeOptions t;
  t.confidence = a.confidence;
  if (a.min_segment_s) t.min_duration_s = *a.min_segment_s;
  return {analysis::detect_edges_on_trace(short_tau_trace(phase, tau0, t0, windows, a.threads), t), std::nullopt};
}

// -------- segments and their fits

/// The segments between the edges; each fitted on the stretch between the intervals of
/// its edges, so that samples whose regime is uncertain stay out of its curve.
std::vector<io::ChangesSegment> segments_between(std::span<const analysis::DetectedEdge> edges, double t0,
                                                 double t_end) {
  std::vector<io::ChangesSegment> segments(edges.size() + 1);
  for (std::size_t k = 0; k < segments.size(); ++k) {
    io::ChangesSegment& s = segments[k];
    s.start_s = k == 0 ? t0 : edges[k - 1].time_s;
    s.end_s = k == edges.size() ? t_end : edges[k].time_s;
    s.fit_start_s = k == 0 ? t0 : std::max(edges[k - 1].ci_high_s, s.start_s);
    s.fit_end_s = k == edges.size() ? t_end : std::min(edges[k].ci_low_s, s.end_s);
    s.fit_end_s = std::max(s.fit_end_s, s.fit_start_s);  // overlapping intervals: nothing to fit
  }
  return segments;
}

/// The window of a segment's fitted stretch in phase points ([start, start + length],
/// samples start .. start + length - 1), or nullopt when it is shorter than a window.
std::optional<analysis::DavarWindow> fit_window(const io::ChangesSegment& s, double t0, double tau0, long n) {
  const long first = std::clamp<long>(std::lround(std::ceil((s.fit_start_s - t0) / tau0 - 1e-9)), 0, n);
  const long end = std::clamp<long>(std::lround(std::floor((s.fit_end_s - t0) / tau0 + 1e-9)), 0, n);
  if (end - first < analysis::kMinWindowLength) return std::nullopt;
  return analysis::DavarWindow{.centre = first + (end - first) / 2, .start = first, .length = end - first};
}

void fit_segments(const ChangesArgs& a, const LoadedRecord& r, std::vector<io::ChangesSegment>& segments) {
  if (r.series().rate_unit().dimension != units::Dimension::rate) {
    // Fractional-frequency data can be segmented, but N, B, K are a gyro's coefficients.
    for (io::ChangesSegment& s : segments) s.failure = "dimensionless data: no gyro coefficients to fit";
    return;
  }
  const double tau0 = r.series().sample_interval_s, t0 = time_offset_s(r);
  const long n = static_cast<long>(r.phase.size()) - 1;
  std::vector<analysis::DavarWindow> windows;
  std::vector<std::size_t> fitted;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const auto w = fit_window(segments[k], t0, tau0, n);
    if (!w) {
      segments[k].failure = segments[k].fit_end_s <= segments[k].fit_start_s
                                ? "its edges' intervals overlap: no sample is left to fit"
                                : "fewer than " + std::to_string(analysis::kMinWindowLength) +
                                      " samples between its edges' intervals";
      continue;
    }
    segments[k].fit_samples = w->length;
    windows.push_back(*w);
    fitted.push_back(k);
  }
  if (windows.empty()) return;
  analysis::DavarOptions d;  // octave taus up to a third of each stretch (the tracks' grid)
  d.threads = a.threads;
  const analysis::DavarSurface surface = analysis::davar(r.phase, tau0, r.series().rate_unit(), windows, d);
  analysis::TrackOptions t;
  t.fit.confidence = a.fit_confidence;
  t.threads = a.threads;
  const analysis::CoefficientTracks tracks =
      r.about(analysis::Estimator::oadev, [&] { return analysis::coefficient_tracks(surface, t); });
  for (std::size_t i = 0; i < fitted.size(); ++i) {
    io::ChangesSegment& s = segments[fitted[i]];
    const analysis::TrackPoint& p = tracks.points[i];
    s.fit_ok = p.ok;
    s.failure = p.failure;
    s.chi2_per_dof = p.ok ? p.chi2_per_dof : 0.0;
    s.terms = p.terms;
  }
}

// -------- truth

struct TruthEdges {
  std::string axis;
  std::vector<validation::ReferenceEdge> edges;
  double duration_s = 0.0;
};


bool acts_on(const simulator::TruthBurst& b, const std::string& axis) {
  return b.axes.empty() || std::find(b.axes.begin(), b.axes.end(), axis) != b.axes.end();
}

/// Sum of log(after / before) over the coefficients a step changes (a level from or to
/// zero a rise or a fall): validation::reference_edges' direction rule.
double log_balance(const simulator::TruthSegment& before, const simulator::TruthSegment& after) {
  double sum = 0.0;
  for (NoiseTerm t : kAllTerms) {
    const double x = before.coefficients[t], y = after.coefficients[t];
    if (x == y) continue;
    sum += x == 0.0 ? 1.0 : y == 0.0 ? -1.0 : std::log(y / x);
  }
  return sum;
}

/// The reference edges of a truth.json, as validation::reference_edges gives them for the
/// scenario (docs/dynamic-validation.md, "Reference edges and scoring"): a burst's start +
/// ramp / 2 (onset) and its end - ramp / 2 (rest); a step outside the bursts (a change of
/// the truth's segments, abrupt, or the middle of its ramp segment) where the levels
/// change, an onset when they rise on balance.
std::vector<validation::ReferenceEdge> truth_reference_edges(const simulator::Truth& t, const std::string& axis) {
  std::vector<validation::ReferenceEdge> edges;
  for (std::size_t i = 0; i < t.bursts.size(); ++i) {
    const simulator::TruthBurst& b = t.bursts[i];
    if (!acts_on(b, axis)) continue;
    edges.push_back({b.start_s + 0.5 * b.ramp_s, analysis::EdgeDirection::onset, validation::EdgeEvent::burst, i, b.ramp_s});
    edges.push_back({b.end_s - 0.5 * b.ramp_s, analysis::EdgeDirection::rest, validation::EdgeEvent::burst, i, b.ramp_s});
  }
  const auto it = std::find_if(t.axes.begin(), t.axes.end(), [&](const simulator::AxisTruth& x) { return x.name == axis; });
  GYRONOISE_EXPECTS(it != t.axes.end());
  const auto& seg = it->segments;
  std::size_t steps = 0;
  for (std::size_t k = 1; k < seg.size(); ++k) {
    if (seg[k].in_burst || seg[k - 1].in_burst || !seg[k - 1].stationary) continue;
    const bool ramp = !seg[k].stationary && k + 1 < seg.size() && !seg[k + 1].in_burst;
    const simulator::TruthSegment& after = ramp ? seg[k + 1] : seg[k];
    const double balance = log_balance(seg[k - 1], after);
    if (balance == 0.0 || (!ramp && !seg[k].stationary)) continue;
    const double time = ramp ? 0.5 * (seg[k].start_s + seg[k].end_s) : seg[k].start_s;
    const double ramp_s = ramp ? seg[k].end_s - seg[k].start_s : 0.0;
    edges.push_back({time, balance > 0 ? analysis::EdgeDirection::onset : analysis::EdgeDirection::rest,
                     validation::EdgeEvent::step, steps++, ramp_s});
  }
  std::stable_sort(edges.begin(), edges.end(), [](const auto& x, const auto& y) { return x.time_s < y.time_s; });
  return edges;
}

std::optional<TruthEdges> read_truth(const ChangesArgs& a, const LoadedRecord& r) {
  if (a.truth_file.empty()) return std::nullopt;
  const io::TruthFile file = io::read_truth_json(a.truth_file);
  check_truth_matches(file.truth, r, a.record.start_s || a.record.end_s, a.truth_file);
  TruthEdges t;
  t.axis = truth_axis(file, r, a.truth_file);
  t.edges = truth_reference_edges(file.truth, t.axis);
  t.duration_s = file.truth.duration_s;
  return t;
}

/// The reference edges inside the analysed stretch (a --start / --end cut scores only
/// what the detectors saw).
std::vector<validation::ReferenceEdge> edges_within(const TruthEdges& t, double from_s, double to_s) {
  std::vector<validation::ReferenceEdge> inside;
  for (const auto& e : t.edges)
    if (e.time_s >= from_s && e.time_s <= to_s) inside.push_back(e);
  return inside;
}

// -------- the run

io::ChangesMethodResult run_method(const ChangesArgs& a, const validation::DynamicMethod& m, const LoadedRecord& r,
                                   std::span<const double> rate, const std::optional<TruthEdges>& truth) {
  const double tau0 = r.series().sample_interval_s, t0 = time_offset_s(r);
  const double t_end = t0 + static_cast<double>(rate.size()) * tau0;
  io::ChangesMethodResult result;
  result.method = m.name();
  Detection d;
  try {
    d = m.is_davar() ? run_davar(a, m, rate, r.phase, tau0, t0, r.source()) : run_segmentation(a, m, rate, tau0, t0);
  } catch (const InputError& e) {
    rethrow_naming(e, r.source(), m.name());
  }
  result.edges = std::move(d.edges);
  result.penalty = d.penalty;
  result.segments = segments_between(result.edges, t0, t_end);
  fit_segments(a, r, result.segments);
  if (truth) {
    result.reference = edges_within(*truth, t0, t_end);
    result.score = validation::score_record_edges(result.edges, result.reference, t_end - t0);
  }
  return result;
}

io::ChangesReport build_report(const ChangesArgs& a, const LoadedRecord& r, std::span<const double> rate,
                               const std::optional<TruthEdges>& truth) {
  io::ChangesReport report;
  report.source = r.source();
  report.data_column = r.record.info.data_column;
  report.samples = static_cast<long>(rate.size());
  report.sample_interval_s = r.series().sample_interval_s;
  report.time_offset_s = time_offset_s(r);
  report.edge_confidence = a.confidence;
  report.fit_confidence = a.fit_confidence;
  if (truth) {
    report.truth_source = a.truth_file;
    report.truth_axis = truth->axis;
  }
  for (const validation::DynamicMethod& m : methods_of(a)) report.methods.push_back(run_method(a, m, r, rate, truth));
  return report;
}

void draw_picture(const ChangesArgs& a, const LoadedRecord& r, std::span<const double> rate,
                  const io::ChangesReport& report, const std::optional<TruthEdges>& truth) {
  plots::ChangesPicture p;
  const std::string name = r.source() == "-" ? "standard input" : std::filesystem::path(r.source()).filename().string();
  p.title = "gyronoise changes: " + name + ", " + r.record.info.data_column;
  // In --output-units when given, else deg/h as every picture of the tool
  // (plots::default_deviation_unit); dimensionless data in its own unit.
  const units::Unit native = r.series().rate_unit();
  const units::Unit& standard = plots::default_deviation_unit();
  const units::Unit unit = !a.record.output_units.empty() ? result_units(r.series(), a.record.output_units).rate
                           : standard.dimension == native.dimension ? standard
                                                                    : native;
  const double factor = units::convert(1.0, native, unit);
  std::vector<double> drawn(rate.begin(), rate.end());
  for (double& v : drawn) v *= factor;
  p.samples = drawn;
  p.tau0 = report.sample_interval_s;
  p.t0_s = report.time_offset_s;
  p.y_label = "rate [" + std::string(unit.symbol) + "]";
  for (const io::ChangesMethodResult& m : report.methods) p.methods.push_back({m.method, m.edges});
  if (truth)
    for (const auto& e : report.methods.front().reference) p.true_edges_s.push_back(e.time_s);
  plots::plot_changes(a.plot_file, p);
}

/// The gyro axes of a bag are analysed (the segments' fits are the gyro's N, B, K); a
/// bag of several axes gives one result per axis, and --truth and --plot, which describe
/// one record, need one axis.
void check_bag_axes(const ChangesArgs& a) {
  if (a.record.axis.empty()) return;  // the default: gyro (and no --axis on a record that is not a bag)
  const std::vector<io::ImuAxis> axes = parse_axes(a.record.axis);
  if (!std::all_of(axes.begin(), axes.end(), io::is_gyro))
    throw UsageError("changes fits the gyro's N, B and K on each segment; choose gyro axes with --axis (gx, gy, gz, "
                     "gyro)");
}

void check_one_record(const ChangesArgs& a, std::size_t axes) {
  if (axes < 2) return;
  if (!a.truth_file.empty()) throw UsageError("--truth describes one record; choose one axis with --axis");
  if (!a.plot_file.empty()) throw UsageError("the picture shows one axis; choose it with --axis (gx, gy, gz)");
}

/// What one analysed record gives: its report, and the rate samples the picture draws.
struct AxisRun {
  io::ChangesReport report;
  std::vector<double> rate;
  std::optional<TruthEdges> truth;
};

AxisRun run_axis(const ChangesArgs& a, const LoadedRecord& record) {
  AxisRun run;
  run.rate = rate_samples(record);
  check_min_segment(a, record, run.rate.size());
  run.truth = read_truth(a, record);
  run.report = build_report(a, record, run.rate, run.truth);
  return run;
}

std::string format_runs(const ChangesArgs& a, const std::vector<LoadedAxis>& axes, const std::vector<AxisRun>& runs) {
  const io::ChangesOutputFormat format = io::parse_changes_output_format(a.output);
  const LoadedAxis& first = axes.front();
  if (!first.stamps) return io::format_changes(runs.front().report, format);
  io::BagChangesReport bag{first.record.source(), first.bag_format, first.topic, *first.stamps, {}};
  for (std::size_t k = 0; k < axes.size(); ++k) bag.axes.push_back({axes[k].axis, runs[k].report});
  return io::format_changes_bag(bag, format);
}

int run_changes(const ChangesArgs& a) {
  check_record_options(a.record);
  check_bag_axes(a);
  io::check_distinct_outputs({{"--out", a.out_file}, {"--plot", a.plot_file}});
  if (!a.out_file.empty()) io::check_output_target(a.out_file);
  if (!a.plot_file.empty()) io::check_output_target(a.plot_file);
  const std::vector<LoadedAxis> axes = load_axes(a.record);
  check_one_record(a, axes.size());
  std::vector<AxisRun> runs;
  for (const LoadedAxis& axis : axes) runs.push_back(run_axis(a, axis.record));
  const std::string text = format_runs(a, axes, runs);
  std::unique_ptr<io::AtomicFile> out;
  if (!a.out_file.empty()) {
    out = std::make_unique<io::AtomicFile>(a.out_file);
    out->stream() << text;
  }
  if (!a.plot_file.empty())
    draw_picture(a, axes.front().record, runs.front().rate, runs.front().report, runs.front().truth);
  if (out)
    out->commit();
  else
    std::cout << text << std::flush;
  return 0;
}

// -------- options

void add_changes_options(CLI::App& sub, ChangesArgs& a) {
  add_record_options(sub, a.record);
  sub.add_option("--method", a.methods,
                 "detectors, comma-separated: pelt (penalised segmentation, exact; default), binseg (binary "
                 "segmentation), davar:L (edges on the short-tau deviation of fixed DAVAR windows of L samples, "
                 "L odd, e.g. davar:1001), davar:adaptive (the same on PID-DAVAR's adaptive windows)")
      ->check(parsed_by([](const std::string& t) { validation::parse_dynamic_methods(t); }, "LIST"))
      ->capture_default_str();
  sub.add_option("--penalty", a.penalty,
                 "pelt, binseg: penalty per change: mbic (changepoint's default: no false change in 100 records "
                 "of 10 min of white noise), bic, or a number > 0. docs/changes.md, \"Penalties\"")
      ->check(parsed_by([](const std::string& t) { parse_penalty(t); }, "mbic|bic|X"))
      ->capture_default_str();
  sub.add_option("--min-segment", a.min_segment_s,
                 "shortest segment, s (pelt, binseg: rounded up to whole blocks of 10 samples; default 2 blocks); "
                 "davar methods: the shortest disturbance kept (default none)")
      ->check(real_in(0.0, std::numeric_limits<double>::infinity(), End::open))
      ->type_name("SECONDS");
  sub.add_option("--confidence", a.confidence, "two-sided probability of each edge's interval")
      ->check(confidence_level())
      ->capture_default_str();
  sub.add_option("--fit-confidence", a.fit_confidence,
                 "two-sided probability of each segment's coefficient intervals (a bound's one-sided level)")
      ->check(confidence_level())
      ->capture_default_str();
  sub.add_option("--threads", a.threads, "worker threads; the results are identical for every count")
      ->check(integer_in(1, 256))
      ->capture_default_str();
  sub.add_option("--truth", a.truth_file,
                 "a simulator's truth.json for this record: its bursts' and steps' edges (half-way through each "
                 "ramp) are the reference the detected edges are scored against (signed error, interval "
                 "coverage, missed, false alarms, F1 at 0.1, 0.2, 0.5, 1 and 2 s) and drawn on --plot; its "
                 "sample rate and duration must be the record's")
      ->type_name("truth.json");
  sub.add_option("--output", a.output,
                 "table (edges, segments with N [deg/sqrt(h)], B [deg/h], K [deg/h/sqrt(h)], scores), csv (one row "
                 "per segment and method, with the edge it starts at) or json (everything)")
      ->check(CLI::IsMember({"table", "csv", "json"}))
      ->capture_default_str();
  sub.add_option("-o,--out", a.out_file,
                 "write the result to FILE instead of standard output (replaced atomically; a FIFO or device is "
                 "written as a stream; a directory is refused)")
      ->type_name("FILE");
  sub.add_option("--plot", a.plot_file,
                 "draw the signal against time with each method's edges and their intervals, and the true "
                 "edges given --truth, to FILE.png or FILE.svg")
      ->check(picture_name());
  sub.footer("Times are in s from the record's first sample (--start included), as a truth's. The detectors, "
             "their intervals and the per-segment fit: docs/changes.md, \"The changes command\".");
}

const Registrar kRegistrar{CommandSpec{
    "changes",
    "mutation points of a record (PELT, binary segmentation, DAVAR edges) with the noise coefficients of each "
    "segment, scored against a truth",
    27,
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<ChangesArgs>();
      add_changes_options(sub, *args);
      return [args] { return run_changes(*args); };
    }}};

}  // namespace
}  // namespace gyronoise::cli
