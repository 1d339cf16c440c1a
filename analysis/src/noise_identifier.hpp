#pragma once
// Noise identification over a whole tau grid (internal to the Allan engine): the lag-1
// statistics of every averaging factor come from two sweeps over the record together
// (each m's decimated series x[km] gathered piecewise while a stretch of the record is
// in cache) instead of two passes over the record per m. The results are those of
// identify_noise() at each m (noise_id.hpp), computed by the same code.
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "gyronoise/analysis/noise_id.hpp"

namespace gyronoise::analysis {

/// The B1 rule's decision (identify_noise's B1 fallback, noise_id.hpp step 2) for the
/// ratio b1 at n_terms terms: 1 (a PM noise, which R(n) then splits), 0, -1 or -2. If
/// `margin` is given it receives the least relative distance |b1 / boundary - 1| to the
/// rule's three boundaries (for callers that compute b1 another way).
int b1_decision(double b1, double n_terms, double* margin = nullptr);

/// The B1 rule's three boundaries at a term count (PM | 0 | -1 | -2, ascending), each the
/// geometric mean of its neighbours' expected ratios: what b1_decision(b1, n_terms)
/// computes for every call (six pow), for callers that decide many ratios at few term
/// counts (the DAVAR windows). b1_decision(b1, b1_boundaries(n), margin) equals
/// b1_decision(b1, n, margin) bit for bit: the same values, compared the same way.
using B1Boundaries = std::array<double, 3>;
B1Boundaries b1_boundaries(double n_terms);
int b1_decision(double b1, const B1Boundaries& boundaries, double* margin = nullptr);

/// R(n) = MVAR / AVAR's decision where B1 reads a PM noise (identify_noise, noise_id.hpp):
/// 2 (white PM) below the geometric mean of the two expected ratios at m, else 1.
int rn_decision(double rn, long m);
/// That boundary: the geometric mean of the expected R(n) of white and flicker PM at m
/// (for callers that compute R(n) another way and bound its rounding).
double rn_boundary(long m);

class NoiseIdentifier {
 public:
  /// Surveys x for every factor of ms that the lag-1 method serves (at least 30
  /// tau-averages); x must outlive the object. Precondition: every m >= 1.
  NoiseIdentifier(std::span<const double> x, std::span<const long> ms, Estimator e);

  /// identify_noise(x, ms[k], e, fallback_alpha).
  NoiseIdResult identify(std::size_t k, int fallback_alpha) const;

 private:
  std::span<const double> x_;
  std::vector<long> ms_;
  Estimator e_;
  std::vector<std::optional<NoiseIdResult>> lag1_;  ///< per k: the lag-1 decision, if it applies
};

}  // namespace gyronoise::analysis
