// The Allan engine (analysis::allan) against Stable32 1.60's own tables, and its options.
//
// Reference data: tests/data/reference/stable32-phasedat/ (PHASE.DAT, 1001 phase points,
// and Stable32's tables for it) and tests/data/reference/stable32-pink-frequency/
// (10,000 fractional-frequency points of pink FM noise and Stable32's OADEV octave
// table); sources in tests/data/README.md.
//
// Tolerances: Stable32 prints five significant digits (a mantissa in [1, 10) to four
// decimals), so a printed value is within 5e-5 relative of the exact one; deviations are
// compared to 1e-4 relative. The bounds follow from the Greenhall-Riley EDF and
// chi-square quantiles; Stable32's quantiles are its own approximation, measured to
// differ from Boost's exact ones by at most 4.5e-4 relative on these bounds (0.6 % of
// the interval's half-width for EDF > 100, 0.1 % below), so the bounds are compared to
// 1e-3 relative.
#include <gtest/gtest.h>

#include "analysis/stable32_tables.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/noise_id.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/error.hpp"

using namespace gyronoise;
using namespace gyronoise::analysis;

namespace {

const std::string kDataDir = GYRONOISE_TEST_DATA_DIR "/reference/";

using gyronoise::test::phase_dat;
using gyronoise::test::read_column;
using gyronoise::test::read_table;
using gyronoise::test::TableRow;

/// The pink set is fractional frequency; Stable32 integrates it to phase (tau0 = 1 s).
/// The mean rate removed by phase_from_rate changes no estimate and no identification
/// (the lag-1 method removes the phase's quadratic trend first; B1 is mean-free).
const std::vector<double>& pink_phase() {
  static const std::vector<double> x =
      phase_from_rate(read_column(kDataDir + "stable32-pink-frequency/pink_frequency.txt"), 1.0);
  return x;
}

struct Case {
  std::string table;  // path below kDataDir
  Estimator estimator;
  bool pink;
};

const std::vector<Case> kOctaveCases{
    {"stable32-phasedat/phase_dat_adev_octave.txt", Estimator::adev, false},
    {"stable32-phasedat/phase_dat_oadev_octave.txt", Estimator::oadev, false},
    {"stable32-phasedat/phase_dat_mdev_octave.txt", Estimator::mdev, false},
    {"stable32-phasedat/phase_dat_tdev_octave.txt", Estimator::tdev, false},
    {"stable32-phasedat/phase_dat_hdev_octave.txt", Estimator::hdev, false},
    {"stable32-phasedat/phase_dat_ohdev_octave.txt", Estimator::ohdev, false},
    {"stable32-phasedat/phase_dat_totdev_octave.txt", Estimator::totdev, false},
    {"stable32-pink-frequency/s32_oadev_octave.txt", Estimator::oadev, true},
};

const std::vector<Case> kAllTauCases{
    {"stable32-phasedat/phase_dat_adev.txt", Estimator::adev, false},
    {"stable32-phasedat/phase_dat_oadev.txt", Estimator::oadev, false},
    {"stable32-phasedat/phase_dat_mdev.txt", Estimator::mdev, false},
    {"stable32-phasedat/phase_dat_tdev.txt", Estimator::tdev, false},
    {"stable32-phasedat/phase_dat_hdev.txt", Estimator::hdev, false},
    {"stable32-phasedat/phase_dat_ohdev.txt", Estimator::ohdev, false},
    {"stable32-phasedat/phase_dat_totdev.txt", Estimator::totdev, false},
};

AllanCurve run(const Case& c, const AllanOptions& options) {
  return allan(c.estimator, c.pink ? pink_phase() : phase_dat(), 1.0, options);
}

std::vector<long> factors(const std::vector<TableRow>& rows) {
  std::vector<long> ms;
  for (const auto& r : rows) ms.push_back(r.m);
  return ms;
}
std::vector<long> factors(const AllanCurve& curve) {
  std::vector<long> ms;
  for (const auto& p : curve.points) ms.push_back(p.m);
  return ms;
}

}  // namespace

// With Stable32's own alpha at every row (per_tau) and its EDF model, every deviation,
// term count and both bounds of every octave table.
TEST(AllanEngineStable32, OctaveBoundsWithTableAlphas) {
  for (const auto& c : kOctaveCases) {
    SCOPED_TRACE(c.table);
    const auto rows = read_table(kDataDir + c.table);
    ASSERT_FALSE(rows.empty());
    AllanOptions o;
    o.edf_model = EdfModel::stable32;
    o.noise.mode = NoiseIdPolicy::Mode::per_tau;
    for (const auto& r : rows) o.noise.alphas.push_back(r.alpha);
    const AllanCurve curve = run(c, o);
    ASSERT_EQ(factors(curve), factors(rows));
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const auto& p = curve.points[k];
      const auto& r = rows[k];
      SCOPED_TRACE("m = " + std::to_string(r.m));
      EXPECT_EQ(p.n_terms, r.n_terms);
      EXPECT_EQ(p.alpha, r.alpha);
      EXPECT_DOUBLE_EQ(p.tau_s, r.tau);
      EXPECT_NEAR(p.deviation / r.deviation, 1.0, 1e-4);
      EXPECT_NEAR(p.ci_low / r.low, 1.0, 1e-3);
      EXPECT_NEAR(p.ci_high / r.high, 1.0, 1e-3);
      EXPECT_LT(p.ci_low, p.deviation);
      EXPECT_GT(p.ci_high, p.deviation);
    }
  }
}

