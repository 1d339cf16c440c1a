// _simulate: `gyronoise simulate` into memory (python/gyronoise/__init__.py: simulate()).
//
// The scenario is read by the io layer's one reader (io/scenario_yaml.hpp: a file, or
// YAML text; a Python dict arrives as JSON text, which is YAML), with the seed and
// duration overrides of --seed / --duration and the memory check before anything is
// allocated; simulator::simulate generates every axis (the CLI's whole-record path, so
// the samples are the bits `gyronoise simulate --format f64` writes) and the truth is
// the text io::truth_to_json writes into truth.json (without its "record" entry, which
// describes files). Each axis's samples move into a NumPy array without a copy.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/io/truth_json.hpp"
#include "gyronoise/simulator/memory.hpp"
#include "gyronoise/simulator/simulate.hpp"
#include "options.hpp"
#include "scenario_source.hpp"

namespace gyronoise::python {
namespace {

/// A vector's buffer handed to NumPy: the array's base owns the vector.
py::array_t<double> adopt(std::vector<double>&& values) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule base(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(), base);
}

py::dict simulate(const std::string& kind, const std::string& text, const py::handle& seed,
                  const std::optional<double> duration_s, const std::string& units, int threads) {
  if (threads < 1 || threads > 256)
    throw InputError("must be in [1, 256]", {.key = "threads", .value = std::to_string(threads)});
  const units::Unit* unit = nullptr;
  try {
    unit = &units::find_unit(units.empty() ? "rad/s" : units, units::Dimension::rate);
  } catch (const InputError& e) {
    throw InputError(e.rule(), {.key = "units", .value = units});
  }
  io::ScenarioOverrides overrides;
  overrides.seed = seed_of(seed);
  overrides.duration_s = duration_s;
  overrides.memory = simulator::MemoryPlan{.threads = threads};
  simulator::SimulationResult result;
  std::string truth_json;
  {
    py::gil_scoped_release free_interpreter;
    const simulator::Scenario scenario = read_scenario(kind, text, overrides);
    simulator::SimulateOptions options;
    options.threads = threads;
    options.check_memory = false;  // checked by the reader (overrides.memory), naming duration_s
    result = simulator::simulate(scenario, options);
    truth_json = io::truth_to_json(result.truth);
    for (auto& axis : result.axes) {  // the CLI's CSV conversion (io/record_writer.cpp): one factor
      const double factor = units::convert(1.0, axis.unit, *unit);
      if (factor != 1.0)
        for (double& v : axis.values) v *= factor;
    }
  }
  py::dict samples;
  double rate_hz = 0.0;
  for (auto& axis : result.axes) {
    rate_hz = axis.sample_rate_hz();
    samples[py::str(axis.name)] = adopt(std::move(axis.values));
  }
  py::dict out;
  out["samples"] = samples;
  out["truth_json"] = truth_json;
  out["rate"] = rate_hz;
  out["unit"] = std::string(unit->symbol);
  return out;
}

}  // namespace

void bind_simulate(py::module_& m) {
  m.def("_simulate", &simulate, py::arg("kind"), py::arg("text"), py::arg("seed"), py::arg("duration"),
        py::arg("units"), py::arg("threads"),
        "Internal: a scenario ('path', 'yaml' or 'dict' as JSON text) simulated; see gyronoise.simulate.");
}

}  // namespace gyronoise::python
