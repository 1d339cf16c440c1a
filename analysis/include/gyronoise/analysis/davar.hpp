#pragma once
// The dynamic Allan variance (DAVAR; Galleani and Tavella 2009, Stable32's "dynamic
// stability"): at each analysis time, the overlapping Allan (or Hadamard) variance of the
// record cut to a window of L samples centred there, over a tau grid that fits the window.
// The engine, the window placement and the precision argument: docs/davar.md.
//
// A window of L samples is L sample intervals of the record: L rate samples (L + 1 phase
// points), or L + 1 angle readings of an angle record. Every point of a window carries the
// term count, noise type, EDF and interval that allan() gives for the same stretch.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/core/system_memory.hpp"
#include "gyronoise/core/units.hpp"

namespace gyronoise::analysis {

/// One analysis window, in phase-point indices of the record's phase: points
/// [start, start + length] (length + 1 points, `length` sample intervals).
struct DavarWindow {
  long centre = 0;  ///< the analysis sample; analysis time = record start + centre * tau0
  long start = 0;   ///< first phase point of the window
  long length = 0;  ///< L, sample intervals (odd for a centred window)
  bool operator==(const DavarWindow&) const = default;
};

/// The shortest window: L + 1 = 6 phase points, the fewest oadev and ohdev analyse
/// (minimum_phase_points, estimators.hpp), so that every window is one allan() accepts.
inline constexpr long kMinWindowLength = 5;

/// How windows near the ends of the record are placed (the seed paper does not say).
enum class WindowPlacement {
  /// Analysis times only where the centred window lies wholly in the record: for a fixed
  /// window, the first at sample (L - 1) / 2 and the last at N - 1 - (L - 1) / 2 (default).
  inside,
  /// Analysis times over the whole record; a window that would run past an end is moved
  /// inwards to lie wholly in the record, so near the ends its centre is not the analysis
  /// time (the output keeps both).
  shifted,
};
std::string_view name(WindowPlacement p);               ///< "inside", "shifted"
WindowPlacement parse_window_placement(std::string_view text);  ///< throws InputError

/// Fixed windows of `length` sample intervals over a record of `n_intervals` sample
/// intervals (rate samples), analysis times every `step` samples from the first allowed.
/// Throws InputError (key "window" or "step") for an even or too short length
/// (< kMinWindowLength), a window longer than the record, or a step < 1. Inside: centres
/// (L - 1) / 2, (L - 1) / 2 + step, ... while the window fits; shifted: centres 0, step,
/// 2 step, ... up to sample N - 1, each window's start clamped to [0, N - L].
std::vector<DavarWindow> fixed_windows(long n_intervals, long length, long step,
                                       WindowPlacement placement);

/// Places a window of `length` sample intervals at analysis sample `centre` by `placement`
/// (start = centre - (length - 1) / 2; inside: a window that does not fit is a programmer
/// error; shifted: the start clamped to [0, n_intervals - length]). Preconditions
/// (GYRONOISE_EXPECTS): 1 <= length <= n_intervals, 0 <= centre < n_intervals.
DavarWindow place_window(long n_intervals, long centre, long length, WindowPlacement placement);

struct DavarOptions {
  Estimator estimator = Estimator::oadev;  ///< oadev or ohdev (drift-insensitive view)
  /// Generated grids (octave, decade, all, log:K) stop, per window, at floor(L / 3)
  /// samples (the seed's Eq. 14); a listed tau must fit the shortest window (InputError
  /// key "taus" otherwise, naming the tau and the window).
  TauGrid taus{};
  double confidence = 0.683;               ///< two-sided, in (0, 1)
  NoiseIdPolicy noise{};                   ///< automatic, stable32 or fixed (not per_tau)
  EdfModel edf_model = EdfModel::sampled_phase;
  int threads = 1;                         ///< in [1, 256]; results identical for every value
  /// Throws InputError naming the option: "estimator" (not oadev or ohdev), "noise"
  /// (per_tau), "noise.alpha" (outside the estimator's range), "confidence", "threads".
  void validate() const;
};

/// What every point of one (window length, factor, noise type) shares: the EDF and the
/// interval per unit deviation (edf.hpp, deviation_interval: an interval scales with its
/// deviation), so that a surface stores per point only its deviation and this class.
struct DavarPointClass {
  int alpha = 0;      ///< the noise type used for the EDF
  double edf = 0.0;
  double low = 0.0;   ///< ci_low / deviation
  double high = 0.0;  ///< ci_high / deviation
  bool operator==(const DavarPointClass&) const = default;
};

/// A DAVAR surface: for each window, one point per tau of its grid (ms[0 .. count), in
/// order), in the record's rate unit. Compact (docs/davar.md, "The surface in memory"):
/// per cell (factor x window, holes past a window's grid included) a deviation and a
/// class index (12 bytes), stored factor by factor; tau,
/// m, the term count, EDF, noise type and interval follow from the window, the factor
/// and the class. point(k, j) and window_points(k) give AllanPoints.
struct DavarSurface {
  Estimator estimator = Estimator::oadev;
  std::vector<DavarWindow> windows;
  /// Window k has first_point[k + 1] - first_point[k] points, numbered first_point[k] +
  /// j in the surface's long form (window by window); size windows + 1.
  std::vector<std::size_t> first_point;
  std::vector<long> ms;  ///< ascending factors; window k's grid is a prefix of them
  /// Per (factor j, window k), at j * windows.size() + k: the deviation and the index
  /// into `classes` (entries past a window's grid are 0 and not points). On huge pages;
  /// the allocator default-initialises (system::HugePageAllocator): resize() leaves new
  /// cells unwritten, so a caller that grows these arrays must write what it adds.
  std::vector<double, system::HugePageAllocator<double>> deviations;
  std::vector<std::uint32_t, system::HugePageAllocator<std::uint32_t>> point_class;
  std::vector<DavarPointClass> classes;
  std::optional<units::Unit> rate_unit;
  double tau0_s = 0.0;

