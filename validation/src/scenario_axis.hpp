#pragma once
// The axis a study validates, found by name in its scenario: the one rule of the static
// and the dynamic study (monte_carlo.cpp, dynamic_study.cpp).
#include <cstddef>
#include <string>

#include "gyronoise/core/error.hpp"
#include "gyronoise/simulator/scenario.hpp"

namespace gyronoise::validation::detail {

/// The index of the axis named `axis_name` (empty: the first axis). Throws InputError
/// (source `options_source`, key "axis") naming the scenario's axes when there is none.
inline std::size_t find_axis(const simulator::Scenario& scenario, const std::string& axis_name,
                             const char* options_source) {
  if (axis_name.empty()) return 0;
  std::string names;
  for (std::size_t i = 0; i < scenario.axes.size(); ++i) {
    if (scenario.axes[i].name == axis_name) return i;
    if (!names.empty()) names += ", ";
    names += scenario.axes[i].name;
  }
  throw InputError("no such axis in scenario '" + scenario.name + "'; its axes are " + names,
                   {.source = options_source, .key = "axis", .value = axis_name});
}

}  // namespace gyronoise::validation::detail
