#pragma once
// edf() for one factor and many record lengths (internal; the DAVAR engine's point
// classes, docs/davar.md "EDF and intervals: a cache"): Greenhall's lag sums, which do
// not depend on the number of terms M, kept between calls. The result equals edf()'s
// bit for bit: the same sums, combined with M by the same operations.
#include <compare>
#include <map>

#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/analysis/estimators.hpp"

namespace gyronoise::analysis::detail {

/// [GR03] BasicSum's lag sums of one kernel: sz(0)^2, A = sum_{1 <= j < J} sz(j/S)^2 and
/// B = sum_{1 <= j < J} j sz(j/S)^2; BasicSum = sz(0)^2 + 2 (A - B / M).
struct EdfLagSums {
  double s0_squared = 0.0;
  double a = 0.0;
  double b = 0.0;
};

/// The kernel a set of lag sums belongs to: alpha, the difference order d, the lag
/// count J, the stride S and the phase filter (F, or the discrete average's m).
struct EdfLagKey {
  int alpha = 0;
  int d = 0;
  double J = 0.0;
  double S = 0.0;
  double F = 0.0;
  long discrete_m = 0;
  auto operator<=>(const EdfLagKey&) const = default;
};

class EdfLagCache {
 public:
  template <class Make>
  EdfLagSums get(const EdfLagKey& k, const Make& make) {
    const auto it = entries_.find(k);
    if (it != entries_.end()) return it->second;
    return entries_.emplace(k, make()).first->second;
  }

 private:
  std::map<EdfLagKey, EdfLagSums> entries_;
};

/// greenhall_edf (edf.hpp) with its lag sums from `cache` where it holds them (none:
/// computed and not kept).
double greenhall_edf(int alpha, FiniteDifference difference, long m, long n_phase_points, EdfModel model,
                     EdfLagCache* cache);

/// edf(e, alpha, m, n_phase_points, model) with its lag sums from `cache`.
double edf(Estimator e, int alpha, long m, long n_phase_points, EdfModel model, EdfLagCache& cache);

}  // namespace gyronoise::analysis::detail
