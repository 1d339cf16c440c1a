#pragma once
// The scenario runner: data and truth produced side by side.
#include <cstdint>
#include <optional>
#include <vector>

#include "gyronoise/core/time_series.hpp"
#include "gyronoise/simulator/scenario.hpp"
#include "gyronoise/simulator/truth.hpp"

namespace gyronoise::simulator {

struct SimulateOptions {
  std::optional<std::uint64_t> seed;      ///< overrides the scenario's seed
  std::optional<double> duration_s;       ///< overrides the scenario's duration
  int threads = 1;                        ///< output is bit-identical for any value >= 1
  /// Refuse (InputError naming duration_s) a run whose memory need (memory.hpp) is above
  /// what the process may allocate, before allocating. A caller that checked once for
  /// many runs (validation) turns it off, so that the runs do not depend on each other.
  bool check_memory = true;
};

struct SimulationResult {
  std::vector<TimeSeries> axes;  ///< one per axis, rate in rad/s, name = axis name
  Truth truth;
};

/// Generates every axis of the scenario. Deterministic: the same scenario and seed
/// give bit-identical samples; each term of each axis draws from its own stream
/// derived from the seed, so adding a term leaves the others' samples unchanged.
SimulationResult simulate(const Scenario& scenario, const SimulateOptions& options = {});

/// The truth alone (segments, bursts, exact expected ADEV), without generating data.
Truth make_truth(const Scenario& scenario, const SimulateOptions& options = {});

}  // namespace gyronoise::simulator
