#pragma once
// The Allan engine: one estimator over a tau grid, with noise identification,
// equivalent degrees of freedom and a confidence interval at every point.
#include <optional>
#include <span>
#include <vector>

#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/tau_grid.hpp"
#include "gyronoise/core/units.hpp"

namespace gyronoise::analysis {

/// How the noise type alpha (S_y(f) ~ f^alpha, see noise_id.hpp) behind each point's
/// EDF is chosen.
struct NoiseIdPolicy {
  enum class Mode {
    automatic,  ///< identify_alphas_carried (noise_id.hpp): identify_noise where enough
                ///< tau-averages remain, carried over from shorter taus beyond (at most
                ///< the shorter taus' alpha); its intervals cover at every tau of the
                ///< grids (docs/validation.md, "Allan intervals at every tau")
    stable32,   ///< identify_noise at each tau alone, as Stable32 does for its Alpha
                ///< column: lag-1 autocorrelation, B1/R(n) for short data, else the
                ///< previous point's alpha (reproduces Stable32's tables)
    fixed,      ///< one alpha for every tau
    per_tau,    ///< a caller-supplied alpha for each tau (the fit iterates on this)
  };
  Mode mode = Mode::automatic;
  int alpha = 0;                   ///< for fixed; in [-2, 2] ([-4, 2] for hdev, ohdev)
  std::vector<int> alphas;         ///< for per_tau: one per averaging factor, in order
};

struct AllanOptions {
  TauGrid taus{};                  ///< default: octave
  double confidence = 0.683;       ///< two-sided interval probability, in (0, 1)
  NoiseIdPolicy noise{};
  /// Phase model of the EDF (edf.hpp). Default sampled_phase: exact for records of
  /// rate or angle samples (Monte Carlo-checked coverage); stable32 reproduces
  /// Stable32's bounds, which differ from it for the FM noises at m <= 33.
  EdfModel edf_model = EdfModel::sampled_phase;
  int threads = 1;                 ///< worker threads of the estimator sums, in [1, 256];
                                   ///< results are bit-identical for every value
  /// Throws InputError naming the option ("confidence", "noise.alpha", "noise.alphas",
  /// "threads") and the value if an option is out of range. Alphas are checked against
  /// [-4, 2] here and against the estimator's own range by allan().
  void validate() const;
};

/// One point of a curve. deviation, ci_low, ci_high in the curve's rate_unit (TDEV: in
/// rate_unit * s); all finite.
struct AllanPoint {
  double tau_s = 0.0;
  long m = 0;          ///< averaging factor
  long n_terms = 0;    ///< terms averaged (Stable32 "#")
  double deviation = 0.0;
  double ci_low = 0.0;
  double ci_high = 0.0;
  double edf = 0.0;    ///< equivalent degrees of freedom
  int alpha = 0;       ///< the noise type used for the EDF
};

/// One estimator's curve and the facts of the record it came from, so that it can be
/// converted (in_unit) and fitted (fit_input in fit.hpp) without the caller restating them.
struct AllanCurve {
  Estimator estimator = Estimator::oadev;
  std::vector<AllanPoint> points;
  /// Unit of the deviations: the rate unit of the phase x per second (the record's
  /// TimeSeries::rate_unit()); TDEV is in rate_unit * s, which its SI factor takes to
  /// rad (or s). Empty when allan() was not told it: such a curve cannot be converted.
  std::optional<units::Unit> rate_unit;
  double tau0_s = 0.0;       ///< sample interval of the record, s
  long n_phase_points = 0;   ///< N, the phase points the estimates came from
};

/// Runs estimator e over phase data x (see phase.hpp) with sample interval tau0 (s):
/// for each averaging factor of averaging_factors(options.taus, tau0, e, N) the
/// estimate (variance()), its alpha (per options.noise), EDF (edf()) and interval
/// (deviation_interval() at options.confidence). deviation = sqrt(variance); for TDEV
/// the time deviation. Throws InputError if options are invalid, tau0 is not positive
/// and finite, the record is too short for the grid ("too few samples": fewer than 3
/// phase points, no averaging factor fits, or a listed tau beyond the estimator's
/// maximum), per_tau alphas do not match the grid in number, or an alpha is outside the
/// estimator's range.
AllanCurve allan(Estimator e, std::span<const double> x, double tau0, const AllanOptions& options);

/// As above, for phase x in rate_unit * s (analysis::record_phase of a record whose
/// TimeSeries::rate_unit() this is): the curve carries the unit.
AllanCurve allan(Estimator e, std::span<const double> x, double tau0, const units::Unit& rate_unit,
                 const AllanOptions& options);

/// The curve with deviation, ci_low and ci_high expressed in `rate_unit` (TDEV in
/// rate_unit * s), by the ratio of the two units' SI factors. Throws InputError (source
/// "curve", key "unit") when the curve's unit is unknown or of another dimension.
AllanCurve in_unit(AllanCurve curve, const units::Unit& rate_unit);

}  // namespace gyronoise::analysis
