#include "gyronoise/plots/allan_plot.hpp"

#include <algorithm>
#include <cctype>
#include <vector>

#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::plots {
namespace {

// Rows "tau deviation ci_low ci_high" for gnuplot's yerrorlines; only the points that a
// log axis can show.
std::vector<std::vector<double>> drawable_rows(const analysis::AllanCurve& curve) {
  std::vector<std::vector<double>> rows;
  for (const auto& p : curve.points)
    if (p.tau_s > 0.0 && p.deviation > 0.0 && p.ci_low > 0.0 && p.ci_high >= p.deviation)
      rows.push_back({p.tau_s, p.deviation, p.ci_low, p.ci_high});
  return rows;
}

/// A curve in the picture's units, and the symbol of that unit.
struct DrawnCurve {
  analysis::AllanCurve curve;
  std::string unit;
};

/// A curve of another dimension than `wanted` (dimensionless data) keeps its own unit.
DrawnCurve in_picture_units(const analysis::AllanCurve& curve, const units::Unit& wanted) {
  const bool convertible = curve.rate_unit && curve.rate_unit->dimension == wanted.dimension;
  const units::Unit rate = convertible ? wanted : curve.rate_unit.value_or(wanted);
  if (!analysis::is_time_deviation(curve.estimator)) return {analysis::in_unit(curve, rate), std::string(rate.symbol)};
  // TDEV is in rate unit * s: shown in the angle unit it integrates to (deg/h -> deg).
  const units::Unit& angle = units::angle_unit_of_rate(rate);
  return {analysis::in_unit(curve, units::rate_unit_of_angle(angle)), std::string(angle.symbol)};
}

// "deviation [rad/s]", or "deviation [rad/s; TDEV: rad]" when the units differ.
std::string y_label(std::span<const DrawnCurve> curves) {
  std::string main_unit;
  std::string others;
  for (const auto& c : curves) {
    if (main_unit.empty() && !analysis::is_time_deviation(c.curve.estimator)) main_unit = c.unit;
  }
  for (const auto& c : curves) {
    if (main_unit.empty()) main_unit = c.unit;
    if (c.unit != main_unit)
      others += "; " + text::upper(analysis::name(c.curve.estimator)) + ": " + c.unit;
  }
  return "deviation [" + main_unit + others + "]";
}

}  // namespace

void plot_allan(const std::filesystem::path& output, std::span<const analysis::AllanCurve> given,
                const AllanPlotOptions& options) {
  std::vector<DrawnCurve> curves;
  for (const auto& c : given) curves.push_back(in_picture_units(c, options.rate_unit));
  std::vector<std::vector<std::vector<double>>> blocks;
  std::vector<std::string> titles;
  std::vector<bool> angle_unit;  // TDEV is in an angle unit: square markers tell it apart
  for (const auto& c : curves) {
    auto rows = drawable_rows(c.curve);
    if (rows.empty()) continue;
    blocks.push_back(std::move(rows));
    angle_unit.push_back(analysis::is_time_deviation(c.curve.estimator));
    titles.push_back(text::upper(analysis::name(c.curve.estimator)) + " [" + c.unit + "]");
  }
  if (blocks.empty())
    throw InputError("nothing to draw on log-log axes: no curve has a positive deviation "
                     "(is the record constant?)",
                     {.source = output.string()});

  GnuplotImage image(output, options.gnuplot);
  std::ostream& gp = image.script();
  write_tau_axes(gp, y_label(curves));
  gp << "set key top right box opaque\n"
        "set bars small\n";
  if (!options.title.empty()) gp << "set title " << quote(options.title) << " noenhanced\n";
  // ColorBrewer "Dark2": distinct at print and for the common colour-vision deficiencies.
  const char* palette[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02", "#a6761d", "#666666"};
  gp << "plot ";
  for (std::size_t i = 0; i < blocks.size(); ++i)
    gp << (i ? ", " : "") << "'-' using 1:2:3:4 with yerrorlines lw 2 pt " << (angle_unit[i] ? 5 : 7)
       << " ps 0.7 lc rgb '" << palette[i % 8] << "' title " << quote(titles[i]) << " noenhanced";
  gp << "\n";
  for (const auto& rows : blocks) image.send_rows(rows);
  image.commit();
}

}  // namespace gyronoise::plots
