// Reference edges, one-to-one matching, and the per-record and per-study edge scores
// (edge_scoring.hpp; docs/dynamic-validation.md, "Reference edges and scoring").
#include "gyronoise/validation/edge_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <boost/math/distributions/chi_squared.hpp>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::validation {
namespace {

using analysis::DetectedEdge;
using analysis::EdgeDirection;

constexpr double kSecondsPerHour = 3600.0;

bool acts_on(const std::vector<std::string>& axes, std::string_view axis) {
  return axes.empty() || std::find(axes.begin(), axes.end(), axis) != axes.end();
}

// ---- reference edges -------------------------------------------------------------------

/// The levels a step changes (five coefficients and the Gauss-Markov sigma).
struct Levels {
  std::array<double, 6> value{};
};

Levels levels_of(const simulator::AxisSpec& a) {
  Levels l;
  for (NoiseTerm t : kAllTerms) l.value[static_cast<std::size_t>(t)] = a.coefficients[t];
  l.value[5] = a.gauss_markov.sigma;
  return l;
}

const simulator::Change& change_of(const simulator::CoefficientChange& c, std::size_t level) {
  return level < 5 ? c.terms[level] : c.gauss_markov_sigma;
}

/// Sum of log(new / old) over the levels the step changes; a level from zero counts +1,
/// to zero -1 (a term appearing is a rise). 0: nothing changes.
double balance_of(const simulator::CoefficientChange& change, Levels& levels) {
  double balance = 0.0;
  for (std::size_t l = 0; l < levels.value.size(); ++l) {
    const simulator::Change& c = change_of(change, l);
    if (c.mode == simulator::Change::Mode::keep) continue;
    const double before = levels.value[l];
    const double after = c.apply(before);
    if (before > 0.0 && after > 0.0) balance += std::log(after / before);
    else if (after > 0.0) balance += 1.0;
    else if (before > 0.0) balance -= 1.0;
    levels.value[l] = after;
  }
  return balance;
}

void add_step_edges(const simulator::Scenario& s, const simulator::AxisSpec& axis, std::vector<ReferenceEdge>& out) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < s.steps.size(); ++i)
    if (acts_on(s.steps[i].axes, axis.name)) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return s.steps[a].time_s < s.steps[b].time_s; });
  Levels levels = levels_of(axis);  // each step changes the levels the previous one left
  for (std::size_t i : order) {
    const simulator::CoefficientStep& step = s.steps[i];
    const double balance = balance_of(step.change, levels);
    if (balance == 0.0) continue;
    out.push_back({.time_s = step.time_s + 0.5 * step.ramp_s,
                   .direction = balance > 0.0 ? EdgeDirection::onset : EdgeDirection::rest,
                   .event = EdgeEvent::step,
                   .event_index = i,
                   .ramp_s = step.ramp_s});
  }
}

// ---- matching ----------------------------------------------------------------------------

struct Indexed {
  double time = 0.0;
  std::size_t index = 0;
};

/// The edges of one direction, in time order.
template <class Edge>
std::vector<Indexed> of_direction(std::span<const Edge> edges, EdgeDirection d) {
  std::vector<Indexed> out;
  for (std::size_t i = 0; i < edges.size(); ++i)
    if (edges[i].direction == d) out.push_back({edges[i].time_s, i});
  std::stable_sort(out.begin(), out.end(), [](const Indexed& a, const Indexed& b) { return a.time < b.time; });
  return out;
}

/// Best matching of a prefix: the most matches, then the least total |error|.
struct Best {
  long count = 0;
  double error = 0.0;
  bool better_than(const Best& o) const { return count != o.count ? count > o.count : error < o.error; }
};

