// The DAVAR engine (analysis/davar.hpp, docs/davar.md): window placement and its errors,
// the fast engine against the per-window reference (1e-12 relative on every point), a
// whole-record window against allan(), precision on large offsets and on 10^7 samples,
// bit-identity across thread counts, and the intervals' coverage on a stationary record.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/noise_id.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "noise_support.hpp"

namespace gyronoise::analysis {
namespace {

const units::Unit& rad_s() { return units::find_unit("rad/s"); }

/// The key of the InputError `f` throws ("" if it throws none).
std::string error_key(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.context().key;
  }
  return "";
}

/// Phase of white rate noise (unit variance per sample) plus a random walk of rate, so
/// that the noise identification meets more than one noise type; with a rate bias and a
/// ramp (rate units per sample) on request. Generated in one pass (10^7 samples: only
/// the phase is held).
std::vector<double> mixed_phase(long n, unsigned seed, double bias = 0.0, double ramp = 0.0) {
  test::Rng rng(seed);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x(static_cast<std::size_t>(n) + 1, 0.0);
  double walk = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double white = normal(rng);
    walk += 0.01 * normal(rng);
    x[i + 1] = x[i] + bias + ramp * static_cast<double>(i) + white + walk;
  }
  return x;
}

double relative(double a, double b) {
  const double scale = std::max(std::fabs(a), std::fabs(b));
  return scale == 0.0 ? 0.0 : std::fabs(a - b) / scale;
}

