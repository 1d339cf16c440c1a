#pragma once
// Coefficient tracks N(t), B(t), K(t) (and Q, R, or automatic terms): the weighted fit
// (fit.hpp) of each DAVAR window's curve, warm-started from the neighbouring window, with
// intervals, and a per-window flag where a coefficient is not resolved there (a window of
// tens of seconds cannot resolve B or K of a MEMS gyro: docs/davar.md, "Tracks").
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/core/coefficients.hpp"

namespace gyronoise::analysis {

struct TrackOptions {
  /// Terms of every window's model; nullopt = automatic selection per window (fit.hpp).
  std::optional<std::vector<NoiseTerm>> terms = std::vector<NoiseTerm>{NoiseTerm::N, NoiseTerm::B,
                                                                       NoiseTerm::K};
  FitOptions fit{};  ///< method ceres or nlopt (weighted); fit.terms is ignored (terms above)
  int threads = 1;   ///< in [1, 256]; results identical for every value
  void validate() const;  ///< throws InputError naming the option
};

/// One window's fit.
struct TrackPoint {
  /// Indexed by NoiseTerm; SI values; `fitted` false for a term outside the window's model,
  /// `resolved` false where the window does not resolve it (one-sided bound, fit.hpp).
  std::array<TermEstimate, 5> terms{};
  bool ok = true;          ///< false: the window's curve could not be fitted (see failure)
  std::string failure;     ///< the rule the window broke when !ok (never a NaN value)
  double chi2_per_dof = 0.0;
  double p_value = 1.0;
};

struct CoefficientTracks {
  std::vector<NoiseTerm> terms;     ///< the terms asked for (or every term, automatic)
  std::vector<TrackPoint> points;   ///< one per window of the surface, in order
  double confidence = 0.95;
};

/// Fits every window of the surface (its curve(k) through fit_input). Tau-correlation
/// tables depend on the window's length: they are cached by length (a window length that
/// changes at every step does not rebuild them). Throws InputError for invalid options or
/// a surface without a rate unit.
CoefficientTracks coefficient_tracks(const DavarSurface& surface, const TrackOptions& options = {});

}  // namespace gyronoise::analysis
