#include "gyronoise/plots/fit_plot.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <vector>

#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/noise_model.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::plots {
namespace {

/// "N = 1.721 deg/sqrt(h) [1.702, 1.740]" in conventional units.
std::string term_label(const analysis::TermEstimate& e) {
  std::string s = std::string(symbol(e.term)) + " = " + text::number(to_conventional(e.term, e.value), 4) + " " +
                  std::string(conventional_unit_symbol(e.term));
  if (e.has_interval)
    s += " [" + text::number(to_conventional(e.term, e.ci_low), 4) + ", " + text::number(to_conventional(e.term, e.ci_high), 4) + "]";
  return s;
}

/// 200 log-spaced taus over the curve's span.
std::vector<double> dense_taus(double lo, double hi) {
  std::vector<double> t;
  const int n = 200;
  for (int i = 0; i < n; ++i) t.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
  return t;
}

}  // namespace

void plot_fit(const std::filesystem::path& output, std::span<const analysis::AllanPoint> points,
              analysis::Estimator estimator, const analysis::FitResult& result,
              const FitPlotOptions& options) {
  if (points.empty())
    throw InputError("nothing to draw: the curve has no points", {.source = output.string()});
  if (options.unit.dimension != units::Dimension::rate)
    throw InputError("the fit picture's deviations are angular rates: not a rate unit",
                     {.source = output.string(), .key = "unit", .value = std::string(options.unit.symbol)});
  const double to_unit = 1.0 / options.unit.to_si;
  std::vector<std::vector<double>> data;
  double y_low = INFINITY, y_high = 0.0;
  for (std::size_t j = 0; j < points.size(); ++j) {
    const auto& p = points[j];
    analysis::Interval ci{p.ci_low, p.ci_high};
    if (j < result.edf.size() && result.edf[j] > 0.0)
      ci = analysis::deviation_interval(p.deviation, result.edf[j], result.confidence);
    data.push_back({p.tau_s, p.deviation * to_unit, ci.low * to_unit, ci.high * to_unit});
    y_low = std::min(y_low, ci.low * to_unit);
    y_high = std::max(y_high, ci.high * to_unit);
  }
  const std::vector<double> taus = dense_taus(points.front().tau_s, points.back().tau_s);
  const NoiseCoefficients c = result.coefficients();
  std::vector<std::vector<double>> total;
  for (double t : taus) total.push_back({t, model::adev(c, t) * to_unit});
  std::vector<std::vector<std::vector<double>>> term_lines;
  std::vector<std::string> term_titles;
  std::vector<std::string> zero_titles;  // fitted at 0: no line on log axes, a key entry
  for (auto t : kAllTerms) {
    const analysis::TermEstimate& e = result[t];
    if (!e.fitted) continue;
    if (!(e.value > 0.0)) {
      zero_titles.push_back(term_label(e));
      continue;
    }
    std::vector<std::vector<double>> line;
    for (double tau : taus) line.push_back({tau, std::sqrt(model::avar_term(t, e.value, tau)) * to_unit});
    term_lines.push_back(std::move(line));
    term_titles.push_back(term_label(e));
  }

  GnuplotImage image(output, options.gnuplot);
  std::ostream& gp = image.script();
  write_tau_axes(gp, text::upper(analysis::name(estimator)) + " [" + std::string(options.unit.symbol) + "]");
  gp << "set key bottom left box opaque noenhanced\n"
        "set bars small\n"
        "set yrange ["
     << y_low / 5.0 << ":" << y_high * 2.0 << "]\n";
  if (!options.title.empty()) gp << "set title " << quote(options.title) << " noenhanced\n";
  const std::string level = text::number(100.0 * result.confidence, 4);
  gp << "plot '-' using 1:2:3:4 with yerrorbars pt 7 ps 0.8 lc rgb '#000000' title "
     << quote(text::upper(analysis::name(estimator)) + " with " + level + " % intervals")
     << ", '-' using 1:2 with lines lw 2 lc rgb '#c00000' title " << quote("fitted total (" +
                                                                          std::string(analysis::name(result.method)) + ")");
  for (std::size_t i = 0; i < term_lines.size(); ++i)
    gp << ", '-' using 1:2 with lines dt 2 lw 2 title " << quote(term_titles[i]);
  for (const auto& title : zero_titles) gp << ", keyentry with lines dt 3 lc rgb '#808080' title " << quote(title);
  gp << "\n";
  image.send_rows(data);
  image.send_rows(total);
  for (const auto& line : term_lines) image.send_rows(line);
  image.commit();
}

}  // namespace gyronoise::plots
