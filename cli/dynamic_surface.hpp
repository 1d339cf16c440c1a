#pragma once
// Trial 0's DAVAR surface and window trace for report.html (docs/dynamic-validation.md,
// "The report"). The study keeps trial 0's short-tau traces only, so its record is
// simulated again here by the study's own rule (seed trial_seed(seed, 0), the scenario with
// the study's duration, its axis in SI) and its windows chosen again as the study chose
// them (the same step; davar:adaptive with the study's adaptive options). Nothing here
// feeds results.json.
#include <optional>
#include <string>
#include <vector>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/simulator/scenario.hpp"
#include "gyronoise/simulator/truth.hpp"
#include "gyronoise/validation/dynamic_study.hpp"

namespace gyronoise::cli {

/// What the surface and window pictures draw, deviations in plots::default_deviation_unit() (deg/h).
struct FirstSurface {
  std::string method;                  ///< "davar:adaptive", else the first DAVAR method
  analysis::DavarSurface surface;      ///< octave grid (the study's tracks' grid), thinned windows
  std::vector<double> times_s;         ///< analysis time of each drawn window
  bool adaptive = false;               ///< the method is davar:adaptive (its window moves)
  std::vector<double> index;           ///< the study's fluctuation index of each drawn window
  std::string index_name;              ///< the index's name ("noise-ratio", ...)
  simulator::Truth truth;              ///< of trial 0's record
};

/// Trial 0's surface of davar:adaptive when trial 0 ran it, else of the first DAVAR method
/// that ran; nothing when no DAVAR method ran in trial 0. At most `max_windows` windows,
/// every k-th of the study's (the adaptive law runs at the study's step, then is thinned).
std::optional<FirstSurface> first_trial_surface(const simulator::Scenario& scenario,
                                                const validation::DynamicStudyResult& result,
                                                std::size_t max_windows = 800);

}  // namespace gyronoise::cli
