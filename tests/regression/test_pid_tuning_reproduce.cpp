// "The tuned gains reproduce from their command" (docs/pid-tuning.md s.4-5): the tuning of
// `gyronoise tune-pid` with its defaults, on the training scenarios the command names, gives
// the numbers shipped in analysis/src/pid_defaults.hpp to the 6 significant digits the
// command prints. In the slow area: the full tuning takes about a minute in Release.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "gyronoise/analysis/davar_adaptive.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/validation/pid_tuning.hpp"

using namespace gyronoise;

namespace {
const std::filesystem::path kSource = GYRONOISE_SOURCE_DIR;

/// The --scenarios of the documented command, in its order.
std::vector<simulator::Scenario> training_scenarios() {
  std::vector<simulator::Scenario> out;
  for (const char* name : {"seed_gyro_long_bursts", "seed_gyro_short_bursts", "seed_gyro_steps", "tactical_bursts"})
    out.push_back(io::read_scenario_file(kSource / "scenarios" / "training" / (std::string(name) + ".yaml")));
  return out;
}

std::string printed(double v) { return text::number(v, 6); }
}  // namespace

TEST(PidTuning, TunedGainsReproduceFromTheirCommand) {
  validation::TrainingSetOptions set;  // the command's defaults: --trials 3 --seed 20261222 --max-factor 256
  set.threads = 2;                     // any count gives the same records and objective
  const std::vector<validation::TuningRecord> records = validation::simulate_training_set(training_scenarios(), set);
  for (analysis::FluctuationIndex index : {analysis::FluctuationIndex::paper, analysis::FluctuationIndex::kurtosis,
                                           analysis::FluctuationIndex::noise_ratio}) {
    validation::PidTuningOptions o;  // --max-evaluations 240, gains and set-point
    o.index = index;
    o.threads = 2;
    const validation::PidTuningResult r = validation::tune_pid(records, o);
    const analysis::PidGains shipped = analysis::default_gains(index);
    EXPECT_EQ(printed(r.gains.kp), printed(shipped.kp)) << analysis::name(index);
    EXPECT_EQ(printed(r.gains.ki), printed(shipped.ki)) << analysis::name(index);
    EXPECT_EQ(printed(r.gains.kd), printed(shipped.kd)) << analysis::name(index);
    EXPECT_EQ(printed(r.set_point), printed(analysis::default_set_point(index))) << analysis::name(index);
    EXPECT_LT(r.objective_tuned, r.objective_start) << analysis::name(index);
  }
}
