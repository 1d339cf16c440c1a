// Lengths in samples or seconds (analysis/davar_lengths.hpp), the one rule of the CLI's
// davar --window/--step/--window-bounds/--initial-window and the Python davar(): the
// text's own checks, the odd count of a window in seconds (ties up), the rounded step,
// the errors that need the record, and the key and value every error names.
#include <gtest/gtest.h>

#include <string>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/davar_lengths.hpp"
#include "gyronoise/core/error.hpp"

namespace {

using gyronoise::ErrorContext;
using gyronoise::InputError;
using namespace gyronoise::analysis;

/// The InputError of `f`, or a failure when none is thrown.
template <class F>
InputError error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("none");
}

TEST(DavarLengths, SamplesAndSecondsAreRead) {
  const TypedLength samples = parse_length("1001", "--window", LengthKind::window);
  EXPECT_FALSE(samples.seconds);
  EXPECT_EQ(samples.value, 1001.0);
  EXPECT_EQ(samples.text, "1001");
  for (const char* text : {"30s", "30 s", " 30s ", "3e1s"}) {
    const TypedLength s = parse_length(text, "--window", LengthKind::window);
    EXPECT_TRUE(s.seconds) << text;
    EXPECT_EQ(s.value, 30.0) << text;
    EXPECT_EQ(s.text, text);
  }
  EXPECT_EQ(parse_length("1", "--step", LengthKind::step).value, 1.0);
  EXPECT_EQ(parse_length("0.1s", "--step", LengthKind::step).value, 0.1);
}

TEST(DavarLengths, TheTextsOwnRulesNameTheKeyAndTheValue) {
  struct Case {
    const char* text;
    LengthKind kind;
    const char* rule;
  };
  const Case cases[] = {
      {"ten", LengthKind::window, "not a length"},        {"", LengthKind::window, "not a length"},
      {"s", LengthKind::window, "not a length"},          {"infs", LengthKind::window, "not a length"},
      {"0s", LengthKind::window, "must be > 0"},          {"-2s", LengthKind::step, "must be > 0"},
      {"10.5", LengthKind::step, "whole number"},         {"2e15", LengthKind::window, "whole number"},
      {"1000", LengthKind::window, "odd number"},         {"3", LengthKind::window, "at least 5"},
      {"0", LengthKind::step, "at least 1 sample"},       {"-3", LengthKind::step, "at least 1 sample"},
  };
  for (const Case& c : cases) {
    const InputError e = error_of([&] { parse_length(c.text, "key", c.kind); });
    EXPECT_EQ(e.context().key, "key") << c.text;
    EXPECT_EQ(e.context().value, c.text);
    EXPECT_NE(e.rule().find(c.rule), std::string::npos) << c.text << ": " << e.rule();
  }
}

TEST(DavarLengths, AWindowInSecondsIsTheNearestOddCount) {
  const ErrorContext where{.source = "rec.csv", .key = "--window"};
  const auto window = [&](const char* text, double tau0) {
    return window_samples(parse_length(text, "--window", LengthKind::window), tau0, where);
  };
  // 2 floor(T / (2 tau0)) + 1: 30 s at 100 Hz is 3000 intervals, even: a tie goes up.
  EXPECT_EQ(window("30s", 0.01), 3001);
  EXPECT_EQ(window("30.015s", 0.01), 3001);  // 3001.5 -> 3001
  EXPECT_EQ(window("29.99s", 0.01), 2999);   // 2999 -> 2999
  EXPECT_EQ(window("0.05s", 0.01), 5);       // 5 -> 5 (the shortest)
  EXPECT_EQ(window("1001", 0.01), 1001);     // samples stay
  const InputError shortest = error_of([&] { window("0.035s", 0.01); });  // 3.5 -> 3
  EXPECT_EQ(shortest.context().source, "rec.csv");
  EXPECT_EQ(shortest.context().key, "--window");
  EXPECT_EQ(shortest.context().value, "0.035s");
  EXPECT_NE(shortest.rule().find("is 3 samples at tau0 = 0.01 s"), std::string::npos) << shortest.rule();
  EXPECT_NE(error_of([&] { window("1e14s", 0.01); }).rule().find("far longer"), std::string::npos);
}

TEST(DavarLengths, AStepInSecondsIsRounded) {
  const ErrorContext where{.key = "step"};
  const auto step = [&](const char* text) {
    return step_samples(parse_length(text, "step", LengthKind::step), 0.01, where);
  };
  EXPECT_EQ(step("0.1s"), 10);
  EXPECT_EQ(step("0.014s"), 1);
  EXPECT_EQ(step("0.016s"), 2);
  EXPECT_EQ(step("7"), 7);
  const InputError e = error_of([&] { step("0.004s"); });
  EXPECT_EQ(e.context().key, "step");
  EXPECT_EQ(e.context().value, "0.004s");
  EXPECT_NE(e.rule().find("less than one sample interval"), std::string::npos);
}

TEST(DavarLengths, FixedWindowsAndTheirAutomaticStep) {
  const TypedLength l = parse_length("10s", "window", LengthKind::window);
  EXPECT_EQ(fixed_window_samples(l, 0.01, 1001, {.key = "window"}), 1001);
  const InputError e = error_of([&] { fixed_window_samples(l, 0.01, 1000, {.key = "window"}); });
  EXPECT_EQ(e.context().value, "10s");
  EXPECT_NE(e.rule().find("longer than the record: 1001 samples, the record has 1000"), std::string::npos);
  EXPECT_EQ(auto_fixed_step(999), 1);
  EXPECT_EQ(auto_fixed_step(12'000), 12);
  EXPECT_EQ(auto_fixed_step(12'999), 12);
}

TEST(DavarLengths, BoundsAreTwoWindowsInOrder) {
  const auto [low, high] = parse_window_bounds("801, 30s", "--window-bounds");
  EXPECT_EQ(low.value, 801.0);
  EXPECT_TRUE(high.seconds);
  for (const char* bad : {"1001", "1001,2001,3001", "3001,1001", "1000,3001", "0s,30s", "1001,"}) {
    const InputError e = error_of([&] { parse_window_bounds(bad, "--window-bounds"); });
    EXPECT_EQ(e.context().key, "--window-bounds") << bad;
  }
  // In seconds the order needs tau0: left to AdaptiveWindowOptions::validate.
  EXPECT_NO_THROW(parse_window_bounds("30s,3001", "--window-bounds"));
  EXPECT_THROW(check_window_bounds(parse_length("3001", "k", LengthKind::window),
                                   parse_length("1001", "k", LengthKind::window), {.key = "k"}),
               InputError);
}

}  // namespace
