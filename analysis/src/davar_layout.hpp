#pragma once
// The tau grid of every DAVAR window and the surface's layout, shared by the fast engine
// and the reference (internal; docs/davar.md, "The tau grid of a window").
#include <cstddef>
#include <span>
#include <vector>

#include "gyronoise/analysis/davar.hpp"

namespace gyronoise::analysis::detail {

struct DavarLayout {
  /// Ascending factors of the longest window; window k uses the prefix
  /// ms[0 .. first_point[k + 1] - first_point[k]).
  std::vector<long> ms;
  std::vector<std::size_t> first_point;  ///< windows + 1 offsets into the points
};

/// The largest factor a window of L sample intervals computes: floor(L / 3), the seed
/// paper's Eq. 14 (also the largest ohdev defines on L + 1 points).
inline long window_max_factor(long length) { return length / 3; }

/// Checks the arguments shared by davar() and davar_reference() (options, tau0, the
/// windows lying in the phase) and lays out the surface. Generated grids stop at
/// window_max_factor(L) per window; a listed tau beyond the shortest window's
/// window_max_factor is an InputError (key "taus"). The surface's memory (and
/// `extra_per_point` bytes more per point) is checked against what is available
/// (InputError, key "step").
DavarLayout davar_layout(std::span<const double> phase, double tau0,
                         std::span<const DavarWindow> windows, const DavarOptions& options,
                         double extra_per_point = 0.0);

/// An empty surface with the layout's windows and offsets, ready for its points.
DavarSurface empty_surface(double tau0, const units::Unit& rate_unit,
                           std::span<const DavarWindow> windows, const DavarOptions& options,
                           const DavarLayout& layout);

}  // namespace gyronoise::analysis::detail
