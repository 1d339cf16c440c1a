// The stamps of a bag topic: rate, jitter, gaps, reordered messages, and the stretch
// analysed (io/bag_stamps.hpp; docs/bags.md "Stamps").
#include "gyronoise/io/bag_stamps.hpp"

#include <algorithm>
#include <cmath>

#include "bag_formats.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::io {
namespace {

double seconds(std::int64_t ns) { return static_cast<double>(ns) / 1e9; }

/// The step from stamp i-1 to stamp i, ns; refuses one that is not positive (reordered
/// or repeated) or that does not fit in 64 bits.
std::int64_t step_ns(const std::vector<std::int64_t>& t, std::size_t i, const std::string& source,
                     const std::string& topic) {
  std::int64_t step = 0;
  if (__builtin_sub_overflow(t[i], t[i - 1], &step) || step <= 0)
    throw bags::bag_error({source, topic, i}, "its stamp " + text::number(seconds(t[i]), 15) +
                                                  " s is not after message " + std::to_string(i - 1) + "'s " +
                                                  text::number(seconds(t[i - 1]), 15) +
                                                  " s: reordered or repeated stamps are refused, the samples' "
                                                  "order being unknown (--time receive uses the bag's record times)");
  return step;
}

std::int64_t median_step(const std::vector<std::int64_t>& t, const std::string& source, const std::string& topic) {
  const std::size_t steps = std::min(t.size() - 1, kMedianSteps);
  std::vector<std::int64_t> first(steps);
  for (std::size_t i = 1; i <= steps; ++i) first[i - 1] = step_ns(t, i, source, topic);
  auto mid = first.begin() + static_cast<std::ptrdiff_t>(steps / 2);
  std::nth_element(first.begin(), mid, first.end());
  return *mid;  // the upper median for an even count: an exact step of the record
}

std::string percent(double fraction) { return text::number(100.0 * fraction, 3) + " %"; }

}  // namespace

StampReport analyse_stamps(const std::vector<std::int64_t>& t, const std::string& source, const std::string& topic,
                           double gap_factor) {
  GYRONOISE_EXPECTS(gap_factor > 1.0);
  if (t.size() < 2)
    throw bags::bag_error({source, topic}, "the topic has " + std::to_string(t.size()) +
                                               " message; a record needs at least 2");
  StampReport r;
  r.messages = t.size();
  const std::int64_t median = median_step(t, source, topic);
  r.median_step_s = seconds(median);
  r.rate_hz = 1e9 / static_cast<double>(median);
  const double gap_ns = gap_factor * static_cast<double>(median);

  // One pass: gaps, the longest stretch, and the steps' moments within stretches
  // (sums in order, so the result does not depend on anything but the stamps).
  std::size_t stretch_first = 0, best_first = 0, best_count = 0;
  double sum = 0.0, sum_sq = 0.0, max_dev = 0.0;
  std::size_t within = 0;
  const auto close_stretch = [&](std::size_t end) {
    if (end - stretch_first > best_count) best_first = stretch_first, best_count = end - stretch_first;
  };
  for (std::size_t i = 1; i < t.size(); ++i) {
    const std::int64_t step = step_ns(t, i, source, topic);
    if (static_cast<double>(step) > gap_ns) {
      r.gaps.push_back({i - 1, seconds(t[i - 1] - t[0]), seconds(step)});
      close_stretch(i);
      stretch_first = i;
      continue;
    }
    const double dev = static_cast<double>(step - median);
    sum += dev;
    sum_sq += dev * dev;
    max_dev = std::max(max_dev, std::abs(dev));
    ++within;
  }
  close_stretch(t.size());
  if (within > 0) {
    const double mean = sum / static_cast<double>(within);
    r.jitter = std::sqrt(std::max(0.0, sum_sq / static_cast<double>(within) - mean * mean)) / static_cast<double>(median);
  }
  r.max_jitter = max_dev / static_cast<double>(median);
  r.stretches = r.gaps.size() + 1;
  r.first = best_first;
  r.count = best_count;
  if (r.count < 2)
    throw bags::bag_error({source, topic}, "every stretch between gaps (steps over " + text::number(gap_factor, 3) +
                                               " times the median step " + text::number(r.median_step_s, 6) +
                                               " s) holds a single message");
  r.start_s = seconds(t[r.first] - t[0]);
  // The mean step (integer span over steps, then to seconds: exact for uniform stamps).
  const auto span = static_cast<double>(t[r.first + r.count - 1] - t[r.first]);
  r.sample_interval_s = span / static_cast<double>(r.count - 1) / 1e9;
  return r;
}

std::string StampReport::summary() const {
  std::string out = std::to_string(messages) + " messages, " + text::number(rate_hz, 6) + " Hz (median step " +
                    text::number(median_step_s, 6) + " s), jitter " + percent(jitter) + " (max " + percent(max_jitter) +
                    "), ";
  if (gaps.empty()) return out + "no gap; analysed: all";
  out += std::to_string(gaps.size()) + (gaps.size() == 1 ? " gap" : " gaps") + " (first after message " +
         std::to_string(gaps.front().after_index) + " at " + text::number(gaps.front().time_s, 10) + " s, " +
         text::number(gaps.front().step_s, 6) + " s long); analysed: the longest of " + std::to_string(stretches) +
         " stretches, messages " + std::to_string(first) + ".." + std::to_string(first + count - 1) + " from " +
         text::number(start_s, 10) + " s";
  return out;
}

}  // namespace gyronoise::io
