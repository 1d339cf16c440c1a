// Hostile scenario files: every way a scenario (or the --seed / --duration overrides)
// can try to escape the output directory, exhaust memory or time, overflow a number,
// or hide behind an encoding, one row each. Every row must be refused with an error
// that names the file, the line and the key where there is one, quotes at most a
// readable part of the value, and states the rule.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>

#include "gyronoise/core/error.hpp"
#include "gyronoise/io/scenario_yaml.hpp"

namespace {

namespace fs = std::filesystem;
using gyronoise::InputError;
using gyronoise::UsageError;
using gyronoise::io::parse_scenario_yaml;
using gyronoise::io::read_scenario_file;
using gyronoise::io::ScenarioOverrides;

/// A valid scenario; line 1 is `name`, line 6 the axis's N. `extra` is appended.
std::string scenario(const std::string& name_line = "name: hostile", const std::string& extra = "") {
  return name_line +
         "\n"
         "sample_rate_hz: 100\n"  // line 2
         "duration_s: 100\n"      // line 3
         "seed: 1\n"              // line 4
         "axes:\n"                // line 5
         "  - name: x\n"          // line 6
         "    noise:\n"           // line 7
         "      N: 0.1 deg/sqrt(h)\n" +  // line 8
         extra;
}

/// As scenario(), with `noise_line` in place of the axis's N line (line 8).
std::string with_noise(const std::string& noise_line) {
  std::string s = scenario();
  const std::string n = "      N: 0.1 deg/sqrt(h)\n";
  return s.replace(s.find(n), n.size(), "      " + noise_line + "\n");
}

/// `text` with the top-level key's value replaced.
std::string set(std::string text, const std::string& key, const std::string& value) {
  const auto at = text.find("\n" + key + ":") + 1;
  const auto end = text.find('\n', at);
  return text.replace(at, end - at, key + ": " + value);
}
std::string with_top(const std::string& key, const std::string& value) { return set(scenario(), key, value); }

std::string timeline(const std::string& events) { return scenario("name: hostile", "timeline:\n" + events); }

std::string repeated(const std::string& item, std::size_t n) {
  std::string out;
  out.reserve(item.size() * n);
  for (std::size_t i = 0; i < n; ++i) out += item;
  return out;
}

std::string many_axes(std::size_t n) {
  std::string axes = "axes:\n";
  for (std::size_t i = 0; i < n; ++i) axes += "  - name: a" + std::to_string(i) + "\n";
  return "name: many\nsample_rate_hz: 1\nduration_s: 10\nseed: 1\n" + axes;
}

std::string many_steps(std::size_t n) {
  std::string events;
  for (std::size_t i = 0; i < n; ++i)
    events += "  - {type: step, time_s: " + std::to_string(i % 90) + ", noise: {N: {factor: 1}}}\n";
  return timeline(events);
}

/// Nested aliases: each level repeats the one below ten times, 10^9 names at level 9.
std::string billion_laughs() {
  std::string s = "name: laughs\nsample_rate_hz: 100\nduration_s: 100\nseed: 1\n";
  s += "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    s += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) s += std::string(k ? ", " : "") + "*l" + std::to_string(i - 1);
    s += "]\n";
  }
  return s + "axes:\n  - name: x\ntimeline:\n  - {type: burst, start_s: 1, duration_s: 1, frequency_hz: 1, "
             "amplitude: 1 deg/s, axes: *l9}\n";
}

struct HostileCase {
  const char* name;
  std::function<std::string()> text;
  std::string key;   ///< the key named ("" = none expected)
  long line;         ///< the line named (0 = none expected, -1 = any)
  std::string rule;  ///< a part of the rule
};

std::ostream& operator<<(std::ostream& out, const HostileCase& c) { return out << c.name; }

class HostileScenario : public ::testing::TestWithParam<HostileCase> {};

