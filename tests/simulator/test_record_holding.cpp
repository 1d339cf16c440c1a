// simulator::choose_record_holding: the whole record in memory when it fits, in blocks
// when only that fits, else the refusal, which names the exact flicker (and what
// `flicker: streaming` would need) when that generator is what does not fit.
#include <gtest/gtest.h>

#include <string>

#include "gyronoise/core/error.hpp"
#include "gyronoise/simulator/memory.hpp"

namespace {

using namespace gyronoise::simulator;
using gyronoise::InputError;

Scenario scenario(double duration_s, FlickerMethod flicker, double b) {
  Scenario s;
  s.name = "holding";
  s.sample_rate_hz = 1000;
  s.duration_s = duration_s;
  s.flicker = flicker;
  s.axes.resize(1);
  s.axes[0].name = "x";
  s.axes[0].coefficients.N = 1e-4;
  s.axes[0].coefficients.B = b;
  return s;
}

const MemoryPlan kWhole{};
const MemoryPlan kBlocks{.holds_record = false, .after_bytes = 1 << 20};

std::string refusal(const Scenario& s, std::uint64_t available) {
  try {
    choose_record_holding(s, kWhole, kBlocks, AvailableMemory{available, "a test limit"});
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().key, "duration_s");
    return e.what();
  }
  ADD_FAILURE() << "accepted";
  return "";
}

TEST(RecordHolding, WholeWhenItFitsElseBlocks) {
  for (const FlickerMethod flicker : {FlickerMethod::streaming, FlickerMethod::exact}) {
    const Scenario s = scenario(1e4, flicker, 1e-5);  // 10^7 samples
    const std::uint64_t whole = memory_needed(s, kWhole).bytes, blocks = memory_needed(s, kBlocks).bytes;
    ASSERT_LT(blocks, whole);
    EXPECT_EQ(choose_record_holding(s, kWhole, kBlocks, {whole, "test"}), RecordHolding::whole);
    EXPECT_EQ(choose_record_holding(s, kWhole, kBlocks, {whole - 1, "test"}), RecordHolding::blocks);
    EXPECT_EQ(choose_record_holding(s, kWhole, kBlocks, {blocks, "test"}), RecordHolding::blocks);
  }
  // Streaming generators in blocks need no memory that grows with the record.
  EXPECT_EQ(memory_needed(scenario(1e4, FlickerMethod::streaming, 1e-5), kBlocks).bytes,
            memory_needed(scenario(1e6, FlickerMethod::streaming, 1e-5), kBlocks).bytes);
}

TEST(RecordHolding, ExactFlickerThatDoesNotFitIsNamedWithTheStreamingNeed) {
  const Scenario s = scenario(1e4, FlickerMethod::exact, 1e-5);
  const std::uint64_t blocks = memory_needed(s, kBlocks).bytes;
  EXPECT_GT(blocks, 8u * 10'000'000u) << "the exact flicker holds 8 bytes a sample in blocks too";
  const std::string what = refusal(s, blocks - 1);
  for (const char* part : {"10000000 samples", "flicker: exact", "axis x", "`flicker: streaming`", "a test limit",
                           "even generated in blocks"})
    EXPECT_NE(what.find(part), std::string::npos) << part << " in: " << what;
}

TEST(RecordHolding, WithoutExactFlickerTheRefusalSaysBlocksDoNotFitEither) {
  for (const double b : {0.0, 1e-5}) {
    const FlickerMethod flicker = b > 0 ? FlickerMethod::streaming : FlickerMethod::exact;  // exact unused without B
    const Scenario s = scenario(1e4, flicker, b);
    const std::string what = refusal(s, memory_needed(s, kBlocks).bytes - 1);
    EXPECT_NE(what.find("even generated in blocks"), std::string::npos) << what;
    EXPECT_EQ(what.find("flicker: exact"), std::string::npos) << what;
  }
}

}  // namespace
