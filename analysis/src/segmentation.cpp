// Penalised segmentation of a rate record: options, the analysed units, the penalty,
// the search, and each change's direction, contrast and interval. The costs, the
// penalties and the interval are stated in docs/changes.md ("Segmentation").
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gyronoise/analysis/changes.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "segment_cost.hpp"
#include "segmentation_problem.hpp"
#include "segmentation_refine.hpp"
#include "segmentation_search.hpp"

namespace gyronoise::analysis {

std::string_view name(EdgeDirection d) { return d == EdgeDirection::onset ? "onset" : "rest"; }

namespace {

/// Blocks and records beyond these are refused before anything is allocated.
constexpr long kMaxBlock = 1'000'000;
constexpr long kMaxSamples = 1L << 40;

InputError option_error(const char* key, const std::string& value, const std::string& rule) {
  return InputError(rule, {.key = key, .value = value});
}

}  // namespace

void SegmentationOptions::validate() const {
  if (penalty == PenaltyKind::manual && !(penalty_value > 0.0 && std::isfinite(penalty_value)))
    throw option_error("penalty_value", text::number(penalty_value),
                       "a manual penalty must be a finite number > 0");
  if (min_segment < 0)
    throw option_error("min_segment", std::to_string(min_segment), "must be >= 0 (0 = default)");
  if (block < 0 || block > kMaxBlock)
    throw option_error("block", std::to_string(block),
                       "must be in [0, " + std::to_string(kMaxBlock) + "] (0 = default)");
  if (cost == SegmentCost::mean_variance && block > 1)
    throw option_error("block", std::to_string(block),
                       "the mean-and-variance cost runs on the samples: block must be 0 or 1");
  if (cost == SegmentCost::mean_variance && min_segment == 1)
    throw option_error("min_segment", "1",
                       "the mean-and-variance cost needs segments of >= 2 samples");
  if (!(confidence > 0.0 && confidence < 1.0))
    throw option_error("confidence", text::number(confidence), "must lie strictly between 0 and 1");
  if (max_changes < 0)
    throw option_error("max_changes", std::to_string(max_changes), "must be >= 0 (0 = no limit)");
  if (max_changes > 0 && method != SegmentationMethod::binseg)
    throw option_error("max_changes", std::to_string(max_changes),
                       "applies to binary segmentation only");
  if (!(max_transition_s > 0.0 && std::isfinite(max_transition_s)))
    throw option_error("max_transition_s", text::number(max_transition_s),
                       "must be a finite number of seconds > 0");
}

namespace detail {

long effective_block(const SegmentationOptions& options) {
  if (options.block > 0) return options.block;
  return options.cost == SegmentCost::variance ? kDefaultBlock : 1;
}

long effective_min_segment(const SegmentationOptions& options) {
  return options.min_segment > 0 ? options.min_segment : kDefaultMinSegment;
}

int parameters_per_change(SegmentCost cost) { return cost == SegmentCost::variance ? 1 : 2; }

double penalty_per_change(const SegmentationOptions& options, long n_units) {
  const double log_n = std::log(static_cast<double>(n_units));
  const int p = parameters_per_change(options.cost);
  switch (options.penalty) {
    case PenaltyKind::bic: return (p + 1) * log_n;
    case PenaltyKind::mbic: return (p + 2) * log_n;
    case PenaltyKind::manual: return options.penalty_value;
  }
  return options.penalty_value;
}

double interval_threshold(double confidence) { return -2.0 * std::log1p(-std::sqrt(confidence)); }

// The joint 2-parameter cut, -2 log(1 - confidence) (chi^2(2), 5.99 at 95 %), for the
// pair (midpoint, width) projected onto the midpoint: the abrupt cut (7.35) over-covers
// here, because the free width already absorbs part of the profile's rise, and chi^2(1)
// under-covers abrupt changes (measured in docs/changes.md, "Ramped edges").
double transition_threshold(double confidence) { return -2.0 * std::log1p(-confidence); }

namespace {

void check_samples(std::span<const double> y, long block, long min_segment) {
  if (static_cast<long double>(y.size()) > kMaxSamples)
    throw InputError("at most " + std::to_string(kMaxSamples) + " samples can be segmented",
                     {.key = "samples", .value = std::to_string(y.size())});
  for (std::size_t i = 0; i < y.size(); ++i)
    if (!std::isfinite(y[i]))
      throw InputError("every sample must be finite",
                       {.key = "sample " + std::to_string(i), .value = text::number(y[i])});
  const long units = static_cast<long>(y.size()) / block;
  if (units < 2 * min_segment)
    throw InputError("the record is too short for two segments of min_segment = " +
                         std::to_string(min_segment) + " units of " + std::to_string(block) +
                         " sample(s) each",
                     {.key = "samples", .value = std::to_string(y.size())});
}

/// Mean by a compensated sum (the variance cost removes it once per record).
double record_mean(std::span<const double> y) {
  const PrefixSum sum(static_cast<long>(y.size()), [&](long i) { return y[static_cast<std::size_t>(i)]; });
  return sum.between(0, static_cast<long>(y.size())) / static_cast<double>(y.size());
}

/// Each block's variance about its own mean (two passes), divisor b - 1.
std::vector<double> block_variances(std::span<const double> y, long block) {
  const long m = static_cast<long>(y.size()) / block;
  std::vector<double> v(static_cast<std::size_t>(m));
  for (long j = 0; j < m; ++j) {
    const auto b = y.subspan(static_cast<std::size_t>(j * block), static_cast<std::size_t>(block));
    double mean = 0.0;
    for (double x : b) mean += x;
    mean /= static_cast<double>(block);
    double ss = 0.0;
    for (double x : b) ss += (x - mean) * (x - mean);
    v[static_cast<std::size_t>(j)] = ss / static_cast<double>(block - 1);
  }
  return v;
}

double mean_square(std::span<const double> x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return s / static_cast<double>(x.size());
}

}  // namespace

SegmentationProblem prepare_segmentation(std::span<const double> y,
                                         const SegmentationOptions& options) {
  options.validate();
  const long block = effective_block(options);
  const long min_segment = effective_min_segment(options);
  check_samples(y, block, min_segment);
  std::vector<double> units;
  CostModel model = CostModel::block_variance;
  if (block > 1) {
    units = block_variances(y, block);
  } else {
    model = options.cost == SegmentCost::variance ? CostModel::variance : CostModel::mean_variance;
    const double mean = record_mean(y);
    units.assign(y.begin(), y.end());
    for (double& x : units) x -= mean;  // harmless for mean_variance, needed for variance
  }
  // Scale of the record: for the floor that keeps log() finite on exact zeros.
  const double scale = block > 1 ? record_mean(units) : mean_square(units);
  if (!(scale > 0.0))
    throw InputError(block > 1 ? "the record is constant within every block: there is no variance to segment"
                               : "the record is constant: there is no variance to segment",
                     {.key = "samples", .value = text::number(y.empty() ? 0.0 : y[0])});
  const long n = static_cast<long>(units.size());
  std::vector<double> levels;
  if (model == CostModel::block_variance) levels = units;
  if (model == CostModel::variance)
    for (double x : units) levels.push_back(x * x);
  const bool mbic = options.penalty == PenaltyKind::mbic;
  return SegmentationProblem{
      .block = block,
      .min_segment = min_segment,
      .units = n,
      .penalty = penalty_per_change(options, n),
      // MBIC's log(n_i) terms: log a + log b - log(a + b) <= log(n / 4) for a + b <= n.
      .prune_constant = mbic ? -std::log(static_cast<double>(n) / 4.0) : 0.0,
      .cost = SegmentCosts(units, model, static_cast<double>(block - 1), 1e-12 * scale, mbic),
      .unit_levels = std::move(levels)};
}

}  // namespace detail

namespace {

using detail::SegmentationProblem;

/// The interval of change k (units) with its neighbours held: the positions whose
/// profile cost is within the threshold of the profile's minimum.
std::pair<long, long> change_interval(const SegmentationProblem& p, long lo, long at, long hi,
                                      double threshold) {
  const long first = lo + p.min_segment, last = hi - p.min_segment;
  double p_min = std::numeric_limits<double>::infinity();
  std::vector<double> profile(static_cast<std::size_t>(last - first + 1));
  for (long t = first; t <= last; ++t) {
    const double v = p.cost(lo, t) + p.cost(t, hi);
    profile[static_cast<std::size_t>(t - first)] = v;
    p_min = std::min(p_min, v);
  }
  long low = at, high = at;
  for (long t = first; t <= last; ++t) {
    if (profile[static_cast<std::size_t>(t - first)] - p_min > threshold) continue;
    low = std::min(low, t);
    high = std::max(high, t);
  }
  return {low, high};
}

/// The transition search of a change (docs/changes.md, "Ramped edges"), in samples.
detail::TransitionSearch transition_search(const SegmentationProblem& p, double tau0,
                                           const SegmentationOptions& options) {
  const double max_width = std::max(1.0, std::round(options.max_transition_s / tau0));
  return {.block = p.block,
          .dof = p.block > 1 ? static_cast<double>(p.block - 1) : 1.0,
          .min_units = p.min_segment,
          .max_width = max_width,
          .step = std::max(1.0, std::round(max_width / 60.0)),
          .threshold = detail::transition_threshold(options.confidence)};
}

Segmentation describe(const SegmentationProblem& p, const detail::Partition& part, double tau0,
                      double t0_s, const SegmentationOptions& options) {
  const double confidence = options.confidence;
  const bool refine = options.refine_transitions && !p.unit_levels.empty();
  const detail::TransitionSearch search = transition_search(p, tau0, options);
  Segmentation out;
  out.penalty = p.penalty;
  out.cost = part.cost;
  const double threshold = detail::interval_threshold(confidence);
  // A mixed block goes to the regime holding most of it: the sample edge lies within
  // half a block of the boundary found, so blocks widen the interval by b / 2.
  const double half_block = p.block > 1 ? 0.5 * static_cast<double>(p.block) : 0.0;
  const auto time_of = [&](double sample) { return t0_s + sample * tau0; };
  for (std::size_t k = 0; k < part.changes.size(); ++k) {
    const long lo = k == 0 ? 0 : part.changes[k - 1];
    const long at = part.changes[k];
    const long hi = k + 1 == part.changes.size() ? p.units : part.changes[k + 1];
    const long sample = at * p.block;
    out.change_samples.push_back(sample);
    const double contrast = p.cost.level(at, hi) / p.cost.level(lo, at);
    const auto direction = contrast > 1.0 ? EdgeDirection::onset : EdgeDirection::rest;
    if (refine) {
      const auto fit = detail::fit_transition(p.unit_levels, lo, at, hi, search);
      out.edges.push_back(DetectedEdge{.time_s = time_of(fit.centre),
                                       .ci_low_s = time_of(fit.low),
                                       .ci_high_s = time_of(fit.high),
                                       .direction = direction,
                                       .contrast = contrast});
      continue;
    }
    // The abrupt change's profile interval, needed only without the refinement.
    const auto [low, high] = change_interval(p, lo, at, hi, threshold);
    out.edges.push_back(DetectedEdge{
        .time_s = time_of(static_cast<double>(sample)),
        .ci_low_s = time_of(static_cast<double>(low * p.block) - half_block),
        .ci_high_s = time_of(static_cast<double>(high * p.block) + half_block),
        .direction = direction,
        .contrast = contrast});
  }
  return out;
}

}  // namespace

Segmentation segment_record(std::span<const double> y, double tau0, double t0_s,
                            const SegmentationOptions& options) {
  if (!(tau0 > 0.0 && std::isfinite(tau0)))
    throw InputError("the sample interval must be a finite number > 0",
                     {.key = "tau0", .value = text::number(tau0)});
  if (!std::isfinite(t0_s))
    throw InputError("the start time must be finite", {.key = "t0", .value = text::number(t0_s)});
  const SegmentationProblem p = detail::prepare_segmentation(y, options);
  const auto part =
      options.method == SegmentationMethod::pelt
          ? detail::pelt(p.cost, p.units, p.min_segment, p.penalty, p.prune_constant)
          : detail::binary_segmentation(p.cost, p.units, p.min_segment, p.penalty,
                                        options.max_changes);
  return describe(p, part, tau0, t0_s, options);
}

}  // namespace gyronoise::analysis

namespace gyronoise::analysis {

long segmentation_block(const SegmentationOptions& options) { return detail::effective_block(options); }

}  // namespace gyronoise::analysis
