#pragma once
// Which averaging factors m (tau = m tau0) an analysis evaluates.
#include <string_view>
#include <vector>

namespace gyronoise::analysis {

struct TauGrid {
  enum class Kind {
    octave,      ///< m = 1, 2, 4, 8, ...
    decade,      ///< m = 1, 2, 4, 10, 20, 40, 100, ... (Stable32 "decade")
    all,         ///< every m (Stable32 thins it: see averaging_factors)
    per_decade,  ///< K log-spaced m per decade, rounded, duplicates dropped
    list,        ///< explicit taus in seconds
  };
  Kind kind = Kind::octave;
  int points_per_decade = 10;  ///< for per_decade
  std::vector<double> taus_s;  ///< for list, in s

  /// "octave", "decade", "all", "log:K" (K per decade, an integer in [1, 1000]), or
  /// "0.01,0.1,1" (taus in s, each finite and > 0). Case and surrounding blanks are
  /// ignored. Throws InputError (key "taus") naming the text and the rule.
  static TauGrid parse(std::string_view text);
};

/// The averaging factors of the grid for sample interval tau0 (s), ascending, without
/// duplicates, each in [1, max_m]; empty if max_m < 1 (except for a list, which then
/// throws). Precondition: tau0 > 0 and finite.
///   octave      1, 2, 4, 8, ...
///   decade      1, 2, 4, 10, 20, 40, 100, ...
///   per_decade  round(10^(k/K)), k = 0, 1, 2, ..., duplicates dropped
///   all         Stable32's thinned "all tau" run: m = 1, then m <- m + 1 + floor(m/71),
///               i.e. every m up to 71, then steps of 2 up to 143, 3 up to 215, 4 up to
///               287, 5 up to 357, ... This rule was inferred from (and reproduces
///               exactly) the AF columns of Stable32 1.60's all-tau tables of the
///               1001-point PHASE.DAT for all seven estimators; whether Stable32 scales
///               the constant 71 with the record length cannot be told from them.
///   list        each tau must be a positive multiple of tau0 (to 1e-9 relative): else
///               InputError; m = tau / tau0 > max_m gives InputError "too few samples for
///               tau = ... s (needs m = ..., at most m = ... fits the record)".
std::vector<long> averaging_factors(const TauGrid& grid, double tau0, long max_m);

enum class Estimator;

/// For estimator e on N phase points: the generated grids (octave, decade, all,
/// per_decade) stop at max_averaging_factor(e, N), Stable32's rule; a listed tau is
/// computed whenever the estimator is defined there (m <= largest_defined_factor(e, N),
/// estimators.hpp: e.g. tau = 2 s for every estimator on NBS14's 10 points), and beyond
/// throws InputError "too few samples for tau = ... s (m = ...): adev needs ... phase
/// points = ... rate samples there, the record has ... phase points; the largest tau
/// adev computes on this record is ... s (m = ...)".
std::vector<long> averaging_factors(const TauGrid& grid, double tau0, Estimator e,
                                    long n_phase_points);

}  // namespace gyronoise::analysis
