#pragma once
// The picture of a noise-coefficient fit: the Allan deviation with each point's
// confidence interval, the fitted total sqrt(sum of the fitted terms' AVAR), and each
// fitted term dashed, labelled with its value and conventional unit (and its interval
// when the method gives one). Drawn with gnuplot (see gnuplot.hpp), atomically.
#include <filesystem>
#include <span>
#include <string>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/plots/gnuplot.hpp"

namespace gyronoise::plots {

struct FitPlotOptions {
  std::string title;         ///< drawn as given (no enhanced-text markup); empty: none
  /// Rate unit of the y axis; default the Allan picture's (default_deviation_unit():
  /// deg/h, the conventional unit the coefficients are labelled in).
  units::Unit unit = default_deviation_unit();
  GnuplotOptions gnuplot{};
};

/// Draws `points` (SI: tau in s, deviation in rad/s, as analysis::fit_input gives them)
/// in options.unit and the fit `result` into `output`
/// (.png or .svg). Each point's bar is the chi-square interval at result.confidence for
/// the EDF the fit used (result.edf), so that curve files without intervals get them
/// too. Throws InputError if options.unit is not an angular rate, gnuplot fails or nothing
/// can be drawn.
void plot_fit(const std::filesystem::path& output, std::span<const analysis::AllanPoint> points,
              analysis::Estimator estimator, const analysis::FitResult& result,
              const FitPlotOptions& options = {});

}  // namespace gyronoise::plots
