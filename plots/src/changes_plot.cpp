#include "gyronoise/plots/changes_plot.hpp"

#include <algorithm>
#include <cmath>

#include "gyronoise/core/error.hpp"

namespace gyronoise::plots {
namespace {

constexpr const char* kSignalColour = "#9db7e0";
constexpr const char* kMethodColours[] = {"#c0392b", "#27ae60", "#8e44ad", "#d35400", "#16a085"};

const char* method_colour(std::size_t i) { return kMethodColours[i % std::size(kMethodColours)]; }

void check_picture(const std::filesystem::path& output, const ChangesPicture& p) {
  if (p.samples.empty()) throw InputError("nothing to draw: no samples", {.source = output.string()});
  if (!(std::isfinite(p.tau0) && p.tau0 > 0.0) || !std::isfinite(p.t0_s))
    throw InputError("the sample interval must be finite and > 0", {.source = output.string(), .key = "tau0"});
  for (double v : p.samples)
    if (!std::isfinite(v)) throw InputError("a sample to draw is not finite", {.source = output.string()});
}

/// (t, low, high) of `bins` equal bins of samples: the envelope, every spike kept.
std::vector<std::vector<double>> envelope(const ChangesPicture& p, std::size_t bins) {
  const std::size_t n = p.samples.size();
  bins = std::min(bins, n);
  std::vector<std::vector<double>> rows;
  rows.reserve(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    const std::size_t begin = b * n / bins, end = (b + 1) * n / bins;
    const auto first = p.samples.begin() + static_cast<std::ptrdiff_t>(begin);
    const auto [lo, hi] = std::minmax_element(first, p.samples.begin() + static_cast<std::ptrdiff_t>(end));
    const double t = p.t0_s + 0.5 * static_cast<double>(begin + end) * p.tau0;
    rows.push_back({t, *lo, *hi});
  }
  return rows;
}

void draw_edges(std::ostream& gp, const ChangesPicture& p) {
  int object = 0;
  for (std::size_t m = 0; m < p.methods.size(); ++m)
    for (const analysis::DetectedEdge& e : p.methods[m].edges) {
      gp << "set object " << ++object << " rect from " << e.ci_low_s << ", graph 0 to " << e.ci_high_s
         << ", graph 1 behind fillcolor rgb " << quote(method_colour(m)) << " fillstyle transparent solid 0.25 noborder\n";
      gp << "set arrow from " << e.time_s << ", graph 0 to " << e.time_s << ", graph 1 nohead front lw 1.5 lc rgb "
         << quote(method_colour(m)) << "\n";
    }
  for (double t : p.true_edges_s)
    gp << "set arrow from " << t << ", graph 0 to " << t << ", graph 1 nohead front dt 2 lw 1.5 lc rgb '#000000'\n";
}

}  // namespace

void plot_changes(const std::filesystem::path& output, const ChangesPicture& p, const GnuplotOptions& options) {
  check_picture(output, p);
  GnuplotImage image(output, options);
  std::ostream& gp = image.script();
  gp << "set grid\nset key top right box opaque noenhanced\nset title " << quote(p.title) << " noenhanced\n"
     << "set xlabel 'time [s]'\nset ylabel " << quote(p.y_label) << " noenhanced\n";
  const double t_end = p.t0_s + static_cast<double>(p.samples.size()) * p.tau0;
  gp << "set xrange [" << p.t0_s << ":" << t_end << "]\n";
  draw_edges(gp, p);
  gp << "plot '-' using 1:2:3 with filledcurves lc rgb " << quote(kSignalColour) << " title 'signal (min/max)'";
  // Key entries for the lines drawn as arrows: invisible curves of the same colour.
  for (std::size_t m = 0; m < p.methods.size(); ++m)
    gp << ", NaN with lines lw 1.5 lc rgb " << quote(method_colour(m))
       << " title " << quote(p.methods[m].name + ": edges, intervals shaded");
  if (!p.true_edges_s.empty()) gp << ", NaN with lines dt 2 lw 1.5 lc rgb '#000000' title 'true edges'";
  gp << "\n";
  image.send_rows(envelope(p, static_cast<std::size_t>(std::max(options.width_px, 100))));
  image.commit();
}

}  // namespace gyronoise::plots
