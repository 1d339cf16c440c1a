#include "gyronoise/plots/davar_plot.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::plots {
namespace {

using Rows = std::vector<std::vector<double>>;

constexpr const char* kBurstColour = "#f4b183";  // as the signal picture's bursts
constexpr const char* kLineColour = "#1f4e9a";
constexpr const char* kBandColour = "#b9cde8";
constexpr const char* kIndexColour = "#d95f02";
constexpr const char* kBoundColour = "#8c8c8c";
constexpr const char* kTruthColour = "#000000";
// A perceptually ordered palette (viridis' anchors), readable in grey as well.
constexpr const char* kPalette =
    "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n";


void check(const DavarPicture& p) {
  GYRONOISE_EXPECTS(p.surface != nullptr && !p.surface->windows.empty());
  GYRONOISE_EXPECTS(p.times_s.size() == p.surface->windows.size());
  GYRONOISE_EXPECTS(p.index.size() == p.surface->windows.size());
  GYRONOISE_EXPECTS(p.surface->first_point.size() == p.surface->windows.size() + 1);
}

/// The windows drawn: all of them, or `max_times` evenly spread, first and last kept.
std::vector<std::size_t> drawn_windows(std::size_t count, std::size_t max_times) {
  std::vector<std::size_t> k;
  if (count <= max_times) {
    for (std::size_t i = 0; i < count; ++i) k.push_back(i);
    return k;
  }
  for (std::size_t j = 0; j < max_times; ++j) k.push_back(j * (count - 1) / (max_times - 1));
  return k;
}

/// The truth's bursts on the picture's axis (every axis when a burst names none, as the
/// signal picture reads them).
std::vector<const simulator::TruthBurst*> bursts_of(const DavarPicture& p) {
  std::vector<const simulator::TruthBurst*> out;
  if (p.truth == nullptr) return out;
  for (const auto& b : p.truth->bursts)
    if (b.axes.empty() || std::find(b.axes.begin(), b.axes.end(), p.truth_axis) != b.axes.end()) out.push_back(&b);
  return out;
}

const simulator::AxisTruth* truth_axis(const DavarPicture& p) {
  if (p.truth == nullptr) return nullptr;
  for (const auto& a : p.truth->axes)
    if (a.name == p.truth_axis) return &a;
  return nullptr;
}

/// Shaded burst spans behind a 2-D plot, and whether there were any (for the key).
bool shade_bursts(std::ostream& gp, const DavarPicture& p) {
  gp << "unset object\n";
  int object = 0;
  for (const auto* b : bursts_of(p))
    gp << "set object " << ++object << " rect from " << b->start_s << ", graph 0 to " << b->end_s
       << ", graph 1 behind fillcolor rgb " << quote(kBurstColour) << " fillstyle solid 0.45 noborder\n";
  return object > 0;
}

std::string burst_key_entry() {
  return ", keyentry with boxes fillstyle solid 0.45 noborder fillcolor rgb " + quote(kBurstColour) +
         " title \"vibration burst (truth)\"";
}

void write_title(std::ostream& gp, const DavarPicture& p, const std::string& what) {
  gp << "set title " << quote(p.title.empty() ? what : p.title + ": " + what) << " noenhanced\n";
}

void write_time_range(std::ostream& gp, const DavarPicture& p) {
  const double first = p.times_s.front(), last = p.times_s.back();
  if (last > first) gp << "set xrange [" << first << ":" << last << "]\n";
  gp << "set xlabel \"analysis time t [s]\"\n";
}

std::string deviation_label(const DavarPicture& p) {
  return text::upper(analysis::name(p.surface->estimator)) + " [" + p.deviation_unit + "]";
}

// -------- surface and heat map

/// Scans of (t, tau, deviation), one per drawn window, separated by blank lines (pm3d).
Rows surface_scans(const DavarPicture& p, const DavarPlotOptions& o) {
  Rows rows;
  for (const std::size_t k : drawn_windows(p.times_s.size(), o.max_times)) {
    if (!rows.empty()) rows.push_back({});
    for (const auto& pt : p.surface->window_points(k))
      if (pt.deviation > 0) rows.push_back({p.times_s[k], pt.tau_s, pt.deviation});
  }
  return rows;
}

/// Half way (geometrically for tau) to the neighbours, mirrored at the ends.
std::pair<double, double> time_edges(const std::vector<double>& t, const std::vector<std::size_t>& k, std::size_t j) {
  const double here = t[k[j]];
  if (k.size() == 1) return {here - 0.5, here + 0.5};
  const double before = j > 0 ? t[k[j - 1]] : here - (t[k[1]] - here);
  const double after = j + 1 < k.size() ? t[k[j + 1]] : here + (here - t[k[j - 1]]);
  return {0.5 * (before + here), 0.5 * (here + after)};
}

Rows heatmap_boxes(const DavarPicture& p, const DavarPlotOptions& o) {
  Rows rows;
  const std::vector<std::size_t> drawn = drawn_windows(p.times_s.size(), o.max_times);
  for (std::size_t j = 0; j < drawn.size(); ++j) {
    const auto [t_low, t_high] = time_edges(p.times_s, drawn, j);
    const auto pts = p.surface->window_points(drawn[j]);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!(pts[i].deviation > 0)) continue;
      const double tau = pts[i].tau_s;
      const double ratio_below = i > 0 ? tau / pts[i - 1].tau_s : (pts.size() > 1 ? pts[1].tau_s / tau : 2.0);
      const double ratio_above = i + 1 < pts.size() ? pts[i + 1].tau_s / tau : ratio_below;
      // A box about one pixel wide is blended with the background at its antialiased
      // edges (pale stripes): each reaches over its right neighbour, which paints over it.
      const double t_reach = j + 1 < drawn.size() ? t_high + (t_high - t_low) : t_high;
      rows.push_back({p.times_s[drawn[j]], tau, t_low, t_reach, tau / std::sqrt(ratio_below),
                      tau * std::sqrt(ratio_above), pts[i].deviation});
    }
  }
  return rows;
}