/// Every point of two surfaces: identical layout, factors, term counts and noise types;
/// deviation, interval and EDF within `tolerance` relative.
void expect_same_surface(const DavarSurface& fast, const DavarSurface& ref, double tolerance) {
  ASSERT_EQ(fast.windows, ref.windows);
  ASSERT_EQ(fast.first_point, ref.first_point);
  const std::vector<AllanPoint> fast_points = fast.all_points(), ref_points = ref.all_points();
  ASSERT_EQ(fast_points.size(), ref_points.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < fast_points.size(); ++i) {
    const AllanPoint& f = fast_points[i];
    const AllanPoint& r = ref_points[i];
    ASSERT_EQ(f.m, r.m) << i;
    ASSERT_EQ(f.n_terms, r.n_terms) << i;
    ASSERT_EQ(f.alpha, r.alpha) << i;
    ASSERT_EQ(f.tau_s, r.tau_s) << i;
    for (const auto& [a, b] : {std::pair{f.deviation, r.deviation}, std::pair{f.ci_low, r.ci_low},
                               std::pair{f.ci_high, r.ci_high}, std::pair{f.edf, r.edf}}) {
      worst = std::max(worst, relative(a, b));
      ASSERT_LE(relative(a, b), tolerance) << "point " << i << " m " << f.m << ": " << a << " vs " << b;
    }
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3e", worst);
  ::testing::Test::RecordProperty("worst_relative", text);
}

// ---- windows and their placement ---------------------------------------------------

TEST(DavarWindows, InsideStartsAtHalfAndStopsWhereTheWindowFits) {
  const auto w = fixed_windows(100, 11, 3, WindowPlacement::inside);
  ASSERT_FALSE(w.empty());
  EXPECT_EQ(w.front(), (DavarWindow{.centre = 5, .start = 0, .length = 11}));
  // Centres 5, 8, ..., 92: the next, 95, is past the last that fits, 100 - 1 - 5 = 94.
  EXPECT_EQ(w.back(), (DavarWindow{.centre = 92, .start = 87, .length = 11}));
  EXPECT_EQ(w.size(), 30u);
  for (const auto& x : w) {
    EXPECT_EQ(x.start, x.centre - 5);
    EXPECT_LE(x.start + x.length, 100);
  }
  const auto all = fixed_windows(100, 11, 1, WindowPlacement::inside);
  EXPECT_EQ(all.back().centre, 94);  // N - 1 - (L - 1) / 2
  EXPECT_EQ(all.back().start + all.back().length, 100);
  EXPECT_EQ(all.size(), 90u);
}

TEST(DavarWindows, ShiftedCoversEverySampleAndMovesEndWindowsInwards) {
  const auto w = fixed_windows(100, 11, 1, WindowPlacement::shifted);
  ASSERT_EQ(w.size(), 100u);
  EXPECT_EQ(w[0], (DavarWindow{.centre = 0, .start = 0, .length = 11}));
  EXPECT_EQ(w[5], (DavarWindow{.centre = 5, .start = 0, .length = 11}));
  EXPECT_EQ(w[6], (DavarWindow{.centre = 6, .start = 1, .length = 11}));
  EXPECT_EQ(w[94], (DavarWindow{.centre = 94, .start = 89, .length = 11}));
  EXPECT_EQ(w[99], (DavarWindow{.centre = 99, .start = 89, .length = 11}));
  const auto stepped = fixed_windows(100, 11, 7, WindowPlacement::shifted);
  EXPECT_EQ(stepped.back().centre, 98);
  EXPECT_EQ(stepped.back().start, 89);
  // A window as long as the record: one start for every centre.
  for (const auto& x : fixed_windows(101, 101, 10, WindowPlacement::shifted)) EXPECT_EQ(x.start, 0);
  EXPECT_EQ(fixed_windows(101, 101, 10, WindowPlacement::inside).size(), 1u);
}

TEST(DavarWindows, PlaceWindowMatchesFixedWindows) {
  for (auto placement : {WindowPlacement::inside, WindowPlacement::shifted})
    for (const auto& x : fixed_windows(500, 31, 13, placement))
      EXPECT_EQ(place_window(500, x.centre, 31, placement), x);
  EXPECT_THROW(place_window(100, 2, 11, WindowPlacement::inside), std::logic_error);
}

TEST(DavarWindows, RefusesBadWindowsAndSteps) {
  const auto inside = WindowPlacement::inside;
  EXPECT_EQ(error_key([&] { fixed_windows(100, 10, 1, inside); }), "window");   // even
  EXPECT_EQ(error_key([&] { fixed_windows(100, 3, 1, inside); }), "window");    // < 5
  EXPECT_EQ(error_key([&] { fixed_windows(100, 101, 1, inside); }), "window");  // > record
  EXPECT_EQ(error_key([&] { fixed_windows(100, 11, 0, inside); }), "step");
  EXPECT_EQ(error_key([&] { fixed_windows(100, 11, -3, inside); }), "step");
  EXPECT_NO_THROW(fixed_windows(100, 5, 1, inside));
  EXPECT_NO_THROW(fixed_windows(100, 99, 1, inside));
  EXPECT_EQ(parse_window_placement(" Shifted "), WindowPlacement::shifted);
  EXPECT_EQ(name(parse_window_placement("inside")), "inside");
  EXPECT_EQ(error_key([] { parse_window_placement("centre"); }), "placement");
}

TEST(DavarWindows, RefusesOptionsAllanWouldNotTake) {
  const auto x = mixed_phase(400, 1);
  const auto w = fixed_windows(400, 61, 10, WindowPlacement::inside);
  DavarOptions per_tau;
  per_tau.noise.mode = NoiseIdPolicy::Mode::per_tau;
  EXPECT_EQ(error_key([&] { davar(x, 1.0, rad_s(), w, per_tau); }), "noise");
  DavarOptions mdev{.estimator = Estimator::mdev};
  EXPECT_EQ(error_key([&] { davar(x, 1.0, rad_s(), w, mdev); }), "estimator");
  // A listed tau must fit the shortest window: m <= floor(61 / 3) = 20.
  DavarOptions listed{.taus = TauGrid::parse("1,20")};
  EXPECT_NO_THROW(davar(x, 1.0, rad_s(), w, listed));
  listed.taus = TauGrid::parse("1,21");
  EXPECT_EQ(error_key([&] { davar(x, 1.0, rad_s(), w, listed); }), "taus");
  EXPECT_EQ(error_key([&] { davar_reference(x, 1.0, rad_s(), w, listed); }), "taus");
  try {
    davar(x, 1.0, rad_s(), w, listed);
  } catch (const InputError& e) {
    EXPECT_NE(e.rule().find("61 samples"), std::string::npos) << e.rule();
    EXPECT_EQ(e.context().value, "21");
  }
  listed.taus = TauGrid::parse("1.5");
  EXPECT_EQ(error_key([&] { davar(x, 1.0, rad_s(), w, listed); }), "taus");
  DavarOptions fixed_alpha;
  fixed_alpha.noise = {.mode = NoiseIdPolicy::Mode::fixed, .alpha = -3};  // oadev: [-2, 2]
  EXPECT_EQ(error_key([&] { davar(x, 1.0, rad_s(), w, fixed_alpha); }), "noise.alpha");
  EXPECT_EQ(error_key([&] { davar(x, 0.0, rad_s(), w, {}); }), "tau0");
  EXPECT_EQ(error_key([&] { davar(x, 1.0, rad_s(), w, {.confidence = 1.0}); }), "confidence");
  EXPECT_EQ(error_key([&] { davar(x, 1.0, rad_s(), w, {.threads = 0}); }), "threads");
}

// ---- the grid of a window ------------------------------------------------------------

TEST(DavarEngine, GeneratedGridStopsAtAThirdOfEachWindow) {
  const auto x = mixed_phase(3000, 2);
  std::vector<DavarWindow> w{place_window(3000, 1500, 2999, WindowPlacement::inside),
                             place_window(3000, 100, 95, WindowPlacement::inside),
                             place_window(3000, 200, 5, WindowPlacement::inside)};
  const DavarSurface s = davar(x, 0.5, rad_s(), w, {});
  ASSERT_EQ(s.first_point.size(), 4u);
  auto ms_of = [&](std::size_t k) {
    std::vector<long> ms;
    for (const auto& p : s.window_points(k)) ms.push_back(p.m);
    return ms;
  };
  EXPECT_EQ(ms_of(0), (std::vector<long>{1, 2, 4, 8, 16, 32, 64, 128, 256, 512}));  // <= 999
  EXPECT_EQ(ms_of(1), (std::vector<long>{1, 2, 4, 8, 16}));  // <= 31
  EXPECT_EQ(ms_of(2), (std::vector<long>{1}));      // <= 1
  const AllanCurve c = s.curve(1);
  EXPECT_EQ(c.n_phase_points, 96);
  EXPECT_EQ(c.tau0_s, 0.5);
  EXPECT_EQ(c.points.back().tau_s, 8.0);
  EXPECT_EQ(c.points.back().n_terms, 96 - 32);  // oadev: N - 2m
  EXPECT_EQ(s.size(), 10u + 5u + 1u);
}

// ---- the fast engine against the reference ----------------------------------------

/// Random windows (odd lengths in [2 min_half + 1, 601], random centres, shifted placement).
std::vector<DavarWindow> random_windows(long n, int count, unsigned seed, long min_half = 2) {
  boost::random::mt19937 gen(seed);
  boost::random::uniform_int_distribution<long> half(min_half, 300), centre(0, n - 1);
  std::vector<DavarWindow> w;
  for (int k = 0; k < count; ++k)
    w.push_back(place_window(n, centre(gen), 2 * half(gen) + 1, WindowPlacement::shifted));
  return w;
}

TEST(DavarEngine, FastEqualsReferenceOnRandomWindowsLengthsAndGrids) {
  const long n = 5000;
  const auto x = mixed_phase(n, 3);
  // Lengths 61 to 601, so that the listed taus (m <= 20) fit the shortest.
  const auto windows = random_windows(n, 150, 4, 30);
  int case_no = 0;
  for (Estimator e : {Estimator::oadev, Estimator::ohdev})
    for (const char* grid : {"octave", "decade", "all", "log:5", "0.01,0.03,0.07,0.2"})
      for (auto mode : {NoiseIdPolicy::Mode::automatic, NoiseIdPolicy::Mode::stable32,
                        NoiseIdPolicy::Mode::fixed}) {
        SCOPED_TRACE(std::string(name(e)) + " " + grid + " case " + std::to_string(case_no++));
        DavarOptions o{.estimator = e, .taus = TauGrid::parse(grid), .confidence = 0.9};
        o.noise = {.mode = mode, .alpha = -1};
        expect_same_surface(davar(x, 0.01, rad_s(), windows, o),
                            davar_reference(x, 0.01, rad_s(), windows, o), 1e-12);
      }
}

TEST(DavarEngine, StepOneFixedWindowsEqualReference) {
  const long n = 4000;
  const auto x = mixed_phase(n, 5);
  for (auto placement : {WindowPlacement::inside, WindowPlacement::shifted}) {
    const auto w = fixed_windows(n, 301, 1, placement);
    DavarOptions o;
    expect_same_surface(davar(x, 0.01, rad_s(), w, o), davar_reference(x, 0.01, rad_s(), w, o),
                        1e-12);
  }
}

TEST(DavarEngine, ThreadCountDoesNotChangeABit) {
  const long n = 6000;
  const auto x = mixed_phase(n, 6);
  const auto windows = random_windows(n, 300, 7);
  for (Estimator e : {Estimator::oadev, Estimator::ohdev}) {
    DavarOptions one{.estimator = e, .taus = TauGrid::parse("all")};
    DavarOptions two = one;
    two.threads = 2;
    DavarOptions seven = one;
    seven.threads = 7;
    const DavarSurface a = davar(x, 0.01, rad_s(), windows, one);
    for (const DavarOptions* o : {&two, &seven}) {
      const DavarSurface b = davar(x, 0.01, rad_s(), windows, *o);
      const std::vector<AllanPoint> a_points = a.all_points(), b_points = b.all_points();
      ASSERT_EQ(a_points.size(), b_points.size());
      for (std::size_t i = 0; i < a_points.size(); ++i) {
        const AllanPoint& p = a_points[i];
        const AllanPoint& q = b_points[i];
        EXPECT_TRUE(p.m == q.m && p.n_terms == q.n_terms && p.alpha == q.alpha &&
                    std::memcmp(&p.deviation, &q.deviation, sizeof(double)) == 0 &&
                    std::memcmp(&p.ci_low, &q.ci_low, sizeof(double)) == 0 &&
                    std::memcmp(&p.ci_high, &q.ci_high, sizeof(double)) == 0 &&
                    std::memcmp(&p.edf, &q.edf, sizeof(double)) == 0)
            << i;
      }
    }
  }
}

TEST(DavarEngine, WholeRecordWindowEqualsAllanPointForPoint) {
  const long n = 2001;
  const auto x = mixed_phase(n, 8);
  const auto w = fixed_windows(n, n, 1, WindowPlacement::inside);
  ASSERT_EQ(w.size(), 1u);
  for (Estimator e : {Estimator::oadev, Estimator::ohdev}) {
    // allan()'s own octave grid (to floor((N - 2) / 4) = 500) as the DAVAR list.
    const AllanCurve octave = allan(e, x, 0.1, rad_s(), AllanOptions{});
    std::string list;
    for (const auto& p : octave.points) {
      if (!list.empty()) list += ',';
      list += std::to_string(p.tau_s);
    }
    const DavarOptions o{.estimator = e, .taus = TauGrid::parse(list)};
    const AllanCurve c = davar(x, 0.1, rad_s(), w, o).curve(0);
    ASSERT_EQ(c.points.size(), octave.points.size());
    EXPECT_EQ(c.n_phase_points, octave.n_phase_points);
    for (std::size_t j = 0; j < c.points.size(); ++j) {
      const AllanPoint& a = octave.points[j];
      const AllanPoint& d = c.points[j];
      EXPECT_EQ(d.m, a.m);
      EXPECT_EQ(d.n_terms, a.n_terms);
      EXPECT_EQ(d.alpha, a.alpha);
      EXPECT_LE(relative(d.deviation, a.deviation), 1e-12) << j;
      EXPECT_LE(relative(d.ci_low, a.ci_low), 1e-12) << j;
      EXPECT_LE(relative(d.ci_high, a.ci_high), 1e-12) << j;
      EXPECT_EQ(d.edf, a.edf);
    }
  }
}

TEST(DavarEngine, NonFinitePhaseIsAnInputErrorAndNoWindowsAnEmptySurface) {
  auto x = mixed_phase(2000, 12);
  const auto w = fixed_windows(2000, 101, 50, WindowPlacement::inside);
  const DavarOptions fixed_alpha{.noise = {.mode = NoiseIdPolicy::Mode::fixed, .alpha = 0}};
  x[1500] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_key([&] { davar(x, 0.01, rad_s(), w, fixed_alpha); }), "phase data");
  EXPECT_THROW(davar_reference(x, 0.01, rad_s(), w, fixed_alpha), InputError);
  const DavarSurface empty = davar(x, 0.01, rad_s(), {}, {});
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_TRUE(empty.deviations.empty());
  EXPECT_EQ(empty.first_point, (std::vector<std::size_t>{0}));
}