TEST_P(HostileScenario, RefusedNamingWhereAndWhy) {
  const HostileCase& c = GetParam();
  const std::string text = c.text();
  try {  // a row that hangs (aliases, 10^5 events) fails by ctest's TIMEOUT (tests/CMakeLists.txt)
    parse_scenario_yaml(text, "hostile.yaml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.context().source, "hostile.yaml") << what;
    if (!c.key.empty()) {
      EXPECT_EQ(e.context().key, c.key) << what;
    }
    if (c.line >= 0) {
      EXPECT_EQ(e.context().line, c.line) << what;
    }
    EXPECT_NE(what.find(c.rule), std::string::npos) << what;
    EXPECT_LT(what.size(), 700u) << "a message quotes a readable part only: " << what.substr(0, 300);
  }
}

const std::string kHugeScalar(1'700'000, '7');

INSTANTIATE_TEST_SUITE_P(
    Cases, HostileScenario,
    ::testing::Values(
        // Item 2: the name names a directory under out/: one file-name component.
        HostileCase{"NameTraversal", [] { return scenario("name: \"../../escaped\""); }, "name", 1,
                    "single file-name component"},
        HostileCase{"NameAbsolute", [] { return scenario("name: /tmp/escaped"); }, "name", 1, "'/'"},
        HostileCase{"NameDot", [] { return scenario("name: ."); }, "name", 1, "'.' or '..'"},
        HostileCase{"NameDotDot", [] { return scenario("name: .."); }, "name", 1, "'.' or '..'"},
        HostileCase{"NameEmpty", [] { return scenario("name: \"\""); }, "name", 1, "must not be empty"},
        HostileCase{"NameBackslash", [] { return scenario("name: 'a\\b'"); }, "name", 1, "'\\'"},
        HostileCase{"NameNul", [] { return scenario("name: \"a\\0b\""); }, "name", 1, "printable"},
        HostileCase{"NameNewline", [] { return scenario("name: \"a\\nb\""); }, "name", 1, "printable"},
        HostileCase{"NameTooLong", [] { return scenario("name: " + std::string(300, 'n')); }, "name", 1,
                    "longer than 128 bytes"},
        HostileCase{"NameNotAScalar", [] { return scenario("name: [a, b]"); }, "name", 1, "expected a name"},
        // Item 4: values that cannot be represented, refused with the bound and its unit.
        HostileCase{"B1e300", [] { return with_noise("B: 1e300 deg/h"); }, "axes[0].noise.B", 8,
                    "at most 1e6 rad/s (2.1e11 deg/h)"},
        HostileCase{"N1e300", [] { return with_noise("N: 1e300 deg/sqrt(h)"); }, "axes[0].noise.N", 8,
                    "at most 1e6 rad/sqrt(s)"},
        HostileCase{"K1e300", [] { return with_noise("K: {value: 1e300, unit: deg/h/sqrt(h)}"); }, "axes[0].noise.K",
                    8, "at most 1e6"},
        HostileCase{"R1e300", [] { return with_noise("R: 1e300 deg/h^2"); }, "axes[0].noise.R", 8, "at most 1e6"},
        HostileCase{"Q1e300", [] { return with_noise("Q: 1e300 arcsec"); }, "axes[0].noise.Q", 8, "at most 1e6 rad"},
        HostileCase{"NearDoubleMax", [] { return with_noise("B: 1e307 deg/s"); }, "axes[0].noise.B",
                    8, "at most 1e6"},
        HostileCase{"Bias", [] { return scenario("name: hostile", "    bias: -1e300 deg/s\n"); }, "axes[0].bias", 9,
                    "in magnitude"},
        HostileCase{"GaussMarkovSigma",
                    [] { return scenario("name: hostile", "    gauss_markov: {sigma: 1e300 deg/h, correlation_time_s: 1}\n"); },
                    "axes[0].gauss_markov.sigma", 9, "at most 1e6 rad/s"},
        HostileCase{"CorrelationTime",
                    [] { return scenario("name: hostile", "    gauss_markov: {sigma: 1 deg/h, correlation_time_s: 1e300}\n"); },
                    "axes[0].gauss_markov.correlation_time_s", 9, "at most 1e12 s"},
        HostileCase{"QuantizerTiny", [] { return scenario("name: hostile", "    quantizer_step: 1e-300 rad\n"); },
                    "axes[0].quantizer_step", 9, "at least 1e-15 rad"},
        HostileCase{"VibrationFrequency",
                    [] { return scenario("name: hostile", "    vibration: [{frequency_hz: 1e300, amplitude: 1 deg/s}]\n"); },
                    "axes[0].vibration[0].frequency_hz", 9, "at most 1e12 Hz"},
        HostileCase{"VibrationAmplitude",
                    [] { return scenario("name: hostile", "    vibration: [{frequency_hz: 1, amplitude: 1e300 deg/s}]\n"); },
                    "axes[0].vibration[0].amplitude", 9, "at most 1e6 rad/s"},
        HostileCase{"VibrationPhase",
                    [] {
                      return scenario("name: hostile",
                                      "    vibration: [{frequency_hz: 1, amplitude: 1 deg/s, phase_rad: 1e300}]\n");
                    },
                    "axes[0].vibration[0].phase_rad", 9, "in magnitude"},
        HostileCase{"SampleRate", [] { return with_top("sample_rate_hz", "1e12"); }, "sample_rate_hz", 2,
                    "at most 1e9 Hz"},
        HostileCase{"Duration", [] { return with_top("duration_s", "1e300"); }, "duration_s", 3, "at most 1e10 s"},
        HostileCase{"SampleCount",
                    [] { return set(with_top("duration_s", "1e9"), "sample_rate_hz", "1e4"); },
                    "duration_s", 3, "more than the 1e12 the simulator allows"},
        HostileCase{"BurstAmplitude",
                    [] { return timeline("  - {type: burst, start_s: 1, duration_s: 1, frequency_hz: 5, amplitude: 1e300 deg/s}\n"); },
                    "timeline[0].amplitude", 10, "at most 1e6 rad/s"},
        HostileCase{"StepFactor",
                    [] { return timeline("  - {type: step, time_s: 1, noise: {N: {factor: 1e300}}}\n"); },
                    "timeline[0].noise.N", 10, "at most 1e6 (dimensionless)"},
        HostileCase{"StepAbsolute", [] { return timeline("  - {type: step, time_s: 1, noise: {B: 1e300 deg/h}}\n"); },
                    "timeline[0].noise.B", 10, "at most 1e6 rad/s"},
        HostileCase{"FactorsCompose",
                    [] {
                      return timeline("  - {type: step, time_s: 1, noise: {N: {factor: 1e6}}}\n"
                                      "  - {type: step, time_s: 2, noise: {N: {factor: 1e6}}}\n");
                    },
                    "timeline[1].noise.N", 11, "after this step the level"},
        // Non-finite values in every spelling.
        HostileCase{"DotNan", [] { return with_top("sample_rate_hz", ".nan"); }, "sample_rate_hz", 2, "not a finite number"},
        HostileCase{"DotInf", [] { return with_top("duration_s", ".inf"); }, "duration_s", 3, "not a finite number"},
        HostileCase{"MinusInf", [] { return with_noise("N: -.inf deg/sqrt(h)"); }, "axes[0].noise.N", 8,
                    "expected a number followed by its unit"},
        HostileCase{"NanWithUnit", [] { return with_noise("N: nan deg/sqrt(h)"); }, "axes[0].noise.N", 8,
                    "expected a number followed by its unit"},
        HostileCase{"OutOfDoubleRange", [] { return with_top("duration_s", "1e400"); }, "duration_s", 3,
                    "not a finite number"},
        HostileCase{"Negative", [] { return with_noise("N: -0.1 deg/sqrt(h)"); }, "axes[0].noise.N", 8, "must be >= 0"},
        HostileCase{"Hex", [] { return with_top("duration_s", "0x10"); }, "duration_s", 3, "unexpected text"},
        // Units missing or unknown.
        HostileCase{"UnitMissing", [] { return with_noise("N: 0.1"); }, "axes[0].noise.N", 8, "missing unit"},
        HostileCase{"UnitUnknown", [] { return with_noise("N: 0.1 furlongs"); }, "axes[0].noise.N", 8, "furlongs"},
        HostileCase{"UnitWrongKind", [] { return with_noise("B: 0.1 deg/sqrt(h)"); }, "axes[0].noise.B", 8, ""},
        // Item 6: seeds, the same rule as --seed.
        HostileCase{"SeedNegative", [] { return with_top("seed", "-1"); }, "seed", 4, "non-negative decimal integer below 2^64"},
        HostileCase{"Seed2To64", [] { return with_top("seed", "18446744073709551616"); }, "seed", 4, "below 2^64"},
        HostileCase{"SeedPlus", [] { return with_top("seed", "+5"); }, "seed", 4, "below 2^64"},
        HostileCase{"SeedHex", [] { return with_top("seed", "0x10"); }, "seed", 4, "below 2^64"},
        HostileCase{"SeedExponent", [] { return with_top("seed", "1e3"); }, "seed", 4, "below 2^64"},
        // Structure: duplicate keys, wrong types, several documents.
        HostileCase{"DuplicateTopKey", [] { return scenario() + "seed: 2\n"; }, "seed", 9, "duplicate key"},
        HostileCase{"DuplicateNoiseKey", [] { return with_noise("N: 1 deg/sqrt(h)\n      N: 2 deg/sqrt(h)"); },
                    "axes[0].noise.N", 9, "duplicate key"},
        HostileCase{"RootIsAList", [] { return std::string("- a\n- b\n"); }, "", 1, "expected a mapping"},
        HostileCase{"KeyIsAList", [] { return scenario() + "? [a, b]\n: 1\n"; }, "", -1, "a key must be a plain name"},
        HostileCase{"DescriptionIsAMap", [] { return scenario() + "description: {a: 1}\n"; }, "description", 9,
                    "expected a description"},
        HostileCase{"TwoDocuments", [] { return scenario() + "---\n" + scenario(); }, "", 9, "more than one YAML document"},
        HostileCase{"TabIndentation", [] { return scenario() + "timeline:\n\t- {type: step}\n"; }, "", -1, "YAML syntax error"},
        HostileCase{"EmptyFile", [] { return std::string(); }, "", 1, "empty"},
        HostileCase{"OnlyComments", [] { return std::string("# nothing\n# here\n"); }, "", 1, "empty"},
        // Resource bombs: aliases, nesting, huge arrays, a huge value.
        HostileCase{"BillionLaughs", billion_laughs, "", -1, "billion laughs"},
        HostileCase{"TooManyNodes",  // 4 bytes a node: 2.2 million nodes in 9 MB, ~1 GB as a yaml-cpp tree
                    [] { return scenario() + "description: [" + repeated("1, ", 2'200'000) + "1]\n"; }, "", -1,
                    "more than 2097152 YAML nodes"},
        HostileCase{"DeepNesting", [] { return scenario() + "description: " + std::string(100'000, '[') + "\n"; }, "",
                    -1, "deeper than 32 levels"},
        HostileCase{"DeepNestingOfMaps",
                    [] { return scenario() + "description: " + repeated("{a: ", 50) + "1" + repeated("}", 50) + "\n"; },
                    "", 9, "deeper than 32 levels"},
        HostileCase{"TooManyAxes", [] { return many_axes(2000); }, "axes", 5, "at most 1024 axes"},
        HostileCase{"TooManyVibrations",
                    [] {
                      return scenario("name: hostile",
                                      "    vibration:\n" + repeated("      - {frequency_hz: 1, amplitude: 1 deg/s}\n", 1001));
                    },
                    "axes[0].vibration", 9, "at most 1000"},
        HostileCase{"TooManyEvents", [] { return many_steps(100'001); }, "timeline", 9, "at most 100000 events"},
        HostileCase{"OneLineHugeValue", [] { return kHugeScalar; }, "", 1, "(1700000 bytes)"},
        HostileCase{"LongUnknownKey", [] { return scenario() + std::string(1000, 'k') + ": 1\n"; }, "", 9, "unknown key"},
        HostileCase{"KeyBeyondYamlsLimit", [] { return scenario() + kHugeScalar + ": 1\n"; }, "", 9, "YAML syntax error"},
        HostileCase{"HugeValueWithUnit", [] { return with_noise("N: 1 " + kHugeScalar); }, "axes[0].noise.N", 8,
                    "bytes)"},
        // Events: outside the record, overlapping, zero length, unknown or repeated axes.
        HostileCase{"BurstAfterTheEnd",
                    [] { return timeline("  - {type: burst, start_s: 100, duration_s: 1, frequency_hz: 5, amplitude: 1 deg/s}\n"); },
                    "timeline[0].start_s", 10, "at or after the end of the record"},
        HostileCase{"BurstPastTheEnd",
                    [] { return timeline("  - {type: burst, start_s: 99, duration_s: 2, frequency_hz: 5, amplitude: 1 deg/s}\n"); },
                    "timeline[0].duration_s", 10, "after the end of the record"},
        HostileCase{"BurstNegativeStart",
                    [] { return timeline("  - {type: burst, start_s: -1, duration_s: 2, frequency_hz: 5, amplitude: 1 deg/s}\n"); },
                    "timeline[0].start_s", 10, "must be >= 0"},
        HostileCase{"BurstsOverlap",
                    [] {
                      return timeline("  - {type: burst, start_s: 10, duration_s: 5, frequency_hz: 5, amplitude: 1 deg/s}\n"
                                      "  - {type: burst, start_s: 12, duration_s: 5, frequency_hz: 5, amplitude: 1 deg/s}\n");
                    },
                    "timeline[1].start_s", 11, "overlaps"},
        HostileCase{"BurstZeroLength",
                    [] { return timeline("  - {type: burst, start_s: 10, duration_s: 0, frequency_hz: 5, amplitude: 1 deg/s}\n"); },
                    "timeline[0].duration_s", 10, "must be > 0"},
        HostileCase{"RampsLongerThanTheBurst",
                    [] {
                      return timeline("  - {type: burst, start_s: 10, duration_s: 2, ramp_s: 1.5, frequency_hz: 5, amplitude: 1 deg/s}\n");
                    },
                    "timeline[0].ramp_s", 10, "2 ramp_s <= duration_s"},
        HostileCase{"StepRampsOverlap",
                    [] {
                      return timeline("  - {type: step, time_s: 10, ramp_s: 5, noise: {N: {factor: 2}}}\n"
                                      "  - {type: step, time_s: 12, noise: {N: {factor: 2}}}\n");
                    },
                    "timeline[1].time_s", 11, "overlaps"},
        HostileCase{"EventAxisUnknown",
                    [] { return timeline("  - {type: step, time_s: 10, axes: [y], noise: {N: {factor: 2}}}\n"); },
                    "timeline[0].axes[0]", 10, "unknown axis name"},
        HostileCase{"EventAxisTwice",
                    [] { return timeline("  - {type: step, time_s: 10, axes: [x, x], noise: {N: {factor: 2}}}\n"); },
                    "timeline[0].axes[1]", 10, "listed twice"}),
    [](const ::testing::TestParamInfo<HostileCase>& p) { return std::string(p.param.name); });

/// The bytes of each hostile file and what its message must say.
struct EncodingCase {
  const char* name;
  std::string bytes;
  std::string rule;
};

std::ostream& operator<<(std::ostream& out, const EncodingCase& c) { return out << c.name; }

class HostileEncoding : public ::testing::TestWithParam<EncodingCase> {};

TEST_P(HostileEncoding, NamedWithWhatToDo) {
  try {
    parse_scenario_yaml(GetParam().bytes, "enc.yaml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().rule), std::string::npos) << e.what();
    EXPECT_LT(std::string(e.what()).size(), 400u);
  }
}

std::string utf16(const std::string& ascii) {
  std::string out = "\xff\xfe";
  for (char c : ascii) out += std::string{c, '\0'};
  return out;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, HostileEncoding,
    ::testing::Values(EncodingCase{"Gzip", std::string("\x1f\x8b\x08\x00\x00\x00\x00\x00", 8), "gzip-compressed"},
                      EncodingCase{"Zip", "PK\x03\x04rest", "archive"},
                      EncodingCase{"Utf16WithBom", utf16(scenario()), "UTF-16"},
                      EncodingCase{"Utf16WithoutBom", utf16(scenario()).substr(2), "NUL byte at offset 1"},
                      EncodingCase{"BinaryNul", scenario() + std::string("\0\x01\x02", 3), "NUL byte"},
                      EncodingCase{"Latin1", with_noise("N: 0.1 deg/sqrt(h) # caf\xe9"), "not UTF-8 text: invalid byte 0xe9"},
                      EncodingCase{"OverlongUtf8", scenario() + "# \xc0\xaf\n", "invalid byte 0xc0"},
                      EncodingCase{"Surrogate", scenario() + "# \xed\xa0\x80\n", "invalid byte 0xed"}),
    [](const ::testing::TestParamInfo<EncodingCase>& p) { return std::string(p.param.name); });

TEST(HostileScenarioValid, UnicodeNamesAndAliasesWithinReasonAreFine) {
  const auto s = parse_scenario_yaml(scenario("name: gyro_\xc3\xa9t\xc3\xa9"), "ok.yaml");  // "gyro_été"
  EXPECT_EQ(s.name, "gyro_\xc3\xa9t\xc3\xa9");
  const auto a = parse_scenario_yaml(
      timeline("  - &b {type: burst, start_s: 10, duration_s: 5, frequency_hz: 5, amplitude: 1 deg/s, axes: [x]}\n"
               "  - {type: step, time_s: 50, noise: &n {N: {factor: 2}}}\n"
               "  - {type: step, time_s: 60, noise: *n}\n"),
      "ok.yaml");
  EXPECT_EQ(a.steps.size(), 2u);
  // Frequencies at and above Nyquist alias, as a sampled gyro does: accepted.
  EXPECT_NO_THROW(parse_scenario_yaml(
      scenario("name: hostile", "    vibration: [{frequency_hz: 50, amplitude: 1 deg/s}, {frequency_hz: 100, "
                                "amplitude: 1 deg/s}, {frequency_hz: 1e9, amplitude: 1 deg/s}]\n"),
      "ok.yaml"));
}

TEST(HostileScenarioName, AStemThatIsNoNameIsRefusedNamingTheFile) {
  const std::string no_name = scenario("description: no name key");
  for (const char* source : {"dir/...yaml", "dir/..yaml"}) {
    try {
      parse_scenario_yaml(no_name, source);
      ADD_FAILURE() << "accepted " << source;
    } catch (const InputError& e) {
      EXPECT_EQ(e.context().source, source);
      EXPECT_EQ(e.context().key, "name");
      EXPECT_NE(e.rule().find("add a 'name' key"), std::string::npos) << e.what();
    }
  }
}

// Item 5: an override is named as the option, with its own value.
TEST(HostileOverrides, DurationBreakingItsOwnRuleIsAUsageErrorNamingTheOption) {
  for (double bad : {-1.0, 0.0, std::nan(""), 1e300}) {
    ScenarioOverrides o;
    o.duration_s = bad;
    try {
      parse_scenario_yaml(scenario(), "d.yaml", o);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const UsageError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("--duration"), std::string::npos) << what;
      EXPECT_EQ(what.find("'100'"), std::string::npos) << "quotes the file's value: " << what;
    }
  }
}

TEST(HostileOverrides, ARecordTooLargeForMemoryNamesTheLineOrTheOption) {
  ScenarioOverrides o;
  o.memory = gyronoise::simulator::MemoryPlan{};
  // 10^6 Hz for 10^6 s: 10^12 samples, 8 TB: allowed by the bounds, refused by memory.
  const std::string big = set(with_top("sample_rate_hz", "1e6"), "duration_s", "1e6");
  try {
    parse_scenario_yaml(big, "big.yaml", o);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.context().source, "big.yaml");
    EXPECT_EQ(e.context().line, 3);
    EXPECT_EQ(e.context().key, "duration_s");
    EXPECT_NE(what.find("1000000000000 samples"), std::string::npos) << what;
    EXPECT_NE(what.find("bytes"), std::string::npos) << what;
    EXPECT_NE(what.find("available"), std::string::npos) << what;
  }
  o.duration_s = 1e9;  // --duration 1e9 on a 100 Hz scenario: 10^11 samples
  try {
    parse_scenario_yaml(scenario(), "d.yaml", o);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().source, "--duration") << e.what();
    EXPECT_EQ(e.context().value, "1e+09") << e.what();
    EXPECT_NE(std::string(e.what()).find("100000000000 samples"), std::string::npos) << e.what();
  }
}

TEST(HostileOverrides, ADurationThatCutsAnEventNamesTheEventAndTheOption) {
  ScenarioOverrides o;
  o.duration_s = 5;
  try {
    parse_scenario_yaml(timeline("  - {type: step, time_s: 10, noise: {N: {factor: 2}}}\n"), "d.yaml", o);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().line, 10) << e.what();
    EXPECT_NE(e.rule().find("--duration"), std::string::npos) << e.what();
  }
}

TEST(HostileSeed, OneRuleForTheKeyAndTheOption) {
  using gyronoise::io::parse_seed;
  EXPECT_EQ(parse_seed("0"), 0u);
  EXPECT_EQ(parse_seed("18446744073709551615"), 18446744073709551615ULL);
  for (const char* bad : {"", "-1", "18446744073709551616", "99999999999999999999", "+1", " 1", "1 ", "0x10", "1e3",
                          "1.0", "abc"})
    EXPECT_FALSE(parse_seed(bad).has_value()) << bad;
}

class HostileFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gyronoise_hostile_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string refusal(const fs::path& p) {
    try {
      read_scenario_file(p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  }
  fs::path dir_;
};

TEST_F(HostileFile, ADirectoryIsNamedAsOne) {
  EXPECT_NE(refusal(dir_).find("is a directory"), std::string::npos) << refusal(dir_);
}

TEST_F(HostileFile, AFileAboveTheSizeLimitIsRefusedBeforeItIsRead) {
  const fs::path big = dir_ / "big.yaml";
  {
    std::ofstream out(big);
    out << scenario();
  }
  fs::resize_file(big, gyronoise::io::kMaxScenarioFileBytes + 1);  // sparse: nothing to read
  const std::string what = refusal(big);
  EXPECT_NE(what.find("more than the 16 MiB"), std::string::npos) << what;
}

TEST_F(HostileFile, AnEndlessDeviceStopsAtTheLimit) {
  const std::string what = refusal("/dev/zero");
  EXPECT_NE(what.find("more than the 16 MiB"), std::string::npos) << what;
}

TEST_F(HostileFile, AMissingFileIsNamed) {
  const std::string what = refusal(dir_ / "absent.yaml");
  EXPECT_NE(what.find("cannot open the scenario file"), std::string::npos) << what;
}

TEST_F(HostileFile, AFifoIsReadAsAStream) {
  const fs::path fifo = dir_ / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    std::ofstream out(fifo);
    out << scenario();
  });
  gyronoise::simulator::Scenario s;
  EXPECT_NO_THROW(s = read_scenario_file(fifo));
  writer.join();
  EXPECT_EQ(s.name, "hostile");
}

}  // namespace