void require_drawable(const Rows& rows, const std::filesystem::path& output) {
  for (const auto& r : rows)
    if (!r.empty()) return;
  throw InputError("nothing to draw: no window has a positive deviation (is the record constant?)",
                   {.source = output.string()});
}

// -------- tracks

struct TrackRows {
  Rows band;     ///< t, ci_low, ci_high, value of resolved windows; blank line between runs
  Rows bounds;   ///< t, upper bound of unresolved windows
  Rows truth;    ///< the truth's piecewise coefficient (t, value), steps
  double top = 0;  ///< the largest resolved ci_high or truth value (0: none)
};

const analysis::TermEstimate& estimate(const analysis::TrackPoint& p, NoiseTerm t) {
  return p.terms[static_cast<std::size_t>(t)];
}

TrackRows track_rows(const DavarPicture& p, NoiseTerm term, const DavarPlotOptions& o) {
  TrackRows r;
  bool in_run = false;
  for (const std::size_t k : drawn_windows(p.times_s.size(), o.max_times)) {
    const analysis::TrackPoint& pt = p.tracks->points[k];
    const analysis::TermEstimate& e = estimate(pt, term);
    if (!pt.ok || !e.fitted) {
      if (in_run) r.band.push_back({});
      in_run = false;
      continue;
    }
    const double value = to_conventional(term, e.value), low = to_conventional(term, e.ci_low),
                 high = to_conventional(term, e.ci_high);
    if (e.resolved) {
      r.band.push_back({p.times_s[k], low, high, value});
      r.top = std::max(r.top, high);
      in_run = true;
    } else {
      if (in_run) r.band.push_back({});
      in_run = false;
      r.bounds.push_back({p.times_s[k], high});
    }
  }
  if (const simulator::AxisTruth* axis = truth_axis(p))
    for (const auto& s : axis->segments) {
      const double v = to_conventional(term, s.coefficients[term]);
      r.truth.push_back({s.start_s, v});
      r.truth.push_back({s.end_s, v});
      r.top = std::max(r.top, v);
    }
  return r;
}

