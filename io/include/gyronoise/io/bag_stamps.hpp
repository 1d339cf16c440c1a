#pragma once
// The stamps of an IMU bag topic (io/imu_bag.hpp) and the rule that makes a uniformly
// sampled record of them (docs/bags.md "Stamps"):
//  * a stamp not after the one before (reordered or repeated messages) is refused,
//    naming the message index and both times: the samples' order is then unknown;
//  * a step over gap_factor (1.5) times the median step is a gap: it splits the
//    messages into stretches, and the longest stretch (the first of equal ones) is the
//    record analysed; the gaps are reported, never bridged;
//  * the steps inside the stretch need not be uniform (a driver's or a transport's
//    jitter): the sample interval is the stretch's mean step, as the record reader's
//    for a time column, and the jitter is reported.
// Stamps are integer nanoseconds (exact); times in the report are s.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gyronoise::io {

inline constexpr double kDefaultGapFactor = 1.5;

struct StampGap {
  std::size_t after_index = 0;  ///< the message before the gap (0-based, storage order)
  double time_s = 0.0;          ///< its time, s from the first message
  double step_s = 0.0;          ///< the step over the gap, s
};

struct StampReport {
  std::size_t messages = 0;
  double median_step_s = 0.0;   ///< median of the steps (of the first kMedianSteps)
  double rate_hz = 0.0;         ///< 1 / median_step_s
  /// Relative jitter: the standard deviation of the steps within stretches, divided by
  /// the median step (0 for perfectly uniform stamps).
  double jitter = 0.0;
  /// The largest |step - median| / median within stretches.
  double max_jitter = 0.0;
  std::vector<StampGap> gaps;   ///< every gap, in time order
  std::size_t stretches = 1;    ///< gaps + 1
  std::size_t first = 0;        ///< first message of the stretch analysed
  std::size_t count = 0;        ///< messages in it
  double start_s = 0.0;         ///< its first stamp, s from the first message
  double sample_interval_s = 0.0;  ///< its mean step, s: the record's tau0
  bool fell_back_to_receive_time = false;  ///< set by the caller (ImuSamples)

  /// One line for standard error, e.g. "2160000 messages, 200 Hz (median step 0.005 s),
  /// jitter 0.1 % (max 2 %), no gap; analysed: all".
  std::string summary() const;
};

/// The median is taken over the first this many steps (constant memory; a gap or two
/// among them does not move it).
inline constexpr std::size_t kMedianSteps = 100000;

/// Applies the rule of the file comment to `stamps_ns` (at least 2); InputError naming
/// `source` and `topic` for a reordered or repeated stamp, or when the longest stretch
/// holds fewer than 2 messages.
StampReport analyse_stamps(const std::vector<std::int64_t>& stamps_ns, const std::string& source,
                           const std::string& topic, double gap_factor = kDefaultGapFactor);

}  // namespace gyronoise::io
