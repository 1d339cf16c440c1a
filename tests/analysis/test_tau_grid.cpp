// Tau grids: parsing, the generated factor lists, and Stable32's "all tau" thinning
// (the AF columns of Stable32 1.60's PHASE.DAT tables, tests/data/reference/).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/tau_grid.hpp"
#include "gyronoise/core/error.hpp"
#include "error_support.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;
using Factors = std::vector<long>;

namespace {

using gyronoise::test::input_error_of;

TauGrid grid_of(TauGrid::Kind kind) {
  TauGrid g;
  g.kind = kind;
  return g;
}

/// The first column (AF) of a Stable32 table.
Factors table_afs(const std::string& file) {
  const std::string path =
      std::string(GYRONOISE_TEST_DATA_DIR) + "/reference/stable32-phasedat/" + file;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Factors afs;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    long af = 0;
    fields >> af;
    afs.push_back(af);
  }
  return afs;
}


}  // namespace

TEST(TauGridParse, Keywords) {
  EXPECT_EQ(TauGrid::parse("octave").kind, TauGrid::Kind::octave);
  EXPECT_EQ(TauGrid::parse(" Decade ").kind, TauGrid::Kind::decade);
  EXPECT_EQ(TauGrid::parse("ALL").kind, TauGrid::Kind::all);
  const auto g = TauGrid::parse("log:7");
  EXPECT_EQ(g.kind, TauGrid::Kind::per_decade);
  EXPECT_EQ(g.points_per_decade, 7);
}

TEST(TauGridParse, TauList) {
  const auto g = TauGrid::parse("0.01, 0.1,1,1e2");
  EXPECT_EQ(g.kind, TauGrid::Kind::list);
  EXPECT_EQ(g.taus_s, (std::vector<double>{0.01, 0.1, 1.0, 100.0}));
}

TEST(TauGridParse, ErrorsNameTheText) {
  for (const char* bad : {"", "octaves", "log:0", "log:", "log:x", "log:1001", "log:2.5",
                          "1,,2", "-1", "0", "nan", "inf", "1,abc", "1 s"}) {
    const std::string what = input_error_of([&] { TauGrid::parse(bad); });
    EXPECT_NE(what, "") << "'" << bad << "' accepted";
    if (*bad != '\0') {  // format_error omits an empty value
      EXPECT_NE(what.find("value '" + std::string(bad) + "'"), std::string::npos) << what;
    }
    EXPECT_NE(what.find("octave"), std::string::npos) << what;  // the rule lists the choices
  }
}

TEST(TauGridFactors, Octave) {
  EXPECT_EQ(averaging_factors(grid_of(TauGrid::Kind::octave), 1.0, 1000),
            (Factors{1, 2, 4, 8, 16, 32, 64, 128, 256, 512}));
  EXPECT_EQ(averaging_factors(grid_of(TauGrid::Kind::octave), 1.0, 1), (Factors{1}));
  EXPECT_TRUE(averaging_factors(grid_of(TauGrid::Kind::octave), 1.0, 0).empty());
}

TEST(TauGridFactors, Decade) {
  EXPECT_EQ(averaging_factors(grid_of(TauGrid::Kind::decade), 0.01, 1000),
            (Factors{1, 2, 4, 10, 20, 40, 100, 200, 400, 1000}));
  EXPECT_EQ(averaging_factors(grid_of(TauGrid::Kind::decade), 0.01, 39),
            (Factors{1, 2, 4, 10, 20}));
}

TEST(TauGridFactors, PerDecade) {
  // round(10^(k/10)), duplicates (1.26 -> 1, 1.995 -> 2, 3.16 -> 3) dropped.
  EXPECT_EQ(averaging_factors(TauGrid::parse("log:10"), 1.0, 100),
            (Factors{1, 2, 3, 4, 5, 6, 8, 10, 13, 16, 20, 25, 32, 40, 50, 63, 79, 100}));
  EXPECT_EQ(averaging_factors(TauGrid::parse("log:1"), 1.0, 10000),
            (Factors{1, 10, 100, 1000, 10000}));
}

TEST(TauGridFactors, AllFollowsStable32Thinning) {
  const auto all = averaging_factors(grid_of(TauGrid::Kind::all), 1.0, 1000);
  // every m to 71, then the step grows by one every ~71: 73, 75, ..., 143, 146, ...
  for (long m = 1; m <= 71; ++m) EXPECT_EQ(all[static_cast<std::size_t>(m - 1)], m);
  EXPECT_EQ(all[71], 73);
  EXPECT_EQ(all[106], 143);
  EXPECT_EQ(all[107], 146);
  // The AF columns Stable32 1.60 printed for PHASE.DAT (N = 1001), for each stop.
  const long n = 1001;
  for (const Estimator e : kAllEstimators)
    EXPECT_EQ(averaging_factors(grid_of(TauGrid::Kind::all), 1.0, max_averaging_factor(e, n)),
              table_afs("phase_dat_" + std::string(name(e)) + ".txt"))
        << name(e);
}

TEST(TauGridFactors, ListOfTaus) {
  EXPECT_EQ(averaging_factors(TauGrid::parse("1,0.05,0.01,0.03,0.05"), 0.01, 1000),
            (Factors{1, 3, 5, 100}));
}

TEST(TauGridFactors, ListedTauMustBeAMultipleOfTau0) {
  const std::string what =
      input_error_of([] { averaging_factors(TauGrid::parse("0.015"), 0.01, 1000); });
  EXPECT_NE(what.find("multiple"), std::string::npos) << what;
  EXPECT_NE(what.find("0.015"), std::string::npos) << what;
  EXPECT_NE(input_error_of([] { averaging_factors(TauGrid::parse("0.001"), 0.01, 1000); }), "");
  // Within 1e-9 relative of a multiple is accepted (decimal taus are rarely exact).
  EXPECT_EQ(averaging_factors(TauGrid::parse("0.0700000000001"), 0.01, 1000), (Factors{7}));
}

TEST(TauGridFactors, ListedTauBeyondTheRecord) {
  const std::string what =
      input_error_of([] { averaging_factors(TauGrid::parse("1,100"), 0.01, 1000); });
  EXPECT_NE(what.find("too few samples for tau = 100 s"), std::string::npos) << what;
  EXPECT_NE(what.find("m = 10000"), std::string::npos) << what;
  // With the estimator: a listed tau goes past Stable32's stop (oadev: floor((N-2)/4) =
  // 249 on 1001 points) up to the last term (N - 2m >= 1: m = 500); m = 600 needs
  // N = 1201.
  const std::string needs = input_error_of([] {
    averaging_factors(TauGrid::parse("600"), 1.0, Estimator::oadev, 1001);
  });
  EXPECT_NE(needs.find("too few samples for tau = 600 s (m = 600): oadev needs 1201 phase "
                       "points = 1200 rate samples there, the record has 1001 phase points; "
                       "the largest tau oadev computes on this record is 500 s (m = 500)"),
            std::string::npos)
      << needs;
  EXPECT_EQ(averaging_factors(TauGrid::parse("249,300,500"), 1.0, Estimator::oadev, 1001),
            (Factors{249, 300, 500}));
  // The generated grids keep the stop.
  EXPECT_EQ(averaging_factors(TauGrid::parse("octave"), 1.0, Estimator::oadev, 1001).back(), 128);
}
