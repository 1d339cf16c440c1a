#pragma once
// The picture of `gyronoise changes` (docs/changes.md, "The changes command"): the rate
// signal against time (the min/max envelope of one bin per pixel column), each method's
// detected edges as solid vertical lines with their intervals shaded, and the true edges
// of a truth as dashed black lines. Drawn with gnuplot (plots/gnuplot.hpp), atomically.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "gyronoise/analysis/changes.hpp"
#include "gyronoise/plots/gnuplot.hpp"

namespace gyronoise::plots {

struct ChangesPicture {
  std::string title;
  std::string y_label;                ///< e.g. "rate [deg/s]"
  std::span<const double> samples;    ///< the rate samples, as drawn
  double tau0 = 1.0;                  ///< s
  double t0_s = 0.0;                  ///< time of samples[0], s
  struct Method {
    std::string name;
    std::vector<analysis::DetectedEdge> edges;
  };
  std::vector<Method> methods;
  std::vector<double> true_edges_s;   ///< empty without a truth
};

/// Draws the picture into `output` (.png or .svg). Throws InputError for an empty or
/// non-finite signal, a tau0 not > 0, when gnuplot fails or the file cannot be written.
void plot_changes(const std::filesystem::path& output, const ChangesPicture& picture,
                  const GnuplotOptions& options = {.width_px = 1200, .height_px = 500});

}  // namespace gyronoise::plots
