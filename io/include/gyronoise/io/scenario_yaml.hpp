#pragma once
// Scenario files (scenarios/*.yaml; the schema is in scenarios/README.md) read into a
// simulator::Scenario in SI.
//
// Units. Every physical value is written with its unit, either as a string
// "1.72 deg/sqrt(h)" or as a map {value: 1.72, unit: deg/sqrt(h)}; the unit is looked
// up in core/units.hpp for the dimension the key needs (core/coefficients.hpp per noise
// term). Keys whose name ends in _s, _hz or _rad (start_s, sample_rate_hz, phase_rad)
// carry their unit in the name and take a plain number.
//
// Errors. Every mistake throws gyronoise::InputError whose context names the file, the
// 1-based line, the key as a YAML path (e.g. "timeline[2].noise.N") and the value:
//  * checked here, because they concern the file itself: YAML syntax, an unknown or
//    duplicated key, a missing required key, a wrong type, a missing or unknown unit or
//    one of the wrong dimension, a malformed number;
//  * checked by simulator::Scenario::validate() (the rules of a scenario whatever its
//    source: a negative coefficient, an event outside the record, overlapping bursts,
//    an unknown axis name, ...): the reader calls validate(), catches its InputError
//    and re-throws it with the file, line and YAML path of the key it names. Those
//    rules are therefore written once, in the simulator, and not repeated here.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "gyronoise/simulator/memory.hpp"
#include "gyronoise/simulator/scenario.hpp"

namespace gyronoise::io {

/// Values that replace the file's before validation (the command line's --seed and
/// --duration). A --duration that breaks duration_s's rule by itself (not > 0, not
/// finite, above the bound) is a UsageError naming --duration; an error the override
/// causes together with the file (an event beyond the shortened record, a record too
/// large for memory) is an InputError naming --duration and its value.
struct ScenarioOverrides {
  std::optional<std::uint64_t> seed;
  std::optional<double> duration_s;  ///< s, > 0
  /// When set, the run's memory need is checked against what the process may allocate
  /// (simulator::check_memory), so that a record too large is refused with the file and
  /// line of duration_s (or --duration) before anything is allocated.
  std::optional<simulator::MemoryPlan> memory;
  /// A caller's own check of the validated scenario's resources (simulate: memory in
  /// blocks, disk space), run after `memory`; an InputError it throws on a key
  /// (duration_s) gets that key's file and line, like the reader's own errors.
  std::function<void(const simulator::Scenario&)> check;
};

/// The largest scenario file read (checked before reading), bytes.
inline constexpr std::size_t kMaxScenarioFileBytes = std::size_t{16} << 20;
/// The most YAML nodes a file may expand to, aliases (*name) counted as the nodes of
/// their anchor (a "billion laughs" file of nested aliases is refused, not expanded).
/// A timeline of 100,000 events needs about 1.2 million. yaml-cpp holds ~480 bytes per
/// node (measured: 1.9 GB for 4 million), so the tree's size is also checked against
/// the memory available before it is built.
inline constexpr std::size_t kMaxScenarioNodes = std::size_t{2} << 20;
/// The deepest nesting of YAML collections accepted (the schema needs 5).
inline constexpr int kMaxScenarioDepth = 32;

/// The rule of a seed, the YAML key `seed` and the options --seed alike.
inline constexpr std::string_view kSeedRule = "expected a non-negative decimal integer below 2^64";
/// A seed as text: decimal digits only, at most 2^64 - 1; nullopt otherwise (a sign,
/// spaces, a fraction, an exponent, hex, or a value that does not fit).
std::optional<std::uint64_t> parse_seed(std::string_view text);

/// Reads, converts to SI and validates a scenario file. When the file has no `name`
/// key, the scenario is named after the file's stem. Throws InputError (see above);
/// before parsing: a directory, a file above kMaxScenarioFileBytes, compressed, binary
/// or UTF-16 content, invalid UTF-8; then a file that nests or expands beyond the
/// limits above or holds more than one YAML document. A `name` must be a single
/// file-name component (simulator::validate_scenario_name), and so must the stem
/// when there is no `name`. Values quoted in messages are cut to about 80 characters.
simulator::Scenario read_scenario_file(const std::filesystem::path& path,
                                       const ScenarioOverrides& overrides = {});

/// As read_scenario_file, from YAML text. `source` names the text in error messages
/// and is the default scenario name (its stem) when the text has no `name` key.
simulator::Scenario parse_scenario_yaml(std::string_view yaml_text, const std::string& source,
                                        const ScenarioOverrides& overrides = {});

}  // namespace gyronoise::io
