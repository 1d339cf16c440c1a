// The memory of a study is checked once, before the first trial: min(threads, trials)
// records in flight, each with its analysis copies (trial_memory_plan).
#include <gtest/gtest.h>

#include <string>

#include "gyronoise/core/error.hpp"
#include "gyronoise/validation/monte_carlo.hpp"

using namespace gyronoise;

TEST(TrialMemory, RecordsInFlightAreTheSmallerOfThreadsAndTrials) {
  EXPECT_EQ(validation::trial_memory_plan(100, 4).concurrent_runs, 4u);
  EXPECT_EQ(validation::trial_memory_plan(2, 8).concurrent_runs, 2u);
  EXPECT_EQ(validation::trial_memory_plan(0, 0).concurrent_runs, 1u);  // invalid options: refused elsewhere
  EXPECT_EQ(validation::trial_memory_plan(10, 2).threads, 1);         // each trial simulates on one thread
  EXPECT_GE(validation::trial_memory_plan(10, 2).after_bytes_per_sample, 16u);  // rate copy and phase
}

TEST(TrialMemory, AStudyTooLargeForMemoryIsRefusedBeforeTheFirstTrial) {
  simulator::Scenario s;
  s.name = "big";
  s.sample_rate_hz = 1e6;
  s.duration_s = 10;
  s.axes[0].coefficients.N = 1e-4;
  validation::ValidationOptions o;
  o.trials = 2;
  o.threads = 2;
  o.methods = {analysis::FitMethod::slopes};
  o.duration_s = 1e6;  // 10^12 samples per trial
  int trials_run = 0;
  try {
    validation::run_validation(s, o, [&](long, long) { ++trials_run; });
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().key, "duration_s") << e.what();
    EXPECT_NE(std::string(e.what()).find("2 runs at once"), std::string::npos) << e.what();
  }
  EXPECT_EQ(trials_run, 0);
}
