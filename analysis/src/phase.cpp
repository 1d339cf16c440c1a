#include "gyronoise/analysis/phase.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "chunked_sum.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/system_memory.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::analysis {

namespace {

/// A zero-filled vector of n doubles. Records of millions of samples are backed by
/// transparent huge pages where the OS offers them (core/system_memory.hpp): one page
/// fault per 2 MB instead of per 4 KB, which on virtual machines is faster than the
/// analysis of the 80 MB phase of 1e7 samples.
std::vector<double> large_vector(std::size_t n) {
  std::vector<double> v;
  v.reserve(n);
  system::advise_huge_pages(v.data(), n * sizeof(double));
  v.resize(n);
  return v;
}

/// Mean of y: 8-lane sums over fixed chunks (vectorisable), chunk sums combined with
/// Neumaier compensation. Its accuracy hardly matters (an error in the mean is a
/// constant rate, to which every estimator is invariant); removing it keeps the
/// phase small.
double mean_of(std::span<const double> y) {
  const long n = static_cast<long>(y.size());
  if (n == 0) return 0.0;
  const double* p = y.data();
  double sum = 0.0, comp = 0.0;
  for (long begin = 0; begin < n; begin += detail::kSumChunk) {
    const long end = std::min(begin + detail::kSumChunk, n);
    detail::Lanes acc{};
    long i = begin;
    for (; i + detail::kLanes <= end; i += detail::kLanes)
      for (int l = 0; l < detail::kLanes; ++l) acc[static_cast<std::size_t>(l)] += p[i + l];
    for (int l = 0; i < end; ++i, ++l) acc[static_cast<std::size_t>(l)] += p[i];
    const double v = detail::combine(acc);
    const double t = sum + v;
    comp += std::fabs(sum) >= std::fabs(v) ? (sum - t) + v : (v - t) + sum;
    sum = t;
  }
  return (sum + comp) / static_cast<double>(n);
}

// The largest |d[i]| of the k-th differences (k = 1 or 2) of v, and the largest |v[i]|,
// in one pass. The maxima are kept in kLanes independent lanes without a branch, so
// the loop vectorises (a maximum does not depend on the order it is taken in: the
// result is the same as a plain loop's). A 1e7-sample record: a few ms.
struct Spread {
  double difference = 0.0;
  double magnitude = 0.0;
};

double largest_of(const detail::Lanes& lanes) {
  return *std::max_element(lanes.begin(), lanes.end());
}

Spread spread_of(std::span<const double> v, int k) {
  const std::size_t n = v.size();
  const double* p = v.data();
  detail::Lanes magnitude{}, difference{};
  const auto difference_at = [p, k](std::size_t i) {
    return k == 1 ? p[i] - p[i - 1] : (p[i] - p[i - 1]) - (p[i - 1] - p[i - 2]);
  };
  const auto lanes = static_cast<std::size_t>(detail::kLanes);
  std::size_t i = 0;
  for (; i < n && i < static_cast<std::size_t>(k); ++i) magnitude[0] = std::max(magnitude[0], std::fabs(p[i]));
  if (k == 1) {
    for (; i + lanes <= n; i += lanes)
      for (std::size_t l = 0; l < lanes; ++l) {
        magnitude[l] = std::max(magnitude[l], std::fabs(p[i + l]));
        difference[l] = std::max(difference[l], std::fabs(p[i + l] - p[i + l - 1]));
      }
  } else {
    for (; i + lanes <= n; i += lanes)
      for (std::size_t l = 0; l < lanes; ++l) {
        magnitude[l] = std::max(magnitude[l], std::fabs(p[i + l]));
        const double d = (p[i + l] - p[i + l - 1]) - (p[i + l - 1] - p[i + l - 2]);
        difference[l] = std::max(difference[l], std::fabs(d));
      }
  }
  for (; i < n; ++i) {
    magnitude[0] = std::max(magnitude[0], std::fabs(p[i]));
    difference[0] = std::max(difference[0], std::fabs(difference_at(i)));
  }
  return {largest_of(difference), largest_of(magnitude)};
}

constexpr double kRelativeVariation = 1e-13;
constexpr double kSmallestVariation = 1e-150;

}  // namespace

