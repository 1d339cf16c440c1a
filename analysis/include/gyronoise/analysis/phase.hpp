#pragma once
// Conversion of records to the phase (integrated angle) form every estimator uses.
// Removing the mean rate first keeps the prefix sums small: a DC bias 100x the noise
// over 1e7 samples would otherwise cost ~4e-7 relative accuracy (docs/theory.md s.3).
#include <span>
#include <string>
#include <vector>

#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/core/time_series.hpp"

namespace gyronoise::analysis {

/// x[0] = 0, x[n+1] = x[n] + tau0 * (y[n] - mean(y)): M rate samples give M + 1 phase points.
/// The mean is removed because every Allan-family estimator is invariant to it.
std::vector<double> phase_from_rate(std::span<const double> rate, double tau0);

/// Angle samples as phase: x[n] = a[n] - a[0] - n * (a[N-1] - a[0]) / (N - 1)
/// (first point and mean rate removed, to which every estimator is invariant).
std::vector<double> phase_from_angle(std::span<const double> angle);

/// The one check of a record's variation, before any analysis of it (allan, fit):
/// throws InputError naming `source` when the variation is zero or lost in rounding,
/// as for a constant record (all zeros, every sample 0.001) or one of denormal values.
/// The rule: the largest first difference of a rate record (second difference of an
/// angle record: a constant rate is no noise) must exceed 1e-13 of the largest
/// magnitude, and 1e-150 absolutely (the estimators square phase differences; below
/// that the squares underflow).
void check_record_varies(const TimeSeries& record, const std::string& source);

/// As above, for samples of the given kind held by the caller (a NumPy array read in
/// place by the Python module, python/); `key` names them in the error.
void check_record_varies(std::span<const double> values, SampleKind kind, const std::string& source,
                         const std::string& key = {});

/// check_record_varies, then the phase: phase_from_rate or phase_from_angle by kind.
std::vector<double> record_phase(const TimeSeries& record, const std::string& source);

/// Throws InputError naming `source` when the record is too short for estimator e,
/// in the record's own terms: "oadev needs at least 5 rate samples (this record has 2)".
void check_record_length(Estimator e, const TimeSeries& record, const std::string& source);

}  // namespace gyronoise::analysis