/// Lowers this process's address-space limit to its current size plus `room` for the
/// guard's lifetime (available_memory() then reports about `room`).
class AddressSpaceLimit {
 public:
  explicit AddressSpaceLimit(std::uint64_t room) {
    getrlimit(RLIMIT_AS, &old_);
    std::ifstream status("/proc/self/status");
    std::string line;
    std::uint64_t vm_kib = 0;
    while (std::getline(status, line))
      if (line.rfind("VmSize:", 0) == 0) vm_kib = std::stoull(line.substr(7));
    rlimit lower = old_;
    lower.rlim_cur = vm_kib * 1024 + room;
    ok_ = vm_kib > 0 && setrlimit(RLIMIT_AS, &lower) == 0;
  }
  ~AddressSpaceLimit() { setrlimit(RLIMIT_AS, &old_); }
  AddressSpaceLimit(const AddressSpaceLimit&) = delete;
  AddressSpaceLimit& operator=(const AddressSpaceLimit&) = delete;
  bool ok() const { return ok_; }

 private:
  rlimit old_{};
  bool ok_ = false;
};

// 2e6 windows x 5 taus = 1e7 points need ~0.9 GB: refused by name before any is taken.
TEST(DavarEngine, SurfaceBeyondTheMemoryAvailableIsAnInputError) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "the sanitizers reserve address space far beyond any such limit";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
  GTEST_SKIP() << "the sanitizers reserve address space far beyond any such limit";
