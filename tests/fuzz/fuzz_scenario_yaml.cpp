// Fuzz target: the scenario reader (io::parse_scenario_yaml: YAML, units, then
// simulator::Scenario::validate) with the command line's overrides chosen by the
// first input byte (--seed, --duration, ordinary and extreme); the rest is the YAML.
// An accepted scenario is then asked its sample count, the first thing `simulate`
// and `validate` do with it.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz_support.hpp"
#include "gyronoise/io/scenario_yaml.hpp"

namespace {

using gyronoise::io::ScenarioOverrides;

constexpr std::optional<double> kDurations[] = {std::nullopt, 10.0, 1e-9, 1e300};

ScenarioOverrides overrides_from(std::uint8_t bits) {
  ScenarioOverrides o;
  if (bits & 1u) o.seed = (bits & 2u) ? UINT64_MAX : 7;
  o.duration_s = kDurations[(bits >> 2) & 3u];
  return o;
}

void check_scenario(const gyronoise::simulator::Scenario& s) {
  using gyronoise::fuzz::require;
  require(std::isfinite(s.sample_rate_hz) && s.sample_rate_hz > 0.0, "sample_rate_hz finite, > 0");
  require(std::isfinite(s.duration_s) && s.duration_s > 0.0, "duration_s finite, > 0");
  (void)s.sample_count();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gyronoise::fuzz::Input input;
  if (!gyronoise::fuzz::split_input(data, size, input)) return 0;
  const ScenarioOverrides overrides = overrides_from(input.options);
  gyronoise::fuzz::read_or_refuse([&] {
    check_scenario(gyronoise::io::parse_scenario_yaml(input.content, "scenario.yaml", overrides));
  });
  return 0;
}