// Stable32's identification (NoiseIdPolicy::Mode::stable32) reproduces its Alpha column
// at every row of every octave table (so the bounds follow too) ...
TEST(AllanEngineStable32, OctaveAlphasIdentified) {
  for (const auto& c : kOctaveCases) {
    SCOPED_TRACE(c.table);
    const auto rows = read_table(kDataDir + c.table);
    AllanOptions o;
    o.edf_model = EdfModel::stable32;
    o.noise.mode = NoiseIdPolicy::Mode::stable32;
    const AllanCurve curve = run(c, o);
    ASSERT_EQ(factors(curve), factors(rows));
    for (std::size_t k = 0; k < rows.size(); ++k) {
      EXPECT_EQ(curve.points[k].alpha, rows[k].alpha) << "m = " << rows[k].m;
      EXPECT_NEAR(curve.points[k].ci_low / rows[k].low, 1.0, 1e-3) << "m = " << rows[k].m;
      EXPECT_NEAR(curve.points[k].ci_high / rows[k].high, 1.0, 1e-3) << "m = " << rows[k].m;
    }
  }
}

// ... and of every all-tau table: 125-185 rows each, where the lag-1 method (m <= 33),
// B1 with R(n) (the white/flicker PM splits), and the carried-forward alpha past
// 2m > max_averaging_factor are all exercised (see noise_id.hpp). One known exception:
// TOTDEV's all-tau table at m = 149..239, where Stable32 went on using B1 although its
// octave TOTDEV run had stopped at m = 128 (the two cannot both follow from m and N);
// there the engine carries the previous alpha forward, as in the octave run.
TEST(AllanEngineStable32, AllTauAlphasIdentified) {
  for (const auto& c : kAllTauCases) {
    SCOPED_TRACE(c.table);
    const auto rows = read_table(kDataDir + c.table);
    AllanOptions o;
    o.taus.kind = TauGrid::Kind::all;
    o.noise.mode = NoiseIdPolicy::Mode::stable32;
    const AllanCurve curve = run(c, o);
    ASSERT_EQ(factors(curve), factors(rows));
    int differing = 0;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      EXPECT_NEAR(curve.points[k].deviation / rows[k].deviation, 1.0, 1e-4);
      const bool known_exception =
          c.estimator == Estimator::totdev && rows[k].m >= 149 && rows[k].m <= 239;
      if (known_exception) {
        EXPECT_EQ(curve.points[k].alpha, curve.points[k - 1].alpha) << "m = " << rows[k].m;
        differing += curve.points[k].alpha != rows[k].alpha;
      } else {
        EXPECT_EQ(curve.points[k].alpha, rows[k].alpha) << "m = " << rows[k].m;
      }
    }
    if (c.estimator == Estimator::totdev) {
      EXPECT_EQ(differing, 19);
    }
  }
}

// The default identification (identify_alphas_carried) differs from Stable32's only
// where a tau with fewer than kTrustedAverages averages reads a higher alpha than the
// shorter taus: on these octave tables (each alpha non-increasing past the trusted
// taus) it gives Stable32's column unchanged.
TEST(AllanEngineStable32, DefaultIdentificationKeepsTheOctaveAlphas) {
  for (const auto& c : kOctaveCases) {
    SCOPED_TRACE(c.table);
    const auto rows = read_table(kDataDir + c.table);
    const AllanCurve curve = run(c, {});
    ASSERT_EQ(factors(curve), factors(rows));
    for (std::size_t k = 0; k < rows.size(); ++k)
      EXPECT_EQ(curve.points[k].alpha, rows[k].alpha) << "m = " << rows[k].m;
  }
}

