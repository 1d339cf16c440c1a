// gyronoise fit: noise coefficients (Q, N, B, K, R) of a record or of a ready Allan
// curve, with confidence intervals.
//
// Input: a record (every input option of `gyronoise allan`, record_options.hpp, plus
// --estimator, --taus and --noise-id), run through the Allan engine; or an Allan curve
// file (io/curve_reader.hpp: tau_s and deviation columns, optionally n, edf, m, ...;
// its unit by --units or the file; without n or edf the record length by --duration).
// --input auto tells them apart by the header (a tau and a deviation column: curve).
// Method, terms and confidence go to analysis::fit; the result is written as a table or
// JSON (io/fit_output.hpp), optionally as Kalibr YAML and as a plot. Everything is
// computed before anything is written (the outputs are checked before the work, see
// io/output_target.hpp); files go through io::AtomicFile.
//
// A bag (load_axes: --topic, --axis) gives one record per axis, each fitted on its own
// in its sensor's units (gyro rad/s, accelerometer m/s^2); the result holds every axis
// ({"axes": [...]} in JSON) and --kalibr writes the complete imu.yaml of Kalibr /
// OpenVINS (io::kalibr_imu_yaml: the largest axis per field, docs/units.md). A record
// that is not a bag keeps the one-record output and the gyroscope-only Kalibr file.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "command.hpp"
#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/io/atomic_file.hpp"
#include "gyronoise/io/output_target.hpp"
#include "gyronoise/io/curve_reader.hpp"
#include "gyronoise/io/fit_output.hpp"
#include "gyronoise/plots/fit_plot.hpp"
#include "gyronoise/core/text.hpp"
#include "option_checks.hpp"
#include "record_options.hpp"

