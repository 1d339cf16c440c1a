// The time of a record: a time column's checks and the sample interval (timestamps.hpp).
#include "timestamps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::io::detail {
namespace {

// A time or step for a message: six significant digits, as a human reads them.
std::string brief(double v) { return text::number(v, 6); }

}  // namespace

TimeChecker::TimeChecker(std::string column, std::string source, double tolerance)
    : column_(std::move(column)), source_(std::move(source)), tolerance_(tolerance) {
  warmup_.reserve(kWarmupSteps + 1);
}

void TimeChecker::add(double t, long line) {
  if (count_ == 0) {
    first_ = t;
    first_line_ = line;
  }
  if (count_ > 0) check_increasing(t, line);
  if (!have_expected_) {
    warmup_.push_back({t, line});
    if (warmup_.size() == kWarmupSteps + 1) fix_expected_step();
  } else if (count_ > 0) {
    check_uniform(previous_, previous_line_, t, line);
  }
  ++count_;
  previous_ = t;
  previous_line_ = line;
}

TimeChecker TimeChecker::continuation() const {
  GYRONOISE_EXPECTS(have_expected_);
  TimeChecker next(column_, source_, tolerance_);
  next.expected_ = expected_;
  next.have_expected_ = true;
  return next;
}

void TimeChecker::absorb(const TimeChecker& next) {
  if (next.count_ == 0) return;
  if (count_ == 0) {
    *this = next;
    return;
  }
  check_increasing(next.first_, next.first_line_);
  check_uniform(previous_, previous_line_, next.first_, next.first_line_);
  previous_ = next.previous_;
  previous_line_ = next.previous_line_;
  count_ += next.count_;
}

double TimeChecker::finish() {
  if (count_ < 2)
    throw InputError("a time column needs at least 2 samples to give the sample interval",
                     {.source = source_, .key = column_});
  if (!have_expected_) fix_expected_step();
  return (previous_ - first_) / static_cast<double>(count_ - 1);
}

void TimeChecker::check_increasing(double t, long line) const {
  if (!(t > previous_))
    throw InputError("timestamps must increase: step " + brief(t - previous_) + " s after t = " +
                         brief(previous_) + " s on line " + std::to_string(previous_line_),
                     {.source = source_, .line = line, .key = column_, .value = text::number(t)});
}

void TimeChecker::fix_expected_step() {
  std::vector<double> steps;
  for (std::size_t i = 1; i < warmup_.size(); ++i) steps.push_back(warmup_[i].t - warmup_[i - 1].t);
  const auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), mid, steps.end());
  expected_ = *mid;
  have_expected_ = true;
  for (std::size_t i = 1; i < warmup_.size(); ++i)
    check_uniform(warmup_[i - 1].t, warmup_[i - 1].line, warmup_[i].t, warmup_[i].line);
  warmup_.clear();
  warmup_.shrink_to_fit();
}

void TimeChecker::check_uniform(double t_prev, long line_prev, double t, long line) const {
  const double step = t - t_prev;
  const double rounding = 8.0 * std::max(std::abs(t_prev), std::abs(t)) * std::numeric_limits<double>::epsilon();
  if (std::abs(step - expected_) <= tolerance_ * expected_ + rounding) return;
  const std::string rel = text::number(100.0 * (step - expected_) / expected_, 3, text::Sign::always) + "%";
  throw InputError("non-uniform timestamps: step " + brief(step) + " s from line " +
                       std::to_string(line_prev) + " differs from the expected (median) step " +
                       brief(expected_) + " s by " + rel + " (tolerance " +
                       text::number(tolerance_) + " relative)",
                   {.source = source_, .line = line, .key = column_, .value = text::number(t)});
}

double sample_interval(const RecordReadOptions& options, double from_time, bool has_time,
                       const std::string& source) {
  if (!has_time) {
    if (options.sample_rate_hz <= 0.0)
      throw InputError("no time column and no sample rate: give the sample rate in Hz (--rate)",
                       {.source = source});
    return 1.0 / options.sample_rate_hz;
  }
  if (options.sample_rate_hz > 0.0) {
    const double given = 1.0 / options.sample_rate_hz;
    if (std::abs(from_time - given) > options.time_tolerance * given + 1e-15 * given)
      throw InputError("disagrees with the time column, whose step is " + brief(from_time) +
                           " s (" + brief(1.0 / from_time) +
                           " Hz); drop --rate, or ignore the time column with --time-column none",
                       {.source = "--rate", .value = text::number(options.sample_rate_hz)});
  }
  return from_time;
}

void check_record_times(double tau0, std::size_t n, const std::string& time_column,
                        const std::string& source) {
  const bool from_column = !time_column.empty();
  if (from_column && !(tau0 >= kMinSampleInterval && tau0 <= kMaxSampleInterval))
    throw InputError("the time column's step " + brief(tau0) + " s is outside [" + brief(kMinSampleInterval) +
                         ", " + brief(kMaxSampleInterval) + "] s, the sample intervals the analysis can represent",
                     {.source = source, .key = time_column});
  if (!std::isfinite(tau0 * static_cast<double>(n)))
    throw InputError("the record's duration, " + std::to_string(n) + " samples of " + brief(tau0) +
                         " s, is not a finite number of seconds",
                     {.source = source, .key = from_column ? time_column : "--rate"});
}

}  // namespace gyronoise::io::detail
