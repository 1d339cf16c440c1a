#include "gyronoise/plots/dynamic_plot.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::plots {
namespace {

void check_curve(const std::filesystem::path& output, const TimeCurve& c) {
  if (c.time_s.empty() || c.time_s.size() != c.value.size())
    throw InputError("nothing to draw: a curve is empty or its sizes differ",
                     {.source = output.string(), .key = "curve", .value = c.title});
  for (double v : c.value)
    if (!(std::isfinite(v) && v > 0.0))
      throw InputError("a log axis needs values > 0", {.source = output.string(), .key = "curve", .value = c.title});
}

/// The curve's value at time t (the nearest point before it), for the edge marks.
double value_at(const TimeCurve& c, double t) {
  const auto it = std::upper_bound(c.time_s.begin(), c.time_s.end(), t);
  const std::size_t k = it == c.time_s.begin() ? 0 : static_cast<std::size_t>(it - c.time_s.begin()) - 1;
  return c.value[k];
}

}  // namespace

void plot_time_curves(const std::filesystem::path& output, std::span<const TimeCurve> curves,
                      std::span<const double> reference_edges_s, const std::string& y_label, const TimeCurve* truth,
                      const GnuplotOptions& options) {
  if (curves.empty()) throw InputError("nothing to draw: no curve", {.source = output.string()});
  for (const auto& c : curves) check_curve(output, c);
  if (truth != nullptr) check_curve(output, *truth);
  GnuplotImage image(output, options);
  std::ostream& gp = image.script();
  gp << "set logscale y\nset grid\nset key top right box opaque noenhanced\n"
     << "set xlabel 'time [s]'\nset ylabel " << quote(y_label) << " noenhanced\n";
  for (double t : reference_edges_s)
    gp << "set arrow from " << t << ", graph 0 to " << t << ", graph 1 nohead dt 2 lc rgb '#808080'\n";
  gp << "plot ";
  bool first = true;
  auto sep = [&] {
    if (!first) gp << ", ";
    first = false;
  };
  if (truth != nullptr) {
    sep();
    gp << "'-' using 1:2 with steps lw 2 lc rgb '#000000' title " << quote(truth->title);
  }
  for (const auto& c : curves) {
    sep();
    gp << "'-' using 1:2 with lines lw 1 title " << quote(c.title);
  }
  for (const auto& c : curves)
    if (!c.edges_s.empty()) {
      sep();
      gp << "'-' using 1:2 with points pt 9 ps 1.5 title " << quote(c.title + ": detected edges");
    }
  gp << "\n";
  auto rows_of = [](const TimeCurve& c) {
    std::vector<std::vector<double>> rows;
    for (std::size_t k = 0; k < c.time_s.size(); ++k) rows.push_back({c.time_s[k], c.value[k]});
    return rows;
  };
  if (truth != nullptr) image.send_rows(rows_of(*truth));
  for (const auto& c : curves) image.send_rows(rows_of(c));
  for (const auto& c : curves)
    if (!c.edges_s.empty()) {
      std::vector<std::vector<double>> rows;
      for (double t : c.edges_s) rows.push_back({t, value_at(c, t)});
      image.send_rows(rows);
    }
  image.commit();
}

void plot_error_histograms(const std::filesystem::path& output, std::span<const ErrorSample> samples, double bin_s,
                           const GnuplotOptions& options) {
  if (samples.empty()) throw InputError("nothing to draw: no method", {.source = output.string()});
  if (!(std::isfinite(bin_s) && bin_s > 0.0))
    throw InputError("the bin width must be > 0", {.source = output.string(), .key = "bin", .value = text::number(bin_s)});
  GnuplotImage image(output, options);
  std::ostream& gp = image.script();
  gp << "set grid\nset key top right box opaque noenhanced\nset style fill transparent solid 0.35\n"
     << "set xlabel 'detected - reference edge [s]'\nset ylabel 'edges'\nset boxwidth " << bin_s << "\n";
  gp << "plot ";
  for (std::size_t i = 0; i < samples.size(); ++i)
    gp << (i == 0 ? "" : ", ") << "'-' using 1:2 with boxes title " << quote(samples[i].title);
  gp << "\n";
  for (const auto& s : samples) {
    std::map<long, double> bins;  // ordered: the same picture for the same errors
    for (double e : s.errors_s) bins[std::lround(e / bin_s)] += 1.0;
    std::vector<std::vector<double>> rows;
    for (const auto& [k, n] : bins) rows.push_back({static_cast<double>(k) * bin_s, n});
    if (rows.empty()) rows.push_back({0.0, 0.0});
    image.send_rows(rows);
  }
  image.commit();
}

}  // namespace gyronoise::plots