// Past the trusted taus the default never reads a higher alpha than the largest power
// of two below (the octave grid's alpha there); on PHASE.DAT's all-tau TOTDEV run
// Stable32 reads 1 (flicker PM) at m = 485..499 after 0 below, the default keeps 0.
// Where enough averages remain the two agree.
TEST(AllanEngine, DefaultIdentificationCarriesAlphaToLongTaus) {
  AllanOptions carried;
  carried.taus.kind = TauGrid::Kind::all;
  AllanOptions stable32 = carried;
  stable32.noise.mode = NoiseIdPolicy::Mode::stable32;
  int raised_by_stable32 = 0;
  for (const Estimator e : kAllEstimators) {
    SCOPED_TRACE(std::string(name(e)));
    const AllanCurve a = allan(e, phase_dat(), 1.0, carried);
    const AllanCurve b = allan(e, phase_dat(), 1.0, stable32);
    std::map<long, int> octave;
    for (const auto& p : allan(e, phase_dat(), 1.0, {}).points) octave[p.m] = p.alpha;
    ASSERT_EQ(a.points.size(), b.points.size());
    for (std::size_t k = 0; k < a.points.size(); ++k) {
      const long m = a.points[k].m;
      if (1000 / m >= kTrustedAverages) {
        EXPECT_EQ(a.points[k].alpha, b.points[k].alpha) << "m = " << m;
        continue;
      }
      long below = 1;
      while (below * 2 < m) below *= 2;
      ASSERT_EQ(octave.count(below), 1u) << "m = " << m;
      EXPECT_LE(a.points[k].alpha, octave[below]) << "m = " << m;
      raised_by_stable32 += b.points[k].alpha > a.points[k].alpha;
    }
  }
  EXPECT_GT(raised_by_stable32, 0);  // the two rules do differ on this record
}

TEST(AllanEngine, FixedPolicyUsesOneAlpha) {
  AllanOptions o;
  o.noise.mode = NoiseIdPolicy::Mode::fixed;
  o.noise.alpha = -1;
  const AllanCurve curve = allan(Estimator::oadev, phase_dat(), 1.0, o);
  ASSERT_FALSE(curve.points.empty());
  for (const auto& p : curve.points) {
    EXPECT_EQ(p.alpha, -1);
    EXPECT_DOUBLE_EQ(p.edf, edf(Estimator::oadev, -1, p.m, 1001, EdfModel::sampled_phase));
  }
}

// TDEV's deviation is the time deviation tau/sqrt(3) MDEV (NIST SP 1065 eq. 5.11), in
// the record's phase unit.
TEST(AllanEngine, TdevIsTimeDeviation) {
  const AllanCurve t = allan(Estimator::tdev, phase_dat(), 1.0, {});
  const AllanCurve m = allan(Estimator::mdev, phase_dat(), 1.0, {});
  ASSERT_EQ(t.points.size(), m.points.size());
  for (std::size_t k = 0; k < t.points.size(); ++k)
    EXPECT_NEAR(t.points[k].deviation, t.points[k].tau_s / std::sqrt(3.0) * m.points[k].deviation,
                1e-12 * t.points[k].deviation);
}

// The default EDF model is the exact one for sampled phase; it differs from Stable32's
// only for the FM noises at small m (here m <= 33 of the unmodified OADEV).
TEST(AllanEngine, DefaultEdfModelIsSampledPhase) {
  const AllanCurve curve = allan(Estimator::oadev, phase_dat(), 1.0, {});
  for (const auto& p : curve.points) {
    EXPECT_DOUBLE_EQ(p.edf, edf(Estimator::oadev, p.alpha, p.m, 1001, EdfModel::sampled_phase));
    if (p.m >= 34) {
      EXPECT_DOUBLE_EQ(p.edf, edf(Estimator::oadev, p.alpha, p.m, 1001));
    }
  }
}

TEST(AllanEngine, ResultsIdenticalForAnyThreadCount) {
  AllanOptions one, four;
  four.threads = 4;
  for (Estimator e : kAllEstimators) {
    const AllanCurve a = allan(e, phase_dat(), 1.0, one);
    const AllanCurve b = allan(e, phase_dat(), 1.0, four);
    ASSERT_EQ(a.points.size(), b.points.size());
    for (std::size_t k = 0; k < a.points.size(); ++k) {
      EXPECT_EQ(a.points[k].deviation, b.points[k].deviation);
      EXPECT_EQ(a.points[k].ci_low, b.points[k].ci_low);
      EXPECT_EQ(a.points[k].alpha, b.points[k].alpha);
    }
  }
}

namespace {

/// Runs f, expecting an InputError whose context names `key`; returns its message.
template <class F>
std::string input_error_key(F&& f, const std::string& key) {
  try {
    f();
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().key, key) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no InputError for key " << key;
  return {};
}

}  // namespace

TEST(AllanOptionsValidate, ConfidenceMustBeInsideZeroOne) {
  for (double c : {0.0, 1.0, -0.5, 1.5, std::nan("")}) {
    AllanOptions o;
    o.confidence = c;
    input_error_key([&] { o.validate(); }, "confidence");
  }
  AllanOptions ok;
  ok.confidence = 0.95;
  EXPECT_NO_THROW(ok.validate());
}