#endif
#endif
  const long n = 2'000'000;
  std::vector<double> x(static_cast<std::size_t>(n) + 1);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i % 7);
  const auto w = fixed_windows(n, 61, 1, WindowPlacement::inside);
  const DavarOptions o{.noise = {.mode = NoiseIdPolicy::Mode::fixed, .alpha = 0}};
  std::string key;
  {
    const AddressSpaceLimit limit(std::uint64_t{256} << 20);
    ASSERT_TRUE(limit.ok());
    key = error_key([&] { davar(x, 0.01, rad_s(), w, o); });
  }
  EXPECT_EQ(key, "step");
}

// ---- precision -------------------------------------------------------------------------

// A rate bias 1e4 times the noise and a ramp: the phase grows to ~1e10 while the second
// differences stay ~1, and the prefix sums run far beyond any window's sum. Both engines
// form the same differences of the same phase values (identical terms); the test checks
// that the differenced double-double prefix sums lose nothing more.
TEST(DavarPrecision, LargeBiasAndDriftStayWithin1e12) {
  const long n = 200'000;
  const auto x = mixed_phase(n, 9, 1e4, 1e-3);
  std::vector<DavarWindow> w = random_windows(n, 40, 10);
  w.push_back(place_window(n, n - 3, 5, WindowPlacement::shifted));  // the largest prefix
  for (Estimator e : {Estimator::oadev, Estimator::ohdev}) {
    const DavarOptions o{.estimator = e, .taus = TauGrid::parse("all")};
    expect_same_surface(davar(x, 0.01, rad_s(), w, o), davar_reference(x, 0.01, rad_s(), w, o),
                        1e-12);
  }
}

