#pragma once
// MVAR of many short stretches of one record at one averaging factor (internal), for
// the DAVAR noise types' R(n) readings (docs/davar-noise-id.md, "R(n) readings"): each
// value equals mvar(stretch, 1, m).variance bit for bit, computed by the same
// operations in the same order, but four stretches at a time, interleaved.
#include <span>

namespace gyronoise::analysis::detail {

/// out[k] = mvar(stretches[k], 1.0, m).variance for every k (sizes equal; every stretch
/// has at least 3m points, so that MVAR has a term). MVAR's running sum moves one
/// dependent addition per term (estimators.cpp, modified_segment), so one stretch at a
/// time waits on that addition's latency; four independent stretches of one length
/// fill the wait. Stretches longer than one segment (4,096 terms or m, estimators.cpp)
/// and stretches whose neighbours differ in length go through mvar() itself.
void modified_variances(std::span<const std::span<const double>> stretches, long m,
                        std::span<double> out);

}  // namespace gyronoise::analysis::detail
