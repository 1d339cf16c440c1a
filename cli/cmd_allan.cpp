// gyronoise allan: Allan-family deviations of a record, with confidence intervals.
//
// Loads the record with its phase (record_options.hpp, load_axes: a bag gives one
// LoadedRecord per --axis, docs/bags.md), runs every estimator asked for over the tau grid (analysis/allan.hpp), converts the results to
// the output units (analysis::in_unit), and writes them as a table, CSV or JSON to standard
// output or to -o FILE, and optionally a log-log plot. The outputs are checked first
// (io/output_target.hpp: kinds, the same file twice); everything is computed before
// anything is written, and -o FILE and the plot are committed only once both are
// complete (io::AtomicFile: atomic for regular files, streamed to FIFOs and devices).
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/io/allan_output.hpp"
#include "gyronoise/io/atomic_file.hpp"
#include "gyronoise/io/output_target.hpp"
#include "gyronoise/plots/allan_plot.hpp"
#include "option_checks.hpp"
#include "record_options.hpp"

namespace gyronoise::cli {
namespace {

struct AllanArgs {
  RecordOptions record;
  std::string estimators = "oadev";
  std::string taus = "octave";
  double confidence = 0.683;
  std::string noise_id = "auto";
  std::string edf_model = "sampled";
  std::string output = "table";
  std::string out_file;
  std::string plot_file;
};

analysis::AllanOptions allan_options(const AllanArgs& a) {
  analysis::AllanOptions o;
  o.taus = analysis::TauGrid::parse(a.taus);
  o.confidence = a.confidence;
  o.edf_model = a.edf_model == "stable32" ? analysis::EdfModel::stable32
                                           : analysis::EdfModel::sampled_phase;
  o.noise = parse_noise_id(a.noise_id);
  o.validate();
  return o;
}


io::ReportedCurve in_output_units(const analysis::AllanCurve& curve, const ResultUnits& units) {
  if (!analysis::is_time_deviation(curve.estimator))
    return {analysis::in_unit(curve, units.rate), std::string(units.rate.symbol)};
  // TDEV is in (rate unit) * s: the rate unit whose "* s" is the wanted angle unit.
  return {analysis::in_unit(curve, units::rate_unit_of_angle(units.angle)), std::string(units.angle.symbol)};
}

/// Every estimator asked for, in the record's own unit (LoadedRecord::curve).
std::vector<analysis::AllanCurve> run_estimators(const AllanArgs& a, const LoadedRecord& record,
                                                 const analysis::AllanOptions& o) {
  std::vector<analysis::AllanCurve> curves;
  for (const auto e : analysis::parse_estimators(a.estimators)) curves.push_back(record.curve(e, o));
  return curves;
}

io::AllanReport build_report(const AllanArgs& a, const LoadedRecord& record, const analysis::AllanOptions& o,
                             const std::vector<analysis::AllanCurve>& curves) {
  const TimeSeries& s = record.series();
  const ResultUnits units = result_units(s, a.record.output_units);
  io::AllanReport report;
  report.source = record.source();
  report.data_column = record.record.info.data_column;
  report.input_kind = s.kind;
  report.input_unit = std::string(s.unit.symbol);
  report.samples = static_cast<long>(s.values.size());
  report.sample_interval_s = s.sample_interval_s;
  report.confidence = o.confidence;
  report.noise_id = o.noise.mode;
  report.fixed_alpha = o.noise.alpha;
  for (const auto& curve : curves) report.curves.push_back(in_output_units(curve, units));
  return report;
}

/// The picture is in --output-units when given, else in the fit picture's unit
/// (plots::default_deviation_unit), so that the two pictures of one record agree.
void draw_plot(const AllanArgs& a, const LoadedRecord& record, const std::vector<analysis::AllanCurve>& curves) {
  plots::AllanPlotOptions options;
  if (!a.record.output_units.empty()) options.rate_unit = result_units(record.series(), a.record.output_units).rate;
  const std::string record_name = record.source() == "-"
                                      ? "standard input"
                                      : std::filesystem::path(record.source()).filename().string();
  options.title = "gyronoise allan: " + record_name + ", " + record.record.info.data_column;
  plots::plot_allan(a.plot_file, curves, options);
}

/// A bag: one report per axis, with the bag's topic and stamps (docs/bags.md "Outputs").
io::BagAllanReport bag_report(const std::vector<LoadedAxis>& axes, const std::vector<io::AllanReport>& reports) {
  io::BagAllanReport bag;
  bag.source = axes.front().record.source();
  bag.format = axes.front().bag_format;
  bag.topic = axes.front().topic;
  bag.stamps = *axes.front().stamps;
  for (std::size_t k = 0; k < axes.size(); ++k) bag.axes.push_back({axes[k].axis, reports[k]});
  return bag;
}

int run_allan(const AllanArgs& a) {
  check_record_options(a.record);
  // Outputs are checked before the work: the same file twice, or a directory, is refused.
  io::check_distinct_outputs({{"--out", a.out_file}, {"--plot", a.plot_file}});
  if (!a.out_file.empty()) io::check_output_target(a.out_file);
  if (!a.plot_file.empty()) io::check_output_target(a.plot_file);
  const analysis::AllanOptions options = allan_options(a);
  const std::vector<LoadedAxis> axes = load_axes(a.record);
  const bool bag = axes.front().stamps.has_value();
  if (bag && axes.size() > 1 && !a.plot_file.empty())
    throw UsageError("--plot draws the curves of one axis; choose it with --axis (gx, gy, ...)");
  std::vector<std::vector<analysis::AllanCurve>> curves;
  std::vector<io::AllanReport> reports;
  for (const LoadedAxis& axis : axes) {
    curves.push_back(run_estimators(a, axis.record, options));
    reports.push_back(build_report(a, axis.record, options, curves.back()));
  }
  const io::AllanOutputFormat format = io::parse_allan_output_format(a.output);
  const std::string text =
      bag ? io::format_allan_bag(bag_report(axes, reports), format) : io::format_allan(reports.front(), format);

  std::unique_ptr<io::AtomicFile> out;
  if (!a.out_file.empty()) {
    out = std::make_unique<io::AtomicFile>(a.out_file);
    out->stream() << text;
  }
  if (!a.plot_file.empty()) draw_plot(a, axes.front().record, curves.front());
  if (out) {
    out->commit();
  } else {
    std::cout << text << std::flush;
  }
  return 0;
}

void add_allan_options(CLI::App& sub, AllanArgs& a) {
  add_record_options(sub, a.record);
  sub.add_option("--estimator,-e", a.estimators,
                 "estimators, comma-separated: adev, oadev, mdev, tdev, hdev, ohdev, totdev. "
                 "Deviations are in the rate unit (see --output-units); TDEV in the angle "
                 "unit it integrates to (rad for rad/s, s for dimensionless)")
      ->check(parsed_by([](const std::string& t) { analysis::parse_estimators(t); }, "LIST"))
      ->capture_default_str();
  sub.add_option("--taus", a.taus,
                 "averaging times: octave (m = 1, 2, 4, ...), decade (1, 2, 4, 10, 20, ...), "
                 "all (Stable32's thinned all-tau), log:K (K per decade), or a list of taus "
                 "in s, e.g. 0.1,1,10 (multiples of the sample interval)")
      ->check(tau_grid())
      ->capture_default_str();
  sub.add_option("--confidence", a.confidence,
                 "two-sided probability of the confidence interval [ci_low, ci_high] "
                 "(chi-square with the Greenhall-Riley EDF); 0.683 is Stable32's default")
      ->check(confidence_level())
      ->capture_default_str();
  sub.add_option("--edf-model", a.edf_model,
                 "EDF model of the intervals: sampled (phase point-sampled from rate samples, "
                 "as a gyro record is; covers at the nominal rate) or stable32 (Stable32's "
                 "tau0-averaged phase, to reproduce its bounds)")
      ->check(CLI::IsMember({"sampled", "stable32"}))
      ->capture_default_str();
  sub.add_option("--noise-id", a.noise_id,
                 "power-law noise type alpha behind each EDF: auto (lag-1 autocorrelation or B1 at "
                 "each tau with >= 128 tau-averages, carried over from the shorter taus beyond, "
                 "never higher), stable32 (each tau identified alone, as Stable32 does; with "
                 "--edf-model stable32 it reproduces Stable32's bounds), or a fixed integer alpha (2 white PM / quantization, 1 flicker PM, "
                 "0 white FM / angle random walk, -1 flicker FM / bias instability, -2 random "
                 "walk FM / rate random walk)")
      ->check(parsed_by([](const std::string& t) { parse_noise_id(t); }, "auto|stable32|ALPHA"))
      ->capture_default_str();
  sub.add_option("--output", a.output,
                 "result format: table (text, units in the headers), csv (estimator,unit,tau_s,"
                 "m,n,deviation,ci_low,ci_high,edf,alpha) or json (one entry per estimator with "
                 "its unit and points)")
      ->check(CLI::IsMember({"table", "csv", "json"}))
      ->capture_default_str();
  sub.add_option("-o,--out", a.out_file,
                 "write the result to FILE instead of standard output (a regular file is "
                 "replaced atomically; a FIFO or device such as /dev/stdout is written as a stream; "
                 "a directory is refused)")
      ->type_name("FILE");
  sub.add_option("--plot", a.plot_file,
                 "also draw deviation against tau (log-log, s on x, confidence bars, one curve per "
                 "estimator) to FILE.png or FILE.svg with gnuplot. The deviations are drawn in "
                 "--output-units if given, else in deg/h (TDEV in deg) as fit --plot draws them; "
                 "dimensionless data in its own units")
      ->check(picture_name());
}

const Registrar kRegistrar{CommandSpec{
    "allan",
    "Allan-family deviations (adev, oadev, mdev, tdev, hdev, ohdev, totdev) of a record, with "
    "confidence intervals",
    20,
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<AllanArgs>();
      add_allan_options(sub, *args);
      return [args] { return run_allan(*args); };
    }}};

}  // namespace
}  // namespace gyronoise::cli
