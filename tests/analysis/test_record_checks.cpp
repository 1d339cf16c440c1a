// The checks every analysis of a record makes first (phase.hpp): a record whose
// variation is zero or lost in rounding is refused as a constant signal is, and a
// record too short for an estimator is refused with that estimator's minimum in the
// record's own terms. One table row per record.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {
namespace {

TimeSeries series(SampleKind kind, std::size_t n, const std::function<double(std::size_t)>& value) {
  TimeSeries s;
  s.kind = kind;
  s.sample_interval_s = 0.01;
  s.name = "rate_x";
  for (std::size_t i = 0; i < n; ++i) s.values.push_back(value(i));
  return s;
}

// A deterministic noise in [-1, 1].
double noise(std::size_t i) { return std::sin(12.9898 * static_cast<double>(i) + 0.5) * 0.9; }

struct VariationCase {
  const char* name;
  TimeSeries record;
  bool refused;
  std::string expected;  // part of the message when refused
};

std::vector<VariationCase> variation_cases() {
  const double denormal = std::numeric_limits<double>::denorm_min();
  return {
      {"all_zero", series(SampleKind::rate, 1000, [](std::size_t) { return 0.0; }), true,
       "a constant rate signal (every sample 0)"},
      {"constant_non_zero", series(SampleKind::rate, 1000, [](std::size_t) { return 0.001; }), true,
       "a constant rate signal (every sample 0.001)"},
      {"constant_negative", series(SampleKind::rate, 10, [](std::size_t) { return -7.5; }), true, "constant"},
      {"variation_lost_in_rounding",
       series(SampleKind::rate, 1000, [](std::size_t i) { return 0.001 + 1e-18 * noise(i); }), true,
       "lost in rounding"},
      {"denormal_values",
       series(SampleKind::rate, 1000, [&](std::size_t i) { return denormal * static_cast<double>(1 + i % 7); }),
       true, "lost in rounding"},
      {"tiny_values_whose_squares_underflow",
       series(SampleKind::rate, 1000, [](std::size_t i) { return 1e-160 * noise(i); }), true, "1e-150"},
      {"angle_constant", series(SampleKind::angle, 100, [](std::size_t) { return 3.0; }), true,
       "a constant angle signal"},
      {"angle_ramp_is_a_constant_rate",
       series(SampleKind::angle, 100, [](std::size_t i) { return 0.25 * static_cast<double>(i); }), true,
       "second difference"},
      {"noise", series(SampleKind::rate, 1000, noise), false, ""},
      {"large_bias_and_noise",
       series(SampleKind::rate, 1000, [](std::size_t i) { return 100.0 + 1e-6 * noise(i); }), false, ""},
      {"small_but_normal_values", series(SampleKind::rate, 1000, [](std::size_t i) { return 1e-100 * noise(i); }),
       false, ""},
      {"quantised_with_one_step",
       series(SampleKind::rate, 1000, [](std::size_t i) { return i == 500 ? 1.0 : 0.0; }), false, ""},
      {"angle_random_walk",
       series(SampleKind::angle, 100, [](std::size_t i) { return 0.25 * static_cast<double>(i) + 1e-3 * noise(i); }),
       false, ""},
  };
}

class RecordVariation : public ::testing::TestWithParam<VariationCase> {};

TEST_P(RecordVariation, RefusedExactlyWhenLostInRounding) {
  const VariationCase& c = GetParam();
  try {
    const std::vector<double> x = record_phase(c.record, "rec.csv");
    EXPECT_FALSE(c.refused) << "not refused";
    EXPECT_EQ(x.size(), c.record.values.size() + (c.record.kind == SampleKind::rate ? 1 : 0));
  } catch (const InputError& e) {
    EXPECT_TRUE(c.refused) << e.what();
    const std::string m = e.what();
    EXPECT_NE(m.find(c.expected), std::string::npos) << m;
    EXPECT_NE(m.find("rec.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("'rate_x'"), std::string::npos) << m;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, RecordVariation, ::testing::ValuesIn(variation_cases()),
                         [](const ::testing::TestParamInfo<VariationCase>& p) { return std::string(p.param.name); });

// The minimum of each estimator, in rate and angle samples: k + 2 phase points.
TEST(RecordLength, EachEstimatorStatesItsMinimumInTheRecordsTerms) {
  struct Row {
    Estimator e;
    long rate_samples;  // the fewest accepted
  };
  for (const Row& row : {Row{Estimator::adev, 6}, Row{Estimator::oadev, 5}, Row{Estimator::mdev, 5},
                         Row{Estimator::tdev, 5}, Row{Estimator::hdev, 6}, Row{Estimator::ohdev, 5},
                         Row{Estimator::totdev, 3}}) {
    for (const SampleKind kind : {SampleKind::rate, SampleKind::angle}) {
      const long fewest = row.rate_samples + (kind == SampleKind::angle ? 1 : 0);
      const std::string kind_name = kind == SampleKind::rate ? "rate" : "angle";
      EXPECT_NO_THROW(check_record_length(row.e, series(kind, static_cast<std::size_t>(fewest), noise), "r.txt"));
      try {
        check_record_length(row.e, series(kind, static_cast<std::size_t>(fewest - 1), noise), "r.txt");
        ADD_FAILURE() << name(row.e) << " accepted " << fewest - 1 << " " << kind_name << " samples";
      } catch (const InputError& e) {
        const std::string expected = "r.txt: too few samples: " + std::string(name(row.e)) + " needs at least " +
                                     std::to_string(fewest) + " " + kind_name + " samples (this record has " +
                                     std::to_string(fewest - 1) + ")";
        EXPECT_EQ(std::string(e.what()), expected);
      }
    }
  }
}

}  // namespace
}  // namespace gyronoise::analysis