/// Exact optimal non-crossing matching of sorted d to sorted r (sequence alignment).
std::vector<std::pair<std::size_t, std::size_t>> align(const std::vector<Indexed>& d, const std::vector<Indexed>& r,
                                                       double margin) {
  const std::size_t n = d.size(), m = r.size();
  std::vector<Best> table((n + 1) * (m + 1));
  const auto at = [&](std::size_t i, std::size_t j) -> Best& { return table[i * (m + 1) + j]; };
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      Best best = at(i - 1, j);
      if (at(i, j - 1).better_than(best)) best = at(i, j - 1);
      const double e = std::fabs(d[i - 1].time - r[j - 1].time);
      if (e <= margin) {
        const Best with{at(i - 1, j - 1).count + 1, at(i - 1, j - 1).error + e};
        if (with.better_than(best)) best = with;
      }
      at(i, j) = best;
    }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::size_t i = n, j = m;
  while (i > 0 && j > 0) {
    const double e = std::fabs(d[i - 1].time - r[j - 1].time);
    const Best& here = at(i, j);
    if (e <= margin && here.count == at(i - 1, j - 1).count + 1 && here.error == at(i - 1, j - 1).error + e) {
      pairs.emplace_back(i - 1, j - 1);
      --i, --j;
    } else if (here.count == at(i - 1, j).count && here.error == at(i - 1, j).error) {
      --i;
    } else {
      --j;
    }
  }
  return pairs;
}

/// Detections farther than the margin from every reference edge cannot match: leaving
/// them out keeps the alignment table small for a detector with many false alarms.
std::vector<Indexed> near_any(const std::vector<Indexed>& d, const std::vector<Indexed>& r, double margin) {
  std::vector<Indexed> out;
  std::size_t j = 0;
  for (const Indexed& e : d) {
    while (j < r.size() && r[j].time < e.time - margin) ++j;
    if (j < r.size() && r[j].time <= e.time + margin) out.push_back(e);
  }
  return out;
}

EdgeMatch match_of(const DetectedEdge& d, std::size_t di, const ReferenceEdge& r, std::size_t ri) {
  EdgeMatch m;
  m.detected = di;
  m.reference = ri;
  m.error_s = d.time_s - r.time_s;
  m.has_interval = d.ci_high_s > d.ci_low_s;
  m.covered = m.has_interval && d.ci_low_s <= r.time_s && r.time_s <= d.ci_high_s;
  return m;
}

// ---- statistics ---------------------------------------------------------------------------

double median_of(std::vector<double> v) {
  GYRONOISE_EXPECTS(!v.empty());
  const auto mid = static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  const double upper = v[static_cast<std::size_t>(mid)];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + mid));
}

double mean_of(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;  // in input order: deterministic
  return sum / static_cast<double>(v.size());
}

double sd_of(const std::vector<double>& v, double mean) {
  double sum = 0.0;
  for (double x : v) sum += (x - mean) * (x - mean);
  return std::sqrt(sum / static_cast<double>(v.size() - 1));
}

std::optional<double> ratio(long num, long den) {
  if (den <= 0) return std::nullopt;
  return static_cast<double>(num) / static_cast<double>(den);
}

MarginScore margin_score(std::span<const DetectedEdge> detected, std::span<const ReferenceEdge> reference,
                         double margin, double hours) {
  const EdgeMatching m = match_edges(detected, reference, margin);
  MarginScore s;
  s.margin_s = margin;
  s.matched = static_cast<long>(m.matches.size());
  s.missed = static_cast<long>(m.missed.size());
  s.false_alarms = static_cast<long>(m.false_alarms.size());
  s.false_alarms_per_hour = static_cast<double>(s.false_alarms) / hours;
  const auto n_detected = static_cast<long>(detected.size());
  const auto n_reference = static_cast<long>(reference.size());
  s.precision = ratio(s.matched, n_detected);
  s.recall = ratio(s.matched, n_reference);
  // Without a reference edge (a static scenario) F1 says nothing: false alarms per hour do.
  if (n_reference > 0) s.f1 = ratio(2 * s.matched, n_detected + n_reference);
  return s;
}

ReferenceEdgeSummary summarise_edge(const ReferenceEdge& ref, std::size_t index,
                                    std::span<const RecordEdgeScore> records) {
  ReferenceEdgeSummary s;
  s.reference = ref;
  s.trials = static_cast<long>(records.size());
  std::vector<double> times, errors, absolute;
  for (const RecordEdgeScore& r : records)
    for (const EdgeMatch& m : r.matching.matches)
      if (m.reference == index) {
        times.push_back(r.detected_time_s[m.detected]);
        errors.push_back(m.error_s);
        absolute.push_back(std::fabs(m.error_s));
      }
  s.found = static_cast<long>(times.size());
  if (times.empty()) return s;
  s.mean_time_s = mean_of(times);
  s.mean_error_s = mean_of(errors);
  s.median_abs_error_s = median_of(absolute);
  if (times.size() >= 2) s.sd_time_s = sd_of(times, *s.mean_time_s);
  return s;
}

