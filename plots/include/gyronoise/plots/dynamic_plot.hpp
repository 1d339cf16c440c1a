#pragma once
// Pictures of a dynamic validation study (docs/dynamic-validation.md): DAVAR traces
// against time with the detected and reference edges, a coefficient track with its
// truth, and histograms of edge errors per method. Plain data in (the caller converts
// units), one image file out (gnuplot.hpp's rules).
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "gyronoise/plots/gnuplot.hpp"

namespace gyronoise::plots {

/// One curve against time (s), with the times of its detected edges.
struct TimeCurve {
  std::string title;
  std::vector<double> time_s;
  std::vector<double> value;
  std::vector<double> edges_s;  ///< drawn as short marks at the curve's level
};

/// Curves against time on a log y axis, reference edges as vertical dashed lines,
/// and (when given) a step line of `truth` (time_s, value pairs: each value holds from its
/// time to the next). Throws InputError for an empty curve or a value <= 0.
void plot_time_curves(const std::filesystem::path& output, std::span<const TimeCurve> curves,
                      std::span<const double> reference_edges_s, const std::string& y_label,
                      const TimeCurve* truth = nullptr, const GnuplotOptions& options = {});

/// Histograms (bin width bin_s) of edge errors, one per method, overlaid.
struct ErrorSample {
  std::string title;
  std::vector<double> errors_s;
};
void plot_error_histograms(const std::filesystem::path& output, std::span<const ErrorSample> samples, double bin_s,
                           const GnuplotOptions& options = {});

}  // namespace gyronoise::plots