  std::size_t size() const { return first_point.empty() ? 0 : first_point.back(); }
  std::size_t count(std::size_t k) const { return first_point[k + 1] - first_point[k]; }
  /// Point j of window k (j < count(k)).
  AllanPoint point(std::size_t k, std::size_t j) const;
  double& deviation(std::size_t k, std::size_t j) { return deviations[j * windows.size() + k]; }
  double deviation(std::size_t k, std::size_t j) const { return deviations[j * windows.size() + k]; }
  std::vector<AllanPoint> window_points(std::size_t k) const;
  /// Every point in the long form (window by window): size() AllanPoints, 64 bytes each.
  std::vector<AllanPoint> all_points() const;
  /// f(k, j, point(k, j)) for every point, window by window, taus ascending.
  template <class F>
  void for_each_point(const F& f) const {
    for (std::size_t k = 0; k < windows.size(); ++k)
      for (std::size_t j = 0; j < count(k); ++j) f(k, j, point(k, j));
  }
  /// Window k as an AllanCurve (unit, tau0, n_phase_points = length + 1), ready for
  /// in_unit() and fit_input().
  AllanCurve curve(std::size_t k) const;

  /// A surface from its points, window by window (points[first_point[k] + j] = point j of
  /// window k): for tests and for callers that build a surface by other means. ms are the
  /// factors of the window with the most points. Preconditions: the sizes agree and each
  /// window's factors are a prefix of ms.
  static DavarSurface from_points(Estimator estimator, std::vector<DavarWindow> windows,
                                  std::vector<std::size_t> first_point, std::span<const AllanPoint> points,
                                  std::optional<units::Unit> rate_unit, double tau0_s);
};

/// The surface with its deviations and intervals in `rate_unit` (of the same dimension),
/// by one factor as in_unit() converts a curve (allan.hpp). Throws InputError (source
/// "surface", key "unit") for a surface without a unit or a unit of another dimension.
DavarSurface in_unit(DavarSurface surface, const units::Unit& rate_unit);

/// The fast exact engine: per tau one pass over the phase (prefix sums of the squared
/// second, or third, differences, accumulated in double-double), then O(1) per window;
/// memory a few arrays of the windows' count, never one per tau of the record. `phase`
/// is the record's phase (record_phase, phase.hpp) in rate_unit * s; windows lie in it.
/// Throws InputError as allan() does for bad options (DavarOptions::validate), a listed
/// tau that does not fit the shortest window (key "taus"), a non-finite phase (key
/// "phase data"), or a surface larger than the memory available (key "step").
/// Preconditions (GYRONOISE_EXPECTS): every window has length >= kMinWindowLength and
/// lies in the phase (start >= 0, start + length <= phase.size() - 1).
DavarSurface davar(std::span<const double> phase, double tau0, const units::Unit& rate_unit,
                   std::span<const DavarWindow> windows, const DavarOptions& options);

/// The plain reference: each window's phase handed to allan() (kept for the tests and
/// the benchmarks' comparison). Same result as davar() to rounding.
DavarSurface davar_reference(std::span<const double> phase, double tau0,
                             const units::Unit& rate_unit, std::span<const DavarWindow> windows,
                             const DavarOptions& options);

}  // namespace gyronoise::analysis
