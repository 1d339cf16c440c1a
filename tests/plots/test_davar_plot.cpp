// The DAVAR pictures (plots/davar_plot.hpp) from a hand-built surface, trace, tracks and
// truth: each picture is drawn (a non-empty PNG), with windows of a changing length too,
// and bad options or an undrawable surface are refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/plots/davar_plot.hpp"

namespace {

namespace fs = std::filesystem;
using namespace gyronoise;

constexpr double kTau0 = 0.01;
constexpr double kBurstStart = 40.0, kBurstEnd = 70.0;

bool in_burst(double t) { return t >= kBurstStart && t < kBurstEnd; }

/// A white-noise-like surface (deviation ~ tau^-1/2, doubled in the burst) over windows
/// of `length(k)` samples every 100 samples of a 60,000-sample record.
template <class Length>
analysis::DavarSurface surface(Length length) {
  analysis::DavarSurface s;
  s.tau0_s = kTau0;
  s.first_point.push_back(0);
  std::vector<analysis::AllanPoint> points;
  for (long c = 1500; c < 58500; c += 100) {
    const long L = length(c);
    s.windows.push_back({.centre = c, .start = c - (L - 1) / 2, .length = L});
    const double level = in_burst(static_cast<double>(c) * kTau0) ? 2.0 : 1.0;
    for (long m = 1; m <= L / 3; m *= 2) {
      const double tau = static_cast<double>(m) * kTau0;
      const double dev = level * 0.3 / std::sqrt(tau);
      points.push_back({.tau_s = tau, .m = m, .n_terms = L - 2 * m + 1, .deviation = dev, .ci_low = 0.9 * dev,
                          .ci_high = 1.1 * dev, .edf = 100, .alpha = 0});
    }
    s.first_point.push_back(points.size());
  }
  return analysis::DavarSurface::from_points(s.estimator, s.windows, s.first_point, points, s.rate_unit, s.tau0_s);
}

analysis::CoefficientTracks tracks(const analysis::DavarSurface& s) {
  analysis::CoefficientTracks t;
  t.terms = {NoiseTerm::N, NoiseTerm::B, NoiseTerm::K};
  t.confidence = 0.95;
  for (std::size_t k = 0; k < s.windows.size(); ++k) {
    analysis::TrackPoint p;
    const double level = in_burst(static_cast<double>(s.windows[k].centre) * kTau0) ? 2.0 : 1.0;
    const double si[] = {0, level * units::arw_from_deg_per_sqrt_h(1.72), level * units::bias_from_deg_per_h(18.89),
                         level * units::rrw_from_deg_per_h_sqrt_h(102.28), 0};
    for (const NoiseTerm term : t.terms) {
      auto& e = p.terms[static_cast<std::size_t>(term)];
      e.term = term;
      e.fitted = true;
      e.value = si[static_cast<int>(term)] * (1.0 + 0.1 * std::sin(static_cast<double>(k)));
      e.resolved = term == NoiseTerm::N || (term == NoiseTerm::B && k % 3 == 0);
      e.ci_low = e.resolved ? 0.85 * e.value : 0.0;
      e.ci_high = e.resolved ? 1.15 * e.value : 4.0 * e.value;
    }
    p.ok = k != 5;  // one window that could not be fitted
    t.points.push_back(p);
  }
  return t;
}

simulator::Truth truth() {
  simulator::Truth t;
  t.sample_rate_hz = 100;
  t.duration_s = 600;
  simulator::AxisTruth axis;
  axis.name = "x";
  const auto segment = [](double a, double b, double level) {
    simulator::TruthSegment s;
    s.start_s = a;
    s.end_s = b;
    s.coefficients.N = level * units::arw_from_deg_per_sqrt_h(1.72);
    s.coefficients.B = level * units::bias_from_deg_per_h(18.89);
    s.coefficients.K = level * units::rrw_from_deg_per_h_sqrt_h(102.28);
    return s;
  };
  axis.segments = {segment(0, kBurstStart, 1), segment(kBurstStart, kBurstEnd, 2), segment(kBurstEnd, 600, 1)};
  t.axes.push_back(axis);
  t.bursts.push_back({.start_s = kBurstStart, .end_s = kBurstEnd, .frequency_hz = 60, .amplitude = 0.017});
  return t;
}

class DavarPlot : public ::testing::Test {
 protected:
  void SetUp() override {
    // GYRONOISE_DAVAR_PLOT_DIR keeps the pictures there, to look at them.
    const char* keep = std::getenv("GYRONOISE_DAVAR_PLOT_DIR");
    keep_ = keep != nullptr;
    dir_ = keep_ ? fs::path(keep) : fs::temp_directory_path() / ("gyronoise_davar_plot_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!keep_) fs::remove_all(dir_);
  }

  plots::DavarPicture picture(const analysis::DavarSurface& s, const analysis::CoefficientTracks* t) const {
    // Built in one initialisation: assigning short literals to its strings trips a GCC 12
    // -Wrestrict false positive.
    plots::DavarPicture p{.surface = &s, .deviation_unit = "deg/h", .index_name = "noise-ratio", .tracks = t,
                          .truth = &truth_, .truth_axis = "x", .title = "test record"};
    for (std::size_t k = 0; k < s.windows.size(); ++k) {
      p.times_s.push_back(static_cast<double>(s.windows[k].centre) * kTau0);
      p.index.push_back(in_burst(p.times_s.back()) ? 3.0 : 1.0 + 0.05 * std::sin(static_cast<double>(k)));
    }
    return p;
  }

  static bool is_png(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    char head[8] = {};
    in.read(head, 8);
    return in.gcount() == 8 && std::string(head + 1, 3) == "PNG" && fs::file_size(path) > 1000;
  }

  fs::path dir_;
  bool keep_ = false;
  simulator::Truth truth_ = truth();
};

TEST_F(DavarPlot, DrawsEveryPictureOfFixedWindows) {
  const auto s = surface([](long) { return 1001L; });
  const auto t = tracks(s);
  const auto p = picture(s, &t);
  plots::plot_davar_surface(dir_ / "surface.png", p);
  plots::plot_davar_heatmap(dir_ / "heatmap.png", p);
  plots::plot_davar_window(dir_ / "window.png", p);
  plots::plot_davar_tracks(dir_ / "tracks.png", p);
  for (const char* name : {"surface.png", "heatmap.png", "window.png", "tracks.png"})
    EXPECT_TRUE(is_png(dir_ / name)) << name;
}

TEST_F(DavarPlot, DrawsWindowsOfChangingLength) {
  // Shorter in the burst, as the PID law makes them: the tau grids differ per window.
  const auto s = surface([](long c) { return in_burst(static_cast<double>(c) * kTau0) ? 301L : 2001L + 2 * (c % 50); });
  const auto t = tracks(s);
  const auto p = picture(s, &t);
  plots::plot_davar_surface(dir_ / "surface_adaptive.png", p);
  plots::plot_davar_heatmap(dir_ / "heatmap_adaptive.png", p);
  plots::plot_davar_window(dir_ / "window_adaptive.png", p);
  for (const char* name : {"surface_adaptive.png", "heatmap_adaptive.png", "window_adaptive.png"})
    EXPECT_TRUE(is_png(dir_ / name)) << name;
}

TEST_F(DavarPlot, RefusesBadOptionsAndAnEmptySurface) {
  auto s = surface([](long) { return 1001L; });
  const auto p = picture(s, nullptr);
  plots::DavarPlotOptions o;
  o.max_times = 1;
  EXPECT_THROW(plots::plot_davar_heatmap(dir_ / "x.png", p, o), InputError);
  for (double& d : s.deviations) d = 0.0;  // nothing a log axis shows
  EXPECT_THROW(plots::plot_davar_surface(dir_ / "x.png", p), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

}  // namespace
