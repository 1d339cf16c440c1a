// Runs examples/fit_a_record (a deg/h record to coefficients with intervals, README.md
// "Use as a library") and checks what it prints: exit 0, every term of the truth fitted,
// and each estimate near the truth by the fit's own interval.
//
// Tolerance: the example prints 95 % intervals, half-width about 1.96 standard errors on
// each side. An estimate is accepted when it lies within twice that half-width of the
// truth (about 3.9 standard errors, a chance below 1e-4 per term for a correct fit), yet a
// unit slip of the kind the curve's unit guards against (3600 / (pi / 180) = 2.1e5) or a
// bias of a few standard errors fails it. A term the fit marks unresolved prints a
// one-sided bound [0, upper]: there the truth must lie below the bound.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>
#include <string>

#include "cli/cli_support.hpp"

namespace gyronoise::test {
namespace {

using ::testing::HasSubstr;

struct PrintedTerm {
  std::string name;
  double value = 0.0, low = 0.0, high = 0.0, truth = 0.0;
  bool bound = false;  ///< "unresolved: upper bound"
};

std::vector<PrintedTerm> printed_terms(const std::string& out) {
  // "N 0.5012 [0.4987, 0.5038] deg/sqrt(h) (0.5)"
  static const std::regex line(R"(^([QNBKR]) (\S+) \[(\S+), (\S+)\] \S+ \((\S+)\)( unresolved: upper bound)?$)");
  std::vector<PrintedTerm> terms;
  std::istringstream in(out);
  for (std::string text; std::getline(in, text);) {
    std::smatch m;
    if (std::regex_match(text, m, line))
      terms.push_back({m[1], std::stod(m[2]), std::stod(m[3]), std::stod(m[4]), std::stod(m[5]), m[6].matched});
  }
  return terms;
}

class ExampleFitARecord : public ScratchDirTest {};

TEST_F(ExampleFitARecord, RunsAndRecoversTheTruthWithinItsIntervals) {
  const CliRun r = run_shell(shell_quote(GYRONOISE_EXAMPLE_FIT_A_RECORD), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("95 % interval"));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("not fitted")));  // N, B and K are all there
  const std::vector<PrintedTerm> terms = printed_terms(r.out);
  ASSERT_EQ(terms.size(), 3u) << r.out;
  for (const PrintedTerm& t : terms) {
    SCOPED_TRACE(t.name);
    EXPECT_GT(t.truth, 0.0);
    EXPECT_LE(t.low, t.value);
    EXPECT_GE(t.high, t.value);
    if (t.bound) {
      EXPECT_EQ(t.low, 0.0);
      EXPECT_LE(t.truth, t.high) << r.out;
      continue;
    }
    const double half_width = t.truth < t.value ? t.value - t.low : t.high - t.value;
    EXPECT_GT(half_width, 0.0);
    EXPECT_LE(std::fabs(t.value - t.truth), 2.0 * half_width) << r.out;
  }
}

}  // namespace
}  // namespace gyronoise::test
