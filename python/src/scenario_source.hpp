#pragma once
// A scenario handed over by Python: a file path, YAML text, or a dict sent as JSON text
// (JSON is YAML), all read by the io layer's one scenario reader (io/scenario_yaml.hpp).
#include <cstdint>
#include <optional>
#include <string>

#include <pybind11/pybind11.h>

#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/simulator/scenario.hpp"

namespace gyronoise::python {

namespace py = pybind11;

/// kind "path" (text is a file name), "yaml" or "dict" (text is YAML / JSON). Errors
/// name the file, or "scenario_text" / "scenario_dict", with the line and YAML path.
simulator::Scenario read_scenario(const std::string& kind, const std::string& text,
                                  const io::ScenarioOverrides& overrides);

/// A seed argument: None, or an int in [0, 2^64) (io::kSeedRule), else InputError (key "seed").
std::optional<std::uint64_t> seed_of(const py::handle& seed);

}  // namespace gyronoise::python