MarginSummary summarise_margin(std::size_t k, std::span<const RecordEdgeScore> records, double hours) {
  MarginSummary s;
  s.margin_s = records.front().margins[k].margin_s;
  std::vector<double> f1, precision, recall;
  for (const RecordEdgeScore& r : records) {
    const MarginScore& m = r.margins[k];
    if (m.f1) f1.push_back(*m.f1);
    if (m.precision) precision.push_back(*m.precision);
    if (m.recall) recall.push_back(*m.recall);
    s.false_alarms += m.false_alarms;
  }
  s.trials_with_f1 = static_cast<long>(f1.size());
  if (!f1.empty()) s.mean_f1 = mean_of(f1);
  if (f1.size() >= 2) s.f1_standard_error = sd_of(f1, *s.mean_f1) / std::sqrt(static_cast<double>(f1.size()));
  if (!precision.empty()) s.mean_precision = mean_of(precision);
  if (!recall.empty()) s.mean_recall = mean_of(recall);
  s.false_alarms_per_hour = static_cast<double>(s.false_alarms) / hours;
  return s;
}

/// Garwood's exact upper bound of a Poisson mean at 97.5 %: chi2_0.975(2k + 2) / 2.
double poisson_upper(long k) {
  const boost::math::chi_squared chi2(2.0 * static_cast<double>(k) + 2.0);
  return 0.5 * boost::math::quantile(chi2, 0.975);
}

void summarise_errors(std::span<const RecordEdgeScore> records, EdgeStudyScore& s) {
  std::vector<double> absolute, signed_errors;
  for (const RecordEdgeScore& r : records) {
    for (const EdgeMatch& m : r.matching.matches) {
      absolute.push_back(std::fabs(m.error_s));
      signed_errors.push_back(m.error_s);
      if (!m.has_interval) continue;
      ++s.intervals;
      if (m.covered) ++s.covered;
    }
    s.false_alarms += static_cast<long>(r.matching.false_alarms.size());
  }
  s.matched = static_cast<long>(absolute.size());
  if (!absolute.empty()) {
    s.median_abs_error_s = median_of(absolute);
    s.mean_signed_error_s = mean_of(signed_errors);
  }
  if (s.intervals > 0) {
    s.coverage = static_cast<double>(s.covered) / static_cast<double>(s.intervals);
    const ProportionInterval ci = clopper_pearson(s.covered, s.intervals);
    s.coverage_ci_low = ci.low;
    s.coverage_ci_high = ci.high;
  }
  s.false_alarms_per_hour = static_cast<double>(s.false_alarms) / s.hours;
  s.false_alarms_per_hour_upper = poisson_upper(s.false_alarms) / s.hours;
}

}  // namespace

std::vector<ReferenceEdge> reference_edges(const simulator::Scenario& scenario, std::string_view axis) {
  const auto it = std::find_if(scenario.axes.begin(), scenario.axes.end(),
                               [&](const simulator::AxisSpec& a) { return a.name == axis; });
  if (it == scenario.axes.end())
    throw InputError("not an axis of the scenario",
                     {.source = "edge scoring", .key = "axis", .value = std::string(axis)});
  std::vector<ReferenceEdge> edges;
  for (std::size_t i = 0; i < scenario.bursts.size(); ++i) {
    const simulator::VibrationBurst& b = scenario.bursts[i];
    if (!acts_on(b.axes, axis)) continue;
    const double half_ramp = 0.5 * b.ramp_s;
    edges.push_back({b.start_s + half_ramp, EdgeDirection::onset, EdgeEvent::burst, i, b.ramp_s});
    edges.push_back({b.start_s + b.duration_s - half_ramp, EdgeDirection::rest, EdgeEvent::burst, i, b.ramp_s});
  }
  add_step_edges(scenario, *it, edges);
  std::stable_sort(edges.begin(), edges.end(),
                   [](const ReferenceEdge& a, const ReferenceEdge& b) { return a.time_s < b.time_s; });
  return edges;
}