TEST(AllanOptionsValidate, AlphasInRange) {
  AllanOptions o;
  o.noise.mode = NoiseIdPolicy::Mode::fixed;
  o.noise.alpha = 3;
  input_error_key([&] { o.validate(); }, "noise.alpha");
  o.noise.alpha = -5;
  input_error_key([&] { o.validate(); }, "noise.alpha");
  o.noise.alpha = -4;  // valid for the Hadamard family only
  EXPECT_NO_THROW(o.validate());
  EXPECT_NO_THROW(allan(Estimator::ohdev, phase_dat(), 1.0, o));
  const std::string message =
      input_error_key([&] { allan(Estimator::oadev, phase_dat(), 1.0, o); }, "noise.alpha");
  EXPECT_NE(message.find("oadev"), std::string::npos) << message;

  AllanOptions p;
  p.noise.mode = NoiseIdPolicy::Mode::per_tau;
  p.noise.alphas = {0, 0, 7};
  input_error_key([&] { p.validate(); }, "noise.alphas");
  AllanOptions t;
  t.threads = 0;
  input_error_key([&] { t.validate(); }, "threads");
}

TEST(AllanEngine, PerTauAlphasMustMatchTheGrid) {
  AllanOptions o;
  o.noise.mode = NoiseIdPolicy::Mode::per_tau;
  o.noise.alphas = {0, 0, 0};  // the octave grid of 1001 points has 8 factors
  input_error_key([&] { allan(Estimator::oadev, phase_dat(), 1.0, o); }, "noise.alphas");
  o.noise.alphas.assign(8, 0);
  EXPECT_EQ(allan(Estimator::oadev, phase_dat(), 1.0, o).points.size(), 8u);
}

TEST(AllanEngine, TooFewSamples) {
  // One minimum per estimator, in phase points and in rate or angle samples.
  const auto has = [](const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  };
  const std::vector<double> two{0.0, 1.0};
  const std::string m2 = input_error_key([&] { allan(Estimator::oadev, two, 1.0, {}); }, "");
  EXPECT_TRUE(has(m2, "too few samples: oadev needs at least 6 phase points (5 rate or 6 angle samples)"))
      << m2;
  EXPECT_TRUE(has(m2, "has 2")) << m2;
  const std::vector<double> three{0.0, 1.0, 0.5};
  const std::string m3 = input_error_key([&] { allan(Estimator::hdev, three, 1.0, {}); }, "");
  EXPECT_TRUE(has(m3, "hdev needs at least 7 phase points")) << m3;
  // Exactly the minimum is analysed; one point less is refused.
  for (const Estimator e : {Estimator::adev, Estimator::oadev, Estimator::mdev, Estimator::tdev,
                            Estimator::hdev, Estimator::ohdev, Estimator::totdev}) {
    const long n = minimum_phase_points(e);
    std::vector<double> x;
    for (long i = 0; i < n; ++i) x.push_back(std::sin(1.7 * static_cast<double>(i)));
    EXPECT_FALSE(allan(e, x, 1.0, {}).points.empty()) << name(e);
    x.pop_back();
    EXPECT_TRUE(has(input_error_key([&] { allan(e, x, 1.0, {}); }, ""), "too few samples")) << name(e);
  }
  // A listed tau beyond the estimator's maximum.
  AllanOptions o;
  o.taus = TauGrid::parse("1,501");  // oadev's last term on 1001 points is at m = 500
  try {
    allan(Estimator::oadev, phase_dat(), 1.0, o);
    ADD_FAILURE() << "no InputError for tau = 501 s on 1001 points";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too few samples"), std::string::npos) << e.what();
  }
}

TEST(AllanEngine, SampleIntervalMustBePositive) {
  for (double tau0 : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()})
    input_error_key([&] { allan(Estimator::oadev, phase_dat(), tau0, {}); }, "tau0");
}

// tau0 scales tau and the deviation, nothing else: with the same phase samples,
// sigma(tau) for tau0 = 0.01 s is the tau0 = 1 s value divided by 0.01.
TEST(AllanEngine, SampleIntervalScalesTauAndDeviation) {
  const AllanCurve a = allan(Estimator::oadev, phase_dat(), 1.0, {});
  const AllanCurve b = allan(Estimator::oadev, phase_dat(), 0.01, {});
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t k = 0; k < a.points.size(); ++k) {
    EXPECT_DOUBLE_EQ(b.points[k].tau_s, 0.01 * a.points[k].tau_s);
    EXPECT_NEAR(b.points[k].deviation * 0.01, a.points[k].deviation, 1e-12 * a.points[k].deviation);
    EXPECT_EQ(b.points[k].alpha, a.points[k].alpha);
    EXPECT_EQ(b.points[k].edf, a.points[k].edf);
  }
}
