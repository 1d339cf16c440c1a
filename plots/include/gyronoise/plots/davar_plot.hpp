#pragma once
// Pictures of a dynamic Allan variance run (the seed paper's Figures 5, 6 and 7), drawn
// with gnuplot through plots/gnuplot.hpp, atomically, each axis labelled with its unit:
//  * plot_davar_surface: deviation over time and tau as a 3-D pm3d surface (log tau,
//    log deviation);
//  * plot_davar_heatmap: the same surface seen from above, a heat map of log deviation
//    over time (x) and log tau (y), each point a box reaching half way to its neighbours
//    (exact for windows of changing length, whose tau grids differ);
//  * plot_davar_window: the window length (left axis, samples) and the fluctuation index
//    (right axis) against time;
//  * plot_davar_tracks: one panel per coefficient, in its conventional unit: the resolved
//    windows' values with their interval band, the unresolved windows as their one-sided
//    upper bound only (grey open triangles), the truth's piecewise coefficient.
// With a truth, every picture against time shades the burst spans of the truth's axis.
// Pictures draw at most `max_times` analysis times (evenly thinned; inline data reaches
// gnuplot through a pipe it reads slowly), which is about one per pixel column.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/davar_tracks.hpp"
#include "gyronoise/plots/gnuplot.hpp"
#include "gyronoise/simulator/truth.hpp"

namespace gyronoise::plots {

/// What the pictures show; pointers are borrowed for the call.
struct DavarPicture {
  const analysis::DavarSurface* surface = nullptr;  ///< deviations in deviation_unit
  std::string deviation_unit;                       ///< e.g. "deg/h"
  std::vector<double> times_s;                      ///< analysis time of each window, s
  std::vector<double> index;                        ///< fluctuation index of each window
  std::string index_name;                           ///< e.g. "noise-ratio"
  const analysis::CoefficientTracks* tracks = nullptr;  ///< plot_davar_tracks only
  /// Optional truth: `truth_axis` names the axis of `truth` the record is (its
  /// piecewise coefficients and its bursts are drawn).
  const simulator::Truth* truth = nullptr;
  std::string truth_axis;
  std::string title;                                ///< drawn as given (noenhanced)
};

struct DavarPlotOptions {
  GnuplotOptions gnuplot{.width_px = 1100, .height_px = 650};
  std::size_t max_times = 800;  ///< analysis times drawn at most, >= 2
  /// Throws InputError naming the field when out of range.
  void validate() const;
};

/// Each throws InputError for bad options, when gnuplot fails, or when the file cannot
/// be written. Preconditions: surface non-empty; times_s and index one per window;
/// tracks one point per window (plot_davar_tracks).
void plot_davar_surface(const std::filesystem::path& output, const DavarPicture& picture,
                        const DavarPlotOptions& options = {});
void plot_davar_heatmap(const std::filesystem::path& output, const DavarPicture& picture,
                        const DavarPlotOptions& options = {});
void plot_davar_window(const std::filesystem::path& output, const DavarPicture& picture,
                       const DavarPlotOptions& options = {});
void plot_davar_tracks(const std::filesystem::path& output, const DavarPicture& picture,
                       const DavarPlotOptions& options = {});

}  // namespace gyronoise::plots