void draw_track_panel(GnuplotImage& image, const DavarPicture& p, NoiseTerm term, const DavarPlotOptions& o,
                      bool last_panel) {
  TrackRows rows = track_rows(p, term, o);
  std::ostream& gp = image.script();
  const bool bursts = shade_bursts(gp, p);
  // Unresolved bounds can lie far above the track: the range follows the resolved
  // windows and the truth, and a bound beyond it is drawn at the top edge.
  if (rows.top > 0) {
    const double ymax = 1.6 * rows.top;
    gp << "set yrange [0:" << ymax << "]\n";
    for (auto& b : rows.bounds) b[1] = std::min(b[1], 0.985 * ymax);
  } else {
    gp << "set yrange [0:*]\n";
  }
  gp << "set ylabel " << quote(std::string(symbol(term)) + " [" + std::string(conventional_unit_symbol(term)) + "]")
     << " noenhanced\n";
  if (last_panel) gp << "set xlabel \"analysis time t [s]\"\n";
  else gp << "unset xlabel\n";
  std::string plot = "plot ";
  bool any = false;
  const auto add = [&](const Rows& data, const std::string& how) {
    if (data.empty()) return;
    plot += (any ? ", " : "") + image.data_file(data) + " " + how;
    any = true;
  };
  const std::string name(symbol(term));
  add(rows.band, "using 1:2:3 with filledcurves fillcolor rgb " + quote(kBandColour) + " fillstyle solid 0.8 title " +
                     quote(name + " interval (" + text::number(100 * p.tracks->confidence, 3) + " %)"));
  add(rows.band, "using 1:4 with lines linewidth 2 linecolor rgb " + quote(kLineColour) + " title " +
                     quote(name + " of each window (resolved)"));
  add(rows.bounds, "using 1:2 with points pointtype 10 pointsize 0.6 linecolor rgb " + quote(kBoundColour) +
                       " title \"unresolved: upper bound only\"");
  add(rows.truth, "using 1:2 with lines linewidth 2 dashtype 2 linecolor rgb " + quote(kTruthColour) +
                      " title \"truth\"");
  if (!any) {
    // No window fitted this term: an empty panel that says so.
    plot += "NaN notitle";
    gp << "set label 1 \"no window could be fitted\" at graph 0.5, graph 0.5 center\n";
  }
  if (bursts) plot += burst_key_entry();
  gp << plot << "\n";
  gp << "unset label 1\n";
}

}  // namespace

void DavarPlotOptions::validate() const {
  gnuplot.validate();
  if (max_times < 2)
    throw InputError("at least 2 analysis times are drawn", {.key = "max_times", .value = std::to_string(max_times)});
}

void plot_davar_surface(const std::filesystem::path& output, const DavarPicture& p, const DavarPlotOptions& o) {
  o.validate();
  check(p);
  const Rows rows = surface_scans(p, o);
  require_drawable(rows, output);
  GnuplotImage image(output, o.gnuplot);
  std::ostream& gp = image.script();
  write_title(gp, p, "dynamic " + text::upper(analysis::name(p.surface->estimator)) + " surface");
  write_time_range(gp, p);
  gp << "set ylabel 'averaging time τ [s]'\n"
     << "set zlabel " << quote(deviation_label(p)) << " noenhanced rotate parallel\n"
     << "set cblabel " << quote(deviation_label(p)) << " noenhanced\n"
     << "set logscale y 10\nset logscale z 10\nset logscale cb 10\n"
     << "set format y '10^{%L}'\nset format z '10^{%L}'\nset format cb '10^{%L}'\n"
     // Seen from the long-tau, late-time corner: tau runs left to right in front, time
     // goes back, and the surface (falling with tau for white noise) faces the viewer.
     << kPalette << "set view 60, 120\nset grid\nset ticslevel 0\n"
     // Scans of a changing window have different lengths: their common start is aligned.
     << "set pm3d flush begin\n"
     << "splot " << image.data_file(rows) << " using 1:2:3 with pm3d notitle\n";
  image.commit();
}

