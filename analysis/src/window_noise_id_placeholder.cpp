// TEMPORARY placeholder (replaced by the winid part's window_noise_id.cpp at the merge):
// both functions of window_noise_id.hpp as the plain per-window loop of the header's
// reference semantics, so that the DAVAR engine can be built and tested meanwhile.
#include <algorithm>

#include "gyronoise/analysis/noise_id.hpp"
#include "noise_identifier.hpp"
#include "window_noise_id.hpp"

namespace gyronoise::analysis::detail {
namespace {

std::vector<int> alphas_of_window(std::span<const double> x, std::span<const long> ms, Estimator e,
                                  const NoiseIdPolicy& policy) {
  switch (policy.mode) {
    case NoiseIdPolicy::Mode::automatic: return identify_alphas_carried(x, ms, e);
    case NoiseIdPolicy::Mode::stable32: {
      const NoiseIdentifier identifier(x, ms, e);
      std::vector<int> out;
      int previous = 0;
      for (std::size_t k = 0; k < ms.size(); ++k)
        out.push_back(previous = identifier.identify(k, previous).alpha);
      return out;
    }
    case NoiseIdPolicy::Mode::fixed:
    case NoiseIdPolicy::Mode::per_tau: break;
  }
  return std::vector<int>(ms.size(), policy.alpha);
}

}  // namespace

std::vector<int> window_alphas_reference(std::span<const double> phase,
                                         std::span<const DavarWindow> windows,
                                         std::span<const long> ms,
                                         std::span<const std::size_t> first_point, Estimator e,
                                         const NoiseIdPolicy& policy) {
  std::vector<int> out(first_point.empty() ? 0 : first_point.back());
  for (std::size_t k = 0; k < windows.size(); ++k) {
    const std::size_t count = first_point[k + 1] - first_point[k];
    const auto x = phase.subspan(static_cast<std::size_t>(windows[k].start),
                                 static_cast<std::size_t>(windows[k].length) + 1);
    const std::vector<int> a = alphas_of_window(x, ms.first(count), e, policy);
    std::copy(a.begin(), a.end(), out.begin() + static_cast<long>(first_point[k]));
  }
  return out;
}

std::vector<int> window_alphas(std::span<const double> phase, std::span<const DavarWindow> windows,
                               std::span<const long> ms, std::span<const std::size_t> first_point,
                               Estimator e, const NoiseIdPolicy& policy, int /*threads*/) {
  return window_alphas_reference(phase, windows, ms, first_point, e, policy);
}

}  // namespace gyronoise::analysis::detail