EdgeMatching match_edges(std::span<const DetectedEdge> detected, std::span<const ReferenceEdge> reference,
                         double margin_s) {
  GYRONOISE_EXPECTS(margin_s >= 0.0 && std::isfinite(margin_s));
  EdgeMatching result;
  std::vector<bool> detected_used(detected.size(), false), reference_used(reference.size(), false);
  for (EdgeDirection dir : {EdgeDirection::onset, EdgeDirection::rest}) {
    const std::vector<Indexed> r = of_direction(reference, dir);
    const std::vector<Indexed> d = near_any(of_direction(detected, dir), r, margin_s);
    for (const auto& [i, j] : align(d, r, margin_s)) {
      const std::size_t di = d[i].index, ri = r[j].index;
      result.matches.push_back(match_of(detected[di], di, reference[ri], ri));
      detected_used[di] = reference_used[ri] = true;
    }
  }
  std::sort(result.matches.begin(), result.matches.end(),
            [](const EdgeMatch& a, const EdgeMatch& b) { return a.reference < b.reference; });
  for (std::size_t i = 0; i < reference.size(); ++i)
    if (!reference_used[i]) result.missed.push_back(i);
  for (std::size_t i = 0; i < detected.size(); ++i)
    if (!detected_used[i]) result.false_alarms.push_back(i);
  return result;
}

void EdgeScoringOptions::validate() const {
  const auto fail = [](const char* key, double v, const std::string& rule) {
    throw InputError(rule, {.source = "edge scoring options", .key = key, .value = text::number(v)});
  };
  if (margins_s.empty()) fail("margins_s", 0.0, "at least one margin is needed");
  for (std::size_t i = 0; i < margins_s.size(); ++i) {
    if (!(margins_s[i] > 0.0) || !std::isfinite(margins_s[i])) fail("margins_s", margins_s[i], "a margin must be finite and > 0 s");
    if (i > 0 && !(margins_s[i] > margins_s[i - 1])) fail("margins_s", margins_s[i], "margins must be ascending");
  }
  if (!(error_margin_s > 0.0) || !std::isfinite(error_margin_s))
    fail("error_margin_s", error_margin_s, "must be finite and > 0 s");
}

RecordEdgeScore score_record_edges(std::span<const DetectedEdge> detected, std::span<const ReferenceEdge> reference,
                                   double duration_s, const EdgeScoringOptions& options) {
  options.validate();
  GYRONOISE_EXPECTS(duration_s > 0.0 && std::isfinite(duration_s));
  const double hours = duration_s / kSecondsPerHour;
  RecordEdgeScore s;
  s.duration_s = duration_s;
  s.reference_edges = static_cast<long>(reference.size());
  s.detected_edges = static_cast<long>(detected.size());
  for (double margin : options.margins_s) s.margins.push_back(margin_score(detected, reference, margin, hours));
  s.matching = match_edges(detected, reference, options.error_margin_s);
  for (const DetectedEdge& d : detected) s.detected_time_s.push_back(d.time_s);
  return s;
}

EdgeStudyScore aggregate_edge_scores(std::span<const ReferenceEdge> reference, std::span<const RecordEdgeScore> records) {
  EdgeStudyScore s;
  s.trials = static_cast<long>(records.size());
  if (records.empty()) return s;
  double seconds = 0.0;
  for (const RecordEdgeScore& r : records) {
    GYRONOISE_EXPECTS(r.margins.size() == records.front().margins.size());
    GYRONOISE_EXPECTS(r.reference_edges == static_cast<long>(reference.size()));
    seconds += r.duration_s;
  }
  s.hours = seconds / kSecondsPerHour;
  for (std::size_t i = 0; i < reference.size(); ++i) s.per_edge.push_back(summarise_edge(reference[i], i, records));
  for (std::size_t k = 0; k < records.front().margins.size(); ++k)
    s.margins.push_back(summarise_margin(k, records, s.hours));
  summarise_errors(records, s);
  return s;
}

}  // namespace gyronoise::validation