void plot_davar_heatmap(const std::filesystem::path& output, const DavarPicture& p, const DavarPlotOptions& o) {
  o.validate();
  check(p);
  const Rows rows = heatmap_boxes(p, o);
  require_drawable(rows, output);
  GnuplotImage image(output, o.gnuplot);
  std::ostream& gp = image.script();
  write_title(gp, p, "dynamic " + text::upper(analysis::name(p.surface->estimator)) + " (heat map)");
  write_time_range(gp, p);
  // Bursts are marked by their edges (a shading would hide the colours).
  int arrow = 0;
  for (const auto* b : bursts_of(p))
    for (const double edge : {b->start_s, b->end_s})
      gp << "set arrow " << ++arrow << " from " << edge << ", graph 0 to " << edge
         << ", graph 1 nohead front linewidth 2 dashtype 2 linecolor rgb '#ffffff'\n";
  gp << "set ylabel 'averaging time τ [s]'\n"
     << "set cblabel " << quote(deviation_label(p)) << " noenhanced\n"
     << "set logscale y 10\nset logscale cb 10\nset format y '10^{%L}'\nset format cb '10^{%L}'\n"
     << kPalette << "set autoscale yfix\n"
     << "set key outside center bottom horizontal\n"
     << "plot " << image.data_file(rows) << " using 1:2:3:4:5:6:7 with boxxy fillcolor palette fillstyle solid 1.0 noborder notitle";
  if (arrow > 0)
    gp << ", keyentry with lines linewidth 2 dashtype 2 linecolor rgb '#000000' title \"burst edges (truth)\"";
  gp << "\n";
  image.commit();
}

void plot_davar_window(const std::filesystem::path& output, const DavarPicture& p, const DavarPlotOptions& o) {
  o.validate();
  check(p);
  Rows rows;
  for (const std::size_t k : drawn_windows(p.times_s.size(), 3 * o.max_times))
    rows.push_back({p.times_s[k], static_cast<double>(p.surface->windows[k].length), p.index[k]});
  GnuplotImage image(output, o.gnuplot);
  std::ostream& gp = image.script();
  write_title(gp, p, "window length and fluctuation index");
  write_time_range(gp, p);
  const bool bursts = shade_bursts(gp, p);
  gp << "set ylabel " << quote("window length L [samples] (tau0 = " + text::number(p.surface->tau0_s, 6) + " s)")
     << " noenhanced textcolor rgb " << quote(kLineColour) << "\n"
     << "set y2label " << quote("fluctuation index (" + p.index_name + ") [1]") << " noenhanced textcolor rgb "
     << quote(kIndexColour) << "\n"
     << "set ytics nomirror\nset y2tics\nset grid\nset key top left opaque box\n"
     << "set yrange [0:*]\n";
  const std::string data = image.data_file(rows);
  gp << "plot " << data << " using 1:2 axes x1y1 with steps linewidth 2 linecolor rgb " << quote(kLineColour)
     << " title \"window length L\", " << data << " using 1:3 axes x1y2 with lines linewidth 1 linecolor rgb "
     << quote(kIndexColour) << " title " << quote("index " + p.index_name) << " noenhanced";
  if (bursts) gp << burst_key_entry();
  gp << "\n";
  image.commit();
}

void plot_davar_tracks(const std::filesystem::path& output, const DavarPicture& p, const DavarPlotOptions& o) {
  o.validate();
  check(p);
  GYRONOISE_EXPECTS(p.tracks != nullptr && p.tracks->points.size() == p.times_s.size());
  GYRONOISE_EXPECTS(!p.tracks->terms.empty());
  GnuplotOptions g = o.gnuplot;
  const int panels = static_cast<int>(p.tracks->terms.size());
  g.height_px = std::min(10000, std::max(g.height_px, 120 + 240 * panels));
  GnuplotImage image(output, g);
  std::ostream& gp = image.script();
  const std::string title = (p.title.empty() ? std::string() : p.title + ": ") + "coefficient tracks";
  gp << "set multiplot layout " << panels << ",1 title " << quote(title) << " noenhanced\n"
     << "set grid\nset key outside right top vertical\n"
     // Fixed margins keep the panels' time axes aligned whatever their keys and labels.
     << "set lmargin 12\nset rmargin 34\n";
  const double first = p.times_s.front(), last = p.times_s.back();
  if (last > first) gp << "set xrange [" << first << ":" << last << "]\n";
  for (int i = 0; i < panels; ++i)
    draw_track_panel(image, p, p.tracks->terms[static_cast<std::size_t>(i)], o, i + 1 == panels);
  gp << "unset multiplot\n";
  image.commit();
}

}  // namespace gyronoise::plots
