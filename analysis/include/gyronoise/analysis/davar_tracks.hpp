#pragma once
// Coefficient tracks N(t), B(t), K(t) (and Q, R, or automatic terms): the weighted fit
// (fit.hpp) of each DAVAR window's curve, warm-started from the neighbouring window, with
// intervals, and a per-window flag where a coefficient is not resolved there (a window of
// tens of seconds cannot resolve B or K of a MEMS gyro). What a track is, the warm start,
// the cache and what a window resolves: docs/davar-tracks.md.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/core/coefficients.hpp"

namespace gyronoise::analysis {

struct TrackOptions {
  /// Terms of every window's model; nullopt = automatic selection per window (fit.hpp;
  /// started cold in every window: the selection's path has no warm start).
  std::optional<std::vector<NoiseTerm>> terms = std::vector<NoiseTerm>{NoiseTerm::N, NoiseTerm::B,
                                                                       NoiseTerm::K};
  FitOptions fit{};  ///< method ceres or nlopt (weighted); fit.terms is ignored (terms above)
  int threads = 1;   ///< in [1, 256]; results identical for every value
  /// Throws InputError naming the option: "method" (not ceres or nlopt), "threads", and
  /// FitOptions::validate's keys (with `terms` in place of fit.terms).
  void validate() const;
};

/// Windows are fitted in chunks of this many consecutive windows; each chunk starts cold
/// at its first window and warm-starts the rest from their predecessor. The boundaries
/// depend on nothing but the window index, so every thread count gives the same bits.
inline constexpr std::size_t kTrackChunkWindows = 64;

/// One window's fit.
struct TrackPoint {
  /// Indexed by NoiseTerm; SI values; `fitted` false for a term outside the window's model,
  /// `resolved` false where the window does not resolve it: z = a / se(a) < 2 for a listed
  /// term too (its interval then the one-sided bound [0, ci_high] of fit.hpp's rule), or
  /// no interval at all (terms not separable: ci_low = ci_high = value).
  std::array<TermEstimate, 5> terms{};
  bool ok = true;          ///< false: the window's curve could not be fitted (see failure)
  std::string failure;     ///< the rule the window broke when !ok (never a NaN value)
  double chi2_per_dof = 0.0;
  double p_value = 1.0;
};

/// How the windows found their tau-correlation tables (one lookup per window whose
/// curve reached the fit): `built` of the `lookups` were new, the rest hits. Tables are
/// exact functions of (N, taus), so this is about speed only; with threads > 1 the
/// counts may differ from run to run only when the cache had to evict.
struct TrackCacheStats {
  std::size_t lookups = 0;
  std::size_t built = 0;
  double hit_rate() const { return lookups > 0 ? 1.0 - static_cast<double>(built) / static_cast<double>(lookups) : 0.0; }
};

struct CoefficientTracks {
  std::vector<NoiseTerm> terms;     ///< the terms asked for (or every term, automatic)
  std::vector<TrackPoint> points;   ///< one per window of the surface, in order
  double confidence = 0.95;
  TrackCacheStats cache;
};

/// Fits every window of the surface (its curve(k) through fit_input). Tau-correlation
/// tables depend on the window's length: they are cached by length (a window length that
/// changes at every step does not rebuild them). Throws InputError for invalid options,
/// a surface without a rate unit or of dimensionless data (key "unit"), or of an estimator the five-term model
/// does not describe (key "estimator": adev, oadev only).
CoefficientTracks coefficient_tracks(const DavarSurface& surface, const TrackOptions& options = {});

}  // namespace gyronoise::analysis
