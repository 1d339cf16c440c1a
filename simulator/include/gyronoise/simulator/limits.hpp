#pragma once
// The largest values and counts a scenario may hold (Scenario::validate() refuses the
// rest, naming the key and the bound). Why these bounds: together they keep every
// generated sample, every sum the Allan analysis forms from a record and every truth
// number finite, for any record the memory check lets through, with room to spare:
//  * the largest rate a sample can reach is below ~1e18 rad/s: the white angle noise
//    Q fs (e[n+1] - e[n]) <= 1e6 rad x 1e9 Hz x ~80 (normals stay within ~40 sigma),
//    the ramp R T <= 1e6 rad/s^2 x 1e10 s, the rest smaller; vibrations and levels are
//    bounded per axis;
//  * the integrated angle is then below 1e18 x 1e10 s = 1e28 rad, its second
//    differences squared below 1e57, and their sum over at most 1e12 samples 1e69;
//  * the truth's expected Allan variances reach at most ~1e32 (R^2 tau^2 / 2 at
//    tau = 1e10 s, 3 Q^2 / tau^2 at tau = 1e-9 s).
// All far below the 1.8e308 a double holds; real gyros sit more than ten orders of
// magnitude below every bound. SI units (rad, s, Hz).
#include <cstddef>

namespace gyronoise::simulator::limits {

inline constexpr double kMaxSampleRateHz = 1e9;   ///< sample_rate_hz
inline constexpr double kMaxDurationS = 1e10;     ///< duration_s (~317 years)
inline constexpr double kMaxSamples = 1e12;       ///< samples per axis, round(fs T)

inline constexpr double kMaxRate = 1e6;           ///< rad/s: B, bias, amplitudes, Gauss-Markov sigma
inline constexpr double kMaxAngle = 1e6;          ///< rad: Q, quantizer_step
inline constexpr double kMinQuantizerStep = 1e-15; ///< rad, when a quantizer is given (1/D stays finite)
inline constexpr double kMaxAngleRandomWalk = 1e6; ///< rad/sqrt(s): N
inline constexpr double kMaxRateRandomWalk = 1e6;  ///< rad/s^1.5: K
inline constexpr double kMaxRateRamp = 1e6;        ///< rad/s^2: R
inline constexpr double kMaxFrequencyHz = 1e12;   ///< vibration frequency (aliasing above fs/2 is modelled)
inline constexpr double kMaxPhaseRad = 1e6;       ///< |phase_rad|
inline constexpr double kMaxFactor = 1e6;         ///< an event's {factor: F}
inline constexpr double kMaxCorrelationTimeS = 1e12; ///< Gauss-Markov correlation time

/// Counts. The simulator's cost is linear in the events (n log n for the sort), but
/// every event acting on an axis adds up to four truth segments, each with its expected
/// ADEV curve, to truth.json: these bound that file and the time to compute it.
inline constexpr std::size_t kMaxAxes = 1024;
inline constexpr std::size_t kMaxVibrationsPerAxis = 1000;
inline constexpr std::size_t kMaxEvents = 100'000;      ///< timeline entries (bursts + steps + ramps)
inline constexpr std::size_t kMaxAxisEvents = 200'000;  ///< sum over axes of the events acting on each

}  // namespace gyronoise::simulator::limits
