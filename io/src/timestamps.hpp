#pragma once
// The time of a record (record_reader.hpp, RecordReadOptions::time_tolerance): a time
// column checked as it is read, the sample interval from it or --rate, and the bounds
// of both. Private to the io library.
#include <cstddef>
#include <string>
#include <vector>

#include "gyronoise/io/record_reader.hpp"

namespace gyronoise::io::detail {

/// The sample intervals (1 / --rate, or a time column's step) the analysis represents:
/// tau0 and the phase tau0 * rate stay far from underflow, and N * tau0 from overflow.
constexpr double kMinSampleInterval = 1e-12;  // 1 THz
constexpr double kMaxSampleInterval = 1e9;    // about 32 years

/// Checks a time column as it is read, without storing it: every step must be > 0 and
/// uniform. The expected step is the median of the first kWarmupSteps steps (those
/// timestamps alone are buffered); a step is uniform when
///   |step - expected| <= tolerance * expected + 8 ulp(max(|t_prev|, |t|)),
/// the second term absorbing the rounding of the timestamps themselves. The sample
/// interval returned is the mean step (t_last - t_first) / (n - 1), which averages the
/// timestamps' rounding.
class TimeChecker {
 public:
  static constexpr std::size_t kWarmupSteps = 1000;

  TimeChecker(std::string column, std::string source, double tolerance);

  /// The timestamp `t` (s) of the row on `line`.
  void add(double t, long line);
  bool expected_known() const { return have_expected_; }
  /// The first timestamp added (s) and its line (0 before any).
  double first_time() const { return first_; }
  long first_line() const { return first_line_; }

  /// A checker for the rows that follow this one's in the file, parsed on their own
  /// (another thread): same column, rule and expected step, no timestamps yet.
  TimeChecker continuation() const;

  /// Joins the checker of the rows that directly follow: checks the step between this
  /// one's last timestamp and next's first, then takes over next's last timestamp.
  void absorb(const TimeChecker& next);

  /// The mean step, s (at least 2 timestamps needed).
  double finish();

 private:
  struct Stamp {
    double t;
    long line;
  };

  void check_increasing(double t, long line) const;
  void fix_expected_step();
  void check_uniform(double t_prev, long line_prev, double t, long line) const;

  std::string column_;
  std::string source_;
  double tolerance_;
  std::vector<Stamp> warmup_;
  double expected_ = 0.0;
  bool have_expected_ = false;
  double first_ = 0.0;
  long first_line_ = 0;
  double previous_ = 0.0;
  long previous_line_ = 0;
  std::size_t count_ = 0;
};

/// The sample interval from the time column (`from_time`, when `has_time`) and/or the
/// rate option, which must agree.
double sample_interval(const RecordReadOptions& options, double from_time, bool has_time,
                       const std::string& source);

/// A sample interval from a time column must lie in the range --rate has (see
/// RecordReadOptions::validate), and the record's duration must be finite.
void check_record_times(double tau0, std::size_t n, const std::string& time_column, const std::string& source);

}  // namespace gyronoise::io::detail
