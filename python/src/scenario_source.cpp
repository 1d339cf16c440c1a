#include "scenario_source.hpp"

#include "gyronoise/core/error.hpp"

namespace gyronoise::python {

simulator::Scenario read_scenario(const std::string& kind, const std::string& text,
                                  const io::ScenarioOverrides& overrides) {
  if (kind == "path") return io::read_scenario_file(text, overrides);
  return io::parse_scenario_yaml(text, kind == "dict" ? "scenario_dict" : "scenario_text", overrides);
}

std::optional<std::uint64_t> seed_of(const py::handle& seed) {
  if (seed.is_none()) return std::nullopt;
  const auto refuse = [&] {
    return InputError(std::string(io::kSeedRule), {.key = "seed", .value = std::string(py::repr(seed))});
  };
  if (!py::isinstance<py::int_>(seed) || py::isinstance<py::bool_>(seed)) throw refuse();
  if (py::reinterpret_borrow<py::int_>(seed) < py::int_(0)) throw refuse();
  try {
    return seed.cast<std::uint64_t>();
  } catch (const py::cast_error&) {
    throw refuse();
  }
}

}  // namespace gyronoise::python