// 10^7 samples, windows at the far end where the running sum is 10^4 (L = 1001) to 10^6
// (L = 7) times the window's sum, so that the difference of two readings cancels that
// much: with a plain double running sum this test fails (1.2e-12 to 1.6e-12 measured,
// docs/davar.md "Why double-double"); with the double-double one the worst point is 8e-16.
TEST(DavarPrecision, TenMillionSamplesFastEqualsReference) {
  const long n = 10'000'000;
  const auto x = mixed_phase(n, 11, 50.0, 0.0);
  const std::vector<DavarWindow> w{
      place_window(n, 30'000, 60'001, WindowPlacement::inside),
      place_window(n, n / 2, 60'001, WindowPlacement::inside),
      place_window(n, n - 30'001, 60'001, WindowPlacement::inside),
      place_window(n, n - 600, 1'001, WindowPlacement::inside),
      place_window(n, n - 4, 7, WindowPlacement::inside)};
  for (Estimator e : {Estimator::oadev, Estimator::ohdev}) {
    const DavarOptions o{.estimator = e, .threads = 2};
    expect_same_surface(davar(x, 0.01, rad_s(), w, o), davar_reference(x, 0.01, rad_s(), w, o),
                        1e-12);
  }
}

// ---- statistics ------------------------------------------------------------------------

// White FM (unit-variance rate samples, tau0 = 1): the true OADEV is 1/sqrt(m) at every m,
// and windows that do not overlap share no rate sample, so they are independent. Each
// window's 68.3 % interval should then cover the truth with probability 0.683: over n
// independent windows the count is binomial, sd sqrt(0.683 x 0.317 / n); with 60 records
// of 2^15 samples and L = 1001 (step L, 32 windows each) n = 1920 per tau and 4 sd = 0.042.
struct Coverage {
  long m = 0;
  long covered = 0;
  long total = 0;
  double rate() const { return static_cast<double>(covered) / static_cast<double>(total); }
  double sd() const { return std::sqrt(0.683 * 0.317 / static_cast<double>(total)); }
};

std::vector<Coverage> white_fm_coverage(const NoiseIdPolicy& noise) {
  const long n = 1 << 15;
  const long length = 1001;
  std::vector<Coverage> out;
  for (unsigned trial = 0; trial < 60; ++trial) {
    test::Rng rng(1000 + trial);
    const auto x = test::integrate(test::white(n, rng));
    const auto w = fixed_windows(n, length, length, WindowPlacement::inside);
    DavarOptions o;
    o.noise = noise;
    const DavarSurface s = davar(x, 1.0, rad_s(), w, o);
    for (std::size_t k = 0; k < w.size(); ++k) {
      const auto pts = s.window_points(k);
      out.resize(std::max(out.size(), pts.size()));
      for (std::size_t j = 0; j < pts.size(); ++j) {
        const double truth = 1.0 / std::sqrt(static_cast<double>(pts[j].m));
        out[j].m = pts[j].m;
        out[j].covered += pts[j].ci_low <= truth && truth <= pts[j].ci_high;
        ++out[j].total;
      }
    }
  }
  for (const Coverage& c : out)
    ::testing::Test::RecordProperty("coverage_m" + std::to_string(c.m), std::to_string(c.rate()));
  return out;
}

// The noise type given (white FM, alpha = 0): the EDF is exact for this model
// (sampled_phase, tests/analysis/test_edf.cpp), so the tolerance is the binomial one up to
// Stable32's stop, m <= floor((L - 1) / 4) = 250. Beyond it, where the seed's floor(L / 3)
// still computes (m = 256 here, EDF 3.9), the chi-square law is too coarse a picture of an
// estimate of under four averages: its intervals over-cover (0.745 observed), never under.
TEST(DavarStatistics, StationaryWhiteFmCoveredAtTheNominalRateGivenItsNoiseType) {
  const long stable32_stop = max_averaging_factor(Estimator::oadev, 1002);
  for (const Coverage& c : white_fm_coverage({.mode = NoiseIdPolicy::Mode::fixed, .alpha = 0})) {
    if (c.m <= stable32_stop)
      EXPECT_NEAR(c.rate(), 0.683, 4.0 * c.sd()) << "m = " << c.m << ", " << c.total << " windows";
    else
      EXPECT_GE(c.rate(), 0.683 - 4.0 * c.sd()) << "m = " << c.m;
  }
}

// The noise type identified per window as allan() does: where a window holds at least
// kTrustedAverages tau-averages (m <= 7 at L = 1001) the reading is the lag-1 one and the
// coverage nominal; beyond, the carried alpha can only be lower (noise_id.hpp), i.e. the
// EDF smaller and the interval wider, never narrower: observed 0.75 at m = 256 (3 averages).
TEST(DavarStatistics, StationaryWhiteFmNeverUnderCoveredWithIdentifiedNoise) {
  for (const Coverage& c : white_fm_coverage({})) {
    EXPECT_GE(c.rate(), 0.683 - 4.0 * c.sd()) << "m = " << c.m;
    if (1000 / c.m >= kTrustedAverages) {
      EXPECT_NEAR(c.rate(), 0.683, 4.0 * c.sd()) << "m = " << c.m;
    }
  }
}

}  // namespace
}  // namespace gyronoise::analysis