namespace gyronoise::cli {
namespace {

struct FitArgs {
  RecordOptions record;
  std::string input = "auto";
  std::string estimator;  // "" = oadev (records) or the curve file's
  std::string taus = "octave";
  std::string noise_id = "auto";
  std::string method = "ceres";
  std::string terms = "auto";
  double confidence = 0.95;
  double selection_z = 1.0;
  std::string ramp_model = "rw-fm";
  std::string tau_correlation = "modelled";
  bool cross_check = false;
  std::optional<double> duration_s;
  std::optional<double> tau0_s;
  std::string output = "table";
  std::string out_file;
  std::string kalibr_file;
  bool kalibr_allow_unresolved = false;
  double random_walk_inflation = 1.0;
  std::string plot_file;
  CLI::App* app = nullptr;
};

bool is_curve(const FitArgs& a) {
  if (a.input != "auto") return a.input == "curve";
  if (a.record.path == "-" || a.record.format == "f64") return false;
  std::ifstream in(a.record.path, std::ios::binary);
  if (!in) return false;  // the record reader reports the missing file
  std::string head(1 << 16, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return io::looks_like_curve(head);
}

/// Options that belong to one kind of input only are a usage error on the other.
void check_options_for_input(const FitArgs& a, bool curve) {
  const std::vector<std::string> record_only{"--rate",     "--column",         "--time-column",
                                             "--input-kind", "--taus",         "--noise-id",
                                             "--time-tolerance", "--output-units", "--decimal-comma", "--start", "--end"};
  const std::vector<std::string> curve_only{"--duration", "--tau0"};
  for (const std::string& o : curve ? record_only : curve_only)
    if (a.app->count(o) > 0)
      throw UsageError(o + " applies to " + (curve ? "records" : "curve files") + ", but " +
                       a.record.path + " is read as " + (curve ? "an Allan curve" : "a record") +
                       " (see --input)");
}

/// The fitted curve in SI with its record facts, and how to show it.
struct Prepared {
  analysis::FitInput input;
  std::string kind;            // "record" or "curve"
  std::vector<long> lines;     // curve files: the file line of each point
  std::optional<units::Unit> picture_unit;  // --output-units; none: the picture's default
  std::vector<double> phase_si;  // records: the phase in rad, for analysis::fit_record's ramp
};

/// A rule the fit finds broken in the curve (source "curve", point j) is about the
/// input: name the file, the estimator and the point.
[[noreturn]] void rethrow_naming_input(const InputError& error, const std::string& source, analysis::Estimator e) {
  ErrorContext c = error.context();
  if (c.source != "curve") throw error;
  c.source = source + " (" + std::string(analysis::name(e)) + " curve" +
             (c.line > 0 ? ", point " + std::to_string(c.line) : std::string()) + ")";
  c.line = 0;
  throw InputError(error.rule(), c);
}

/// The grid's points on this record within the fit's limit (analysis::kMaxFitPoints),
/// checked before the Allan engine runs: only 'all' on a record of some 10^8 samples
/// gets there, which the record shows (exit 1).
void check_fit_points(const std::string& text, const analysis::TauGrid& grid, const TimeSeries& s,
                      analysis::Estimator e, long n_phase_points) {
  const std::size_t points = analysis::averaging_factors(grid, s.sample_interval_s, e, n_phase_points).size();
  if (points > analysis::kMaxFitPoints)
    throw InputError("gives " + std::to_string(points) + " taus on this record of " + std::to_string(s.values.size()) +
                         " samples; a fit takes at most " + std::to_string(analysis::kMaxFitPoints) + " (use log:K, K <= " +
                         std::to_string(analysis::kMaxFitPointsPerDecade) + ")",
                     {.key = "--taus", .value = text});
}

analysis::AllanOptions allan_options(const FitArgs& a) {
  analysis::AllanOptions o;
  o.taus = analysis::TauGrid::parse(a.taus);
  o.confidence = a.confidence;
  o.noise = parse_noise_id(a.noise_id);
  o.validate();
  return o;
}

Prepared from_record(const FitArgs& a, LoadedRecord record) {
  const analysis::Estimator e = analysis::parse_estimator(a.estimator.empty() ? "oadev" : a.estimator);
  const analysis::AllanOptions o = allan_options(a);
  record.about(e, [&] {
    check_fit_points(a.taus, o.taus, record.series(), e, static_cast<long>(record.phase.size()));
  });
  const analysis::AllanCurve curve = record.curve(e, o);
  Prepared p;
  p.kind = "record";
  try {
    p.input = analysis::fit_input(curve);  // to rad/s or m/s^2; refuses dimensionless data
  } catch (const InputError& error) {      // about the record's unit: name the record
    ErrorContext c = error.context();
    c.source = record.source();
    throw InputError(error.rule(), c);
  }
  if (!a.record.output_units.empty()) p.picture_unit = result_units(record.series(), a.record.output_units).rate;
  // The phase is not needed in the record's unit any more: moved, not copied (80 MB at
  // 10^7 samples), and scaled to SI (rad, m/s) in place.
  const double to_si = record.series().unit.to_si;
  p.phase_si = std::move(record.phase);
  for (double& v : p.phase_si) v *= to_si;
  return p;
}

Prepared from_curve(const FitArgs& a) {
  io::CurveReadOptions o;
  o.unit = a.record.units;
  o.estimator = a.estimator;
  o.duration_s = a.duration_s;
  o.tau0_s = a.tau0_s;
  io::CurveFile file = io::read_curve_file(a.record.path, o);
  Prepared p;
  p.kind = "curve";
  p.input = std::move(file.input);
  return p;
}

analysis::FitOptions fit_options(const FitArgs& a) {
  analysis::FitOptions o;
  o.method = analysis::parse_fit_method(a.method);
  o.terms = parse_terms(a.terms);
  o.confidence = a.confidence;
  o.selection_z = a.selection_z;
  o.ramp_model = analysis::parse_ramp_model(a.ramp_model);
  o.tau_correlation = a.tau_correlation == "ignored" ? analysis::TauCorrelation::ignored
                                                      : analysis::TauCorrelation::modelled;
  o.cross_check = a.cross_check;
  o.validate();
  return o;
}

analysis::FitResult run_fit(const Prepared& p, const analysis::FitOptions& o, const std::string& source) {
  try {
    return p.phase_si.empty() ? analysis::fit(p.input, o) : analysis::fit_record(p.input, p.phase_si, o);
  } catch (const InputError& error) {
    rethrow_naming_input(error, source, p.input.estimator);
  }
}

io::FitReport make_report(const Prepared& prepared, const analysis::FitOptions& options, const std::string& source) {
  io::FitReport report;
  report.source = source;
  report.input = prepared.kind;
  report.estimator = prepared.input.estimator;
  report.sensor = prepared.input.sensor;
  report.points = prepared.input.points.size();
  report.n_phase_points = prepared.input.n_phase_points;
  report.sample_interval_s = prepared.input.tau0;
  for (const auto& pt : prepared.input.points) report.taus_s.push_back(pt.tau_s);
  report.result = run_fit(prepared, options, source);
  return report;
}

io::UnresolvedKalibr unresolved_rule(const FitArgs& a) {
  return a.kalibr_allow_unresolved ? io::UnresolvedKalibr::upper_bound : io::UnresolvedKalibr::refuse;
}

/// What one run writes: the result text, the Kalibr YAML (empty: no --kalibr) and the
/// one record the plot draws (none: several axes).
struct FitOutputs {
  std::string text;
  std::string kalibr_yaml;
  std::optional<Prepared> plotted;
  analysis::FitResult plotted_result;
};

/// The outputs are written only when everything is computed: the Kalibr file, the
/// result and the plot go to temporaries first and are committed together.
int write_outputs(const FitArgs& a, const FitOutputs& outputs) {
  std::unique_ptr<io::AtomicFile> out, kalibr;
  if (!a.kalibr_file.empty()) {
    kalibr = std::make_unique<io::AtomicFile>(a.kalibr_file);
    kalibr->stream() << outputs.kalibr_yaml;
  }
  if (!a.out_file.empty()) {
    out = std::make_unique<io::AtomicFile>(a.out_file);
    out->stream() << outputs.text;
  }
  if (!a.plot_file.empty()) {
    GYRONOISE_EXPECTS(outputs.plotted.has_value());
    const Prepared& prepared = *outputs.plotted;
    plots::FitPlotOptions po;
    const std::string name = a.record.path == "-" ? "standard input"
                                                   : std::filesystem::path(a.record.path).filename().string();
    po.title = "gyronoise fit: " + name + " (" + std::string(analysis::name(outputs.plotted_result.method)) + ")";
    if (prepared.picture_unit) po.unit = *prepared.picture_unit;
    plots::plot_fit(a.plot_file, prepared.input.points, prepared.input.estimator, outputs.plotted_result, po);
  }
  if (kalibr) kalibr->commit();
  if (out) out->commit();
  else std::cout << outputs.text << std::flush;
  return 0;
}

/// The fit picture (plots/fit_plot.hpp) draws angular rates and labels the terms in the
/// gyro's units: an accelerometer's fit is not drawn (refused before the fit).
void check_plot_sensor(const FitArgs& a, bool accelerometer) {
  if (!a.plot_file.empty() && accelerometer)
    throw InputError("--plot draws a gyro's fit (angular rates, the gyro's units); an accelerometer's is not "
                     "drawn: choose a gyro axis, or leave --plot out",
                     {.source = a.record.path, .key = "--plot", .value = a.plot_file});
}

/// One record or curve: the result of one fit and the gyroscope-only Kalibr file.
FitOutputs one_record_outputs(const FitArgs& a, Prepared prepared, const analysis::FitOptions& options) {
  check_plot_sensor(a, prepared.input.sensor == SensorKind::accelerometer);
  FitOutputs outputs;
  const io::FitReport report = make_report(prepared, options, a.record.path);
  outputs.text = io::format_fit(report, io::parse_fit_output_format(a.output));
  if (prepared.input.sensor == SensorKind::accelerometer && !a.kalibr_file.empty())
    throw InputError("--kalibr of one record writes the gyroscope fields, but this record is an accelerometer's; "
                     "fit a bag with --axis all for the complete imu.yaml",
                     {.source = a.record.path, .key = "--kalibr", .value = a.kalibr_file});
  // Throws when N or K is missing, or unresolved and not allowed (nothing written then).
  if (!a.kalibr_file.empty()) outputs.kalibr_yaml = io::kalibr_yaml(report, unresolved_rule(a), a.random_walk_inflation);
  outputs.plotted_result = report.result;
  outputs.plotted = std::move(prepared);
  return outputs;
}

/// A bag's axes: each fitted on its own; every axis in the result, the complete imu.yaml.
FitOutputs bag_outputs(const FitArgs& a, std::vector<LoadedAxis> axes, const analysis::FitOptions& options) {
  if (!a.plot_file.empty() && axes.size() > 1)
    throw InputError("--plot draws one axis, but " + std::to_string(axes.size()) + " are fitted; choose one with --axis",
                     {.source = a.record.path, .key = "--plot", .value = a.plot_file});
  check_plot_sensor(a, axes.front().accelerometer);
  std::vector<io::AxisFit> fits;
  FitOutputs outputs;
  const std::string topic = axes.front().topic;
  const std::string bag_format = axes.front().bag_format;
  const std::optional<io::StampReport> stamps = axes.front().stamps;
  const double rate_hz = stamps ? stamps->rate_hz : 0.0;
  for (LoadedAxis& axis : axes) {
    Prepared prepared = from_record(a, std::move(axis.record));
    GYRONOISE_EXPECTS(axis.accelerometer == (prepared.input.sensor == SensorKind::accelerometer));
    io::AxisFit fit{.axis = axis.axis, .report = make_report(prepared, options, a.record.path)};
    if (axes.size() == 1) {
      outputs.plotted_result = fit.report.result;
      outputs.plotted = std::move(prepared);
    }
    fits.push_back(std::move(fit));
  }
  std::optional<std::vector<io::KalibrField>> fields;
  if (!a.kalibr_file.empty()) {
    const io::KalibrImuOptions o{.rostopic = topic,
                                 .update_rate_hz = rate_hz,
                                 .unresolved = unresolved_rule(a),
                                 .random_walk_inflation = a.random_walk_inflation};
    fields = io::kalibr_fields(fits, o);  // throws on a missing or unresolved number (nothing written)
    outputs.kalibr_yaml = io::kalibr_imu_yaml(fits, o);
  }
  const io::AxesSource from{.source = a.record.path, .format = bag_format, .topic = topic, .stamps = stamps};
  outputs.text = io::parse_fit_output_format(a.output) == io::FitOutputFormat::json
                     ? io::format_axes_fit_json(fits, from, fields ? &*fields : nullptr)
                     : io::format_axes_fit_table(fits, from);
  return outputs;
}

int run_fit_command(const FitArgs& a) {
  // Outputs are checked before the work: two naming one file (also through a symlink
  // or ./X) is a usage error; a directory or socket is refused.
  io::check_distinct_outputs({{"--out", a.out_file}, {"--kalibr", a.kalibr_file}, {"--plot", a.plot_file}});
  for (const std::string* file : {&a.out_file, &a.kalibr_file, &a.plot_file})
    if (!file->empty()) io::check_output_target(*file);
  const bool curve = is_curve(a);
  check_options_for_input(a, curve);
  const analysis::FitOptions options = fit_options(a);
  if (curve) return write_outputs(a, one_record_outputs(a, from_curve(a), options));
  std::vector<LoadedAxis> axes = load_axes(a.record);
  const bool bag = !axes.front().axis.empty();
  if (!bag) return write_outputs(a, one_record_outputs(a, from_record(a, std::move(axes.front().record)), options));
  return write_outputs(a, bag_outputs(a, std::move(axes), options));
}

void add_fit_options(CLI::App& sub, FitArgs& a) {
  a.app = &sub;
  add_record_options(sub, a.record);
  sub.add_option("--input", a.input,
                 "what FILE holds: record (samples, through the Allan engine), curve (an Allan "
                 "curve: header with tau_s and deviation, optionally n, edf, m, alpha, estimator, "
                 "unit; the CSV of 'gyronoise allan --output csv' is one), or auto (curve when the "
                 "header names tau and deviation columns; standard input is a record unless curve)")
      ->check(CLI::IsMember({"auto", "record", "curve"}))
      ->capture_default_str();
  sub.add_option("--estimator,-e", a.estimator,
                 "estimator of the curve: oadev (default) or adev, whose expectation is the Allan "
                 "variance the five-term model describes. For a curve file holding several, the "
                 "one to fit")
      ->check(CLI::IsMember({"oadev", "adev"}));
  sub.add_option("--taus", a.taus,
                 "records: averaging times, as for gyronoise allan (octave, decade, all, log:K, or "
                 "a list of taus in s). The points' correlation is modelled on any grid; a denser "
                 "one adds little information: at most log:100, 1000 listed taus, 1000 points")
      ->check(fit_tau_grid())
      ->capture_default_str();
  sub.add_option("--noise-id", a.noise_id,
                 "records: noise type alpha behind each point's first EDF, as allan's --noise-id: "
                 "auto, stable32 or an integer -4..2 (the fit then re-weights each point by its "
                 "fitted dominant term)")
      ->check(parsed_by([](const std::string& t) { parse_noise_id(t); }, "auto|stable32|ALPHA"))
      ->capture_default_str();
  sub.add_option("--method", a.method,
                 "ceres: EDF-weighted least squares of the five-term variance model in log-AVAR "
                 "space, with intervals (default); nlopt: the same objective searched globally "
                 "(NLopt DIRECT-L + BOBYQA), cross-checked against ceres; slopes: the IEEE Std 952 "
                 "read-off; paper: the seed paper's Eq. (9) / Table 1; unweighted: unweighted "
                 "least squares of log AVAR (the ROS tools' baseline)")
      ->check(CLI::IsMember({"ceres", "nlopt", "slopes", "paper", "unweighted"}))
      ->capture_default_str();
  sub.add_option("--terms", a.terms,
                 "terms to fit: auto (a term is kept only if its squared coefficient is at least "
                 "--selection-z standard errors above zero) or a list such as N,B,K of Q (quantization), N "
                 "(angle random walk), B (bias instability), K (rate random walk), R (rate ramp); for an "
                 "accelerometer N is the velocity random walk and K the acceleration random walk")
      ->check(parsed_by([](const std::string& t) { parse_terms(t); }, "auto|LIST"))
      ->capture_default_str();
  sub.add_option("--selection-z", a.selection_z,
                 "automatic terms (ceres, nlopt): the z = a / se(a) of its squared coefficient a "
                 "that a term needs to be kept; 1 keeps a term whose coefficient the curve fixes "
                 "to +-50 % (why 1, and what it costs: docs/validation.md, \"Why z >= 1\")")
      ->check(real_in(0.0, std::numeric_limits<double>::infinity(), End::open))
      ->capture_default_str();
  sub.add_option("--ramp-model", a.ramp_model,
                 "what a rate ramp's points scatter like (weighted methods): rw-fm (as random-walk FM "
                 "with the ramp's Allan variance at the longest tau; conservative) or deterministic "
                 "(a trend R t: only the noise around it scatters). It applies to a curve file: a record's R "
                 "comes from its trend, and its curve's fit carries no R")
      ->check(CLI::IsMember({"rw-fm", "deterministic"}))
      ->capture_default_str();
  sub.add_option("--confidence", a.confidence,
                 "two-sided probability of each coefficient's interval [ci_low, ci_high] (and of "
                 "the points' bars in the plot)")
      ->check(confidence_level())
      ->capture_default_str();
  sub.add_option("--tau-correlation", a.tau_correlation,
                 "modelled: the intervals include the correlation of the taus of one record "
                 "(needs the record length); ignored: points treated as independent")
      ->check(CLI::IsMember({"modelled", "ignored"}))
      ->capture_default_str();
  sub.add_flag("--cross-check", a.cross_check,
               "ceres: also run the NLopt global search and warn when the two disagree");
  sub.add_option("--duration", a.duration_s,
                 "curve files: length of the record the curve came from, s (gives N for the "
                 "EDFs when the file has no n column)")
      ->check(real_in(0.0, std::numeric_limits<double>::infinity(), End::open))
      ->type_name("S");
  sub.add_option("--tau0", a.tau0_s,
                 "curve files: sample interval of the record, s. Default: tau / m of an m column, "
                 "else the smallest tau")
      ->check(real_in(0.0, std::numeric_limits<double>::infinity(), End::open))
      ->type_name("S");
  sub.add_option("--output", a.output,
                 "result format: table (text) or json (each of Q, N, B, K, R with value, unit, "
                 "ci_low, ci_high in its conventional unit and si_value, or fitted: false; the "
                 "method; the fit quality)")
      ->check(CLI::IsMember({"table", "json"}))
      ->capture_default_str();
  sub.add_option("-o,--out", a.out_file, "write the result to FILE instead of standard output (a regular file is replaced "
                 "atomically; a FIFO or device is written as a stream; a directory is refused)")
      ->type_name("FILE");
  CLI::Option* kalibr =
      sub.add_option("--kalibr", a.kalibr_file,
                     "also write Kalibr / OpenVINS / VINS-Mono noise YAML: "
                     "gyroscope_noise_density = N [rad/s/sqrt(Hz)] and gyroscope_random_walk = K "
                     "[rad/s^2/sqrt(Hz)] (the RATE random walk, never B); of a bag with --axis all the "
                     "complete imu.yaml: also accelerometer_noise_density = N [m/s^2/sqrt(Hz)], "
                     "accelerometer_random_walk = K [m/s^3/sqrt(Hz)], rostopic and update_rate, each "
                     "number the largest of its sensor's axes. Every number must be fitted and "
                     "resolved: a weighted fit's coefficient with z < 2 (the table's \"weakly "
                     "supported\" term, or one at zero) is refused (exit 1, nothing written)")
          ->type_name("FILE.yaml");
  sub.add_flag("--kalibr-allow-unresolved", a.kalibr_allow_unresolved,
               "--kalibr: write an unresolved N or K as its one-sided upper bound (at "
               "--confidence), with a YAML comment saying it is a bound, not an estimate; too much "
               "noise keeps a filter consistent, too little does not")
      ->needs(kalibr);
  sub.add_option("--random-walk-inflation", a.random_walk_inflation,
                 "--kalibr: multiply both random walks by F (>= 1, at most 1000) for what a static record "
                 "does not show (temperature, vibration), as those tools' users often do; the file's "
                 "comment names F and the measured values. Default 1: off")
      ->check(real_in(io::kMinRandomWalkInflation, io::kMaxRandomWalkInflation))
      ->needs(kalibr)
      ->type_name("F");
  sub.add_option("--plot", a.plot_file,
                 "also draw the ADEV with its intervals, the fitted total and each fitted term "
                 "(dashed, labelled with its value) to FILE.png or FILE.svg with gnuplot; deviations "
                 "in --output-units if given, else in deg/h, as allan --plot draws them; of a bag, "
                 "one axis (--axis gx, say)")
      ->check(picture_name());
  sub.footer(
      "For a curve file, --units is the unit of its deviation column (required unless the "
      "file states it); coefficients are always reported in their conventional units "
      "(gyro: arcsec, deg/sqrt(h), deg/h, deg/h/sqrt(h), deg/h^2; accelerometer: m/s, "
      "m/s/sqrt(h), mg, m/s/h/sqrt(h), m/s/h^2) and in SI, and --output-units only "
      "sets the deviation unit of the plot.");
}

const Registrar kRegistrar{CommandSpec{
    "fit",
    "noise coefficients Q, N, B, K, R of a record or an Allan curve, with confidence intervals",
    30,
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<FitArgs>();
      add_fit_options(sub, *args);
      return [args] { return run_fit_command(*args); };
    }}};

}  // namespace
}  // namespace gyronoise::cli
