// The noise type behind each DAVAR point (window_noise_id.hpp): the reference (each
// window's phase handed to the existing identifiers) and the fast path (running sums
// over the phase; docs/davar-noise-id.md, "Noise types per window").
#include "window_noise_id.hpp"

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "gyronoise/analysis/noise_id.hpp"
#include "gyronoise/core/error.hpp"
#include "noise_identifier.hpp"

namespace gyronoise::analysis::detail {
namespace {

std::span<const double> window_phase(std::span<const double> phase, const DavarWindow& w) {
  GYRONOISE_EXPECTS(w.start >= 0 && w.length >= 1);
  GYRONOISE_EXPECTS(static_cast<std::size_t>(w.start + w.length) < phase.size());
  return phase.subspan(static_cast<std::size_t>(w.start), static_cast<std::size_t>(w.length) + 1);
}

/// Stable32's Alpha column on one window: as allan()'s stable32 policy (allan.cpp), each
/// tau identified alone with the previous point's alpha as fallback, white FM before.
std::vector<int> stable32_alphas(std::span<const double> x, std::span<const long> ms, Estimator e) {
  const NoiseIdentifier identifier(x, ms, e);
  std::vector<int> out;
  int previous_alpha = 0;
  for (std::size_t k = 0; k < ms.size(); ++k)
    out.push_back(previous_alpha = identifier.identify(k, previous_alpha).alpha);
  return out;
}

void check_layout(std::span<const DavarWindow> windows, std::span<const long> ms,
                  std::span<const std::size_t> first_point) {
  GYRONOISE_EXPECTS(first_point.size() == windows.size() + 1);
  GYRONOISE_EXPECTS(first_point.front() == 0);
  for (std::size_t k = 0; k < windows.size(); ++k) {
    GYRONOISE_EXPECTS(first_point[k] <= first_point[k + 1]);
    GYRONOISE_EXPECTS(first_point[k + 1] - first_point[k] <= ms.size());
  }
  GYRONOISE_EXPECTS(std::is_sorted(ms.begin(), ms.end()));
  GYRONOISE_EXPECTS(ms.empty() || ms.front() >= 1);
}

}  // namespace

std::vector<int> window_alphas_reference(std::span<const double> phase,
                                         std::span<const DavarWindow> windows,
                                         std::span<const long> ms,
                                         std::span<const std::size_t> first_point, Estimator e,
                                         const NoiseIdPolicy& policy) {
  GYRONOISE_EXPECTS(policy.mode != NoiseIdPolicy::Mode::per_tau);
  check_layout(windows, ms, first_point);
  std::vector<int> out(first_point.back(), policy.alpha);
  if (policy.mode == NoiseIdPolicy::Mode::fixed) return out;
  for (std::size_t k = 0; k < windows.size(); ++k) {
    const std::span<const double> x = window_phase(phase, windows[k]);
    const std::span<const long> own = ms.first(first_point[k + 1] - first_point[k]);
    if (own.empty()) continue;
    const std::vector<int> alphas = policy.mode == NoiseIdPolicy::Mode::automatic
                                        ? identify_alphas_carried(x, own, e)
                                        : stable32_alphas(x, own, e);
    std::copy(alphas.begin(), alphas.end(), out.begin() + static_cast<long>(first_point[k]));
  }
  return out;
}

std::vector<int> window_alphas(std::span<const double> phase, std::span<const DavarWindow> windows,
                               std::span<const long> ms, std::span<const std::size_t> first_point,
                               Estimator e, const NoiseIdPolicy& policy, int threads) {
  (void)threads;  // the fast path follows in the next commit
  return window_alphas_reference(phase, windows, ms, first_point, e, policy);
}

}  // namespace gyronoise::analysis::detail
