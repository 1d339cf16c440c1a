#pragma once
// Log-log plot of Allan-family deviations against tau, with the confidence interval of
// every point as a bar, one curve per estimator, drawn with gnuplot (see gnuplot.hpp).
#include <filesystem>
#include <span>
#include <string>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/plots/gnuplot.hpp"

namespace gyronoise::plots {

struct AllanPlotOptions {
  std::string title;         ///< drawn as given (no enhanced-text markup); empty: none
  /// Rate unit of the y axis; TDEV goes to the angle unit it integrates to (deg/h ->
  /// deg). Default the fit picture's (default_deviation_unit(): deg/h). A curve of
  /// dimensionless data (unit 1) is drawn in its own unit.
  units::Unit rate_unit = default_deviation_unit();
  GnuplotOptions gnuplot{};  ///< picture size, font, gnuplot program
};

/// Draws the curves (each with its unit, analysis::AllanCurve::rate_unit) into `output`
/// (.png or .svg), atomically.
/// x: averaging time tau in s; y: deviation in options.rate_unit, labelled with the
/// unit(s); each curve is a line through its points with [ci_low, ci_high] bars. Points
/// that cannot appear on a log axis (deviation or ci_low not > 0, e.g. a constant
/// record) are left out. Throws InputError if a curve's unit is unknown, if no curve
/// has a drawable point, or if gnuplot fails.
void plot_allan(const std::filesystem::path& output, std::span<const analysis::AllanCurve> curves,
                const AllanPlotOptions& options = {});

}  // namespace gyronoise::plots