void check_record_varies(const TimeSeries& record, const std::string& source) {
  check_record_varies(record.values, record.kind, source, record.name);
}

void check_record_varies(std::span<const double> values, SampleKind kind, const std::string& source,
                         const std::string& key) {
  const bool rate = kind == SampleKind::rate;
  const auto [variation, magnitude] = spread_of(values, rate ? 1 : 2);
  if (variation > kRelativeVariation * magnitude && variation > kSmallestVariation) return;
  const std::string what = rate ? "rate" : "angle";
  const std::string difference = rate ? "first difference" : "second difference";
  const bool all_equal = spread_of(values, 1).difference == 0.0;
  const std::string first = text::number(values.empty() ? 0.0 : values.front(), 3);
  throw InputError(
      variation > 0.0 ? "the " + what + " varies by at most " + text::number(variation, 3) + " (largest " + difference +
                            ") against samples up to " + text::number(magnitude, 3) +
                            ": below 1e-13 of their magnitude or 1e-150, the variation is lost in rounding "
                            "(denormal or constant data; rescale the values, e.g. with --units)"
      : all_equal ? "a constant " + what + " signal (every sample " + first + "): there is no noise to analyse"
                  : "an angle growing at a constant rate (every second difference is 0): there is no noise "
                    "to analyse",
      {.source = source, .key = key});
}

std::vector<double> record_phase(const TimeSeries& record, const std::string& source) {
  check_record_varies(record, source);
  return record.kind == SampleKind::rate ? phase_from_rate(record.values, record.sample_interval_s)
                                         : phase_from_angle(record.values);
}

void check_record_length(Estimator e, const TimeSeries& record, const std::string& source) {
  const bool rate = record.kind == SampleKind::rate;
  const long needed = minimum_phase_points(e) - (rate ? 1 : 0);
  const auto has = static_cast<long>(record.values.size());
  if (has >= needed) return;
  throw InputError("too few samples: " + std::string(name(e)) + " needs at least " + std::to_string(needed) +
                       (rate ? " rate" : " angle") + " samples (this record has " + std::to_string(has) + ")",
                   {.source = source});
}

std::vector<double> phase_from_rate(std::span<const double> rate, double tau0) {
  GYRONOISE_EXPECTS(tau0 > 0.0);
  const double mean = mean_of(rate);
  const std::size_t n = rate.size();
  std::vector<double> x = large_vector(n + 1);
  const double* y = rate.data();
  double* out = x.data();
  // Running sum, four increments at a time: the carried value gets one addition per
  // four samples, so the loop is not bound by the latency of a chain of n additions.
  // Every x[k] is still the carry plus a sum of at most four increments.
  double carry = 0.0;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const double d0 = tau0 * (y[i] - mean), d1 = tau0 * (y[i + 1] - mean);
    const double d2 = tau0 * (y[i + 2] - mean), d3 = tau0 * (y[i + 3] - mean);
    const double p2 = d0 + d1;
    out[i + 1] = carry + d0;
    out[i + 2] = carry + p2;
    out[i + 3] = carry + (p2 + d2);
    carry = carry + (p2 + (d2 + d3));
    out[i + 4] = carry;
  }
  for (; i < n; ++i) {
    carry = carry + tau0 * (y[i] - mean);
    out[i + 1] = carry;
  }
  return x;
}

std::vector<double> phase_from_angle(std::span<const double> angle) {
  std::vector<double> x = large_vector(angle.size());
  if (x.size() < 2) return x;
  const double a0 = angle.front();
  const double slope = (angle.back() - a0) / static_cast<double>(x.size() - 1);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = angle[i] - a0 - slope * static_cast<double>(i);
  return x;
}

}  // namespace gyronoise::analysis
