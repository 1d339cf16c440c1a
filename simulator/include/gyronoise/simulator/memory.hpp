#pragma once
// Memory checked before it is allocated: what a run of a scenario needs at its peak,
// what the process may still use, and the refusal (an InputError naming duration_s,
// since the record's length is what the user can change) when the first exceeds the
// second. A record that cannot fit is refused up front instead of growing until the
// kernel kills the process or std::bad_alloc ends it as an internal error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "gyronoise/core/system_memory.hpp"

#include "gyronoise/simulator/scenario.hpp"

namespace gyronoise::simulator {

/// How a caller runs the simulator, for memory_needed().
struct MemoryPlan {
  int threads = 1;                   ///< simulate()'s workers over the axes
  std::size_t concurrent_runs = 1;   ///< records simulated at once (validate: trials in flight)
  bool holds_record = true;          ///< simulate() holds every sample; RecordStream does not
  /// What the caller holds per run once the record is generated, beside it (the writer's
  /// or the analysis's copies): bytes per sample of one axis, and fixed bytes.
  std::size_t after_bytes_per_sample = 0;
  std::size_t after_bytes = 0;
};

struct MemoryNeed {
  std::size_t samples = 0;   ///< per axis
  std::uint64_t bytes = 0;   ///< at the peak, saturated at UINT64_MAX
  std::string breakdown;     ///< e.g. "1 axis x 8 B/sample + exact flicker 24 B/sample"
};

/// The peak memory of running `scenario` (validated) as `plan` says. Upper bounds of
/// each part: the records (8 bytes per sample per axis), the exact flicker's three FFT
/// buffers (~24 bytes per sample, for each axis generated at once), the streaming
/// generators and the truth (per segment), the caller's part.
MemoryNeed memory_needed(const Scenario& scenario, const MemoryPlan& plan);

/// What this process may still allocate (core/system_memory.hpp).
using system::AvailableMemory;
using system::available_memory;

/// Throws InputError (key "duration_s", the value the scenario's) when the need is
/// above `available`, naming the sample count, the bytes needed and available.
void check_memory(const Scenario& scenario, const MemoryPlan& plan, const AvailableMemory& available);
/// As above, against available_memory().
void check_memory(const Scenario& scenario, const MemoryPlan& plan);

/// Where a run holds its record: whole in memory (simulate()), or in blocks
/// (RecordStream), each written out as it is generated.
enum class RecordHolding { whole, blocks };

/// `whole` when the `whole` plan fits in `available`; else `blocks` when the `blocks`
/// plan (holds_record = false) fits; else throws check_memory's InputError for the
/// blocks plan. When exact flicker is part of what does not fit, the message names
/// that generator (it computes each axis's whole 1/f sequence at once, by FFT) and
/// the need with `flicker: streaming`, which generates it in blocks.
RecordHolding choose_record_holding(const Scenario& scenario, const MemoryPlan& whole, const MemoryPlan& blocks,
                                    const AvailableMemory& available);

}  // namespace gyronoise::simulator
