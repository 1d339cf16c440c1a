#include "record_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <utility>

#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "option_checks.hpp"

namespace gyronoise::cli {
namespace {

const units::Unit* try_unit(const std::string& symbol, units::Dimension dimension) {
  try {
    return &units::find_unit(symbol, dimension);
  } catch (const InputError&) {
    return nullptr;
  }
}

std::string join(const std::vector<std::string_view>& items) {
  std::string out;
  for (auto s : items) {
    if (!out.empty()) out += ", ";
    out += s;
  }
  return out;
}

/// --topic, --axis, --time: bags only (docs/bags.md "Options").
void add_bag_options(CLI::App& app, RecordOptions& o) {
  app.add_option("--topic", o.topic,
                 "bags (ROS 1 .bag, ROS 2 .db3 / .mcap or bag directory): the sensor_msgs/Imu topic to "
                 "read. Default: the bag's only Imu topic (several: an error listing them)")
      ->check(non_empty())
      ->type_name("NAME");
  app.add_option("--axis", o.axis,
                 "bags: the axes analysed, one result each: gx, gy, gz (angular velocity, rad/s), ax, ay, "
                 "az (linear acceleration, m/s^2), gyro (gx,gy,gz), accel (ax,ay,az) or all. Default: gyro")
      ->check(CLI::IsMember({"gx", "gy", "gz", "ax", "ay", "az", "gyro", "accel", "all"}))
      ->type_name("AXIS");
  app.add_option("--time", o.bag_time,
                 "bags: the time of each message, header (its header.stamp; all zero: the bag's record "
                 "time, with a warning) or receive (the bag's record time). Default: header. A gap "
                 "(a step over 1.5 median steps) splits the messages, the longest stretch is analysed; "
                 "a reordered stamp is refused")
      ->check(CLI::IsMember({"header", "receive"}))
      ->type_name("header|receive");
}

}  // namespace

std::vector<io::ImuAxis> parse_axes(const std::string& text) {
  using io::ImuAxis;
  if (text.empty() || text == "gyro") return {ImuAxis::gx, ImuAxis::gy, ImuAxis::gz};
  if (text == "accel") return {ImuAxis::ax, ImuAxis::ay, ImuAxis::az};
  if (text == "all") return {ImuAxis::gx, ImuAxis::gy, ImuAxis::gz, ImuAxis::ax, ImuAxis::ay, ImuAxis::az};
  for (std::size_t k = 0; k < io::kImuAxes; ++k)
    if (text == io::name(static_cast<ImuAxis>(k))) return {static_cast<ImuAxis>(k)};
  throw UsageError("--axis " + text::shown(text) + ": choose gx, gy, gz, ax, ay, az, gyro, accel or all");
}

io::RecordReadOptions RecordOptions::read_options() const {
  io::RecordReadOptions o;
  o.format = io::parse_record_format(format);
  o.data_column = column;
  o.time_column = time_column;
  o.time_unit = time_unit;
  o.decimal_comma = decimal_comma;
  o.sample_rate_hz = rate_hz;
  o.time_tolerance = time_tolerance;
  o.kind = input_kind == "angle" ? SampleKind::angle : SampleKind::rate;
  o.unit = units;
  return o;
}

void add_record_options(CLI::App& app, RecordOptions& o) {
  const double kHuge = std::numeric_limits<double>::infinity();
  app.add_option("--start", o.start_s,
                 "analyse from this time on, s from the record's first sample (default 0); must lie "
                 "within the record")
      ->check(real_in(0.0, kHuge))
      ->type_name("S");
  app.add_option("--end", o.end_s,
                 "analyse up to this time, s from the record's first sample, > --start (default: the "
                 "end); at most the record's length")
      ->check(real_in(0.0, kHuge, End::open))
      ->type_name("S");
  app.add_option("FILE", o.path,
                 "record to analyse, or - for standard input. Formats: CSV with a header, "
                 "whitespace-separated text (one or more numeric columns, '#' comments "
                 "skipped), raw little-endian float64 (.f64); or an IMU bag, recognised by its "
                 "content: ROS 1 .bag, ROS 2 .db3 or .mcap, or a ROS 2 bag directory (see --topic, "
                 "--axis, --time)")
      ->required()
      ->check(non_empty(Default::none));
  app.add_option("--format", o.format,
                 "input format: auto (by the name: .f64, .csv; else by the content), csv, "
                 "text, f64 (standard input holding float64 needs --format f64)")
      ->check(CLI::IsMember({"auto", "csv", "text", "f64"}))
      ->capture_default_str();
  app.add_option("--rate", o.rate_hz,
                 "sample rate in Hz; needed when the file has no time column (f64, "
                 "single-column text). With a time column the two must agree. Default: "
                 "from the time column")
      ->check(real_in(0.0, kMaxRateHz, End::open))
      ->type_name("HZ");
  app.add_option("--column", o.column,
                 "data column, by header name or 1-based index. Default: the first column "
                 "that is not the time column (a headerless file of several columns needs it)")
      ->check(non_empty())
      ->type_name("NAME|N");
  app.add_option("--time-column", o.time_column,
                 "time column, by name or 1-based index, or 'none' to ignore it. Default: the "
                 "column named t, time, timestamp or stamp, with an optional unit (t_ms, "
                 "time_us, timestamp_ns, 'time [s]', 'time (ms)'), or time* (seconds); "
                 "case-insensitive. Its values are converted to seconds; two such columns are "
                 "ambiguous")
      ->check(non_empty())
      ->type_name("NAME|N|none");
  app.add_option("--time-unit", o.time_unit,
                 "unit of the time column's values (s, ms, us, ns, min, h), overriding its "
                 "name's. Default: the unit the name states, else seconds; a column that "
                 "states none and holds values past 1e11 (ns since 1970, as ROS writes) is "
                 "refused with the unit to give here")
      ->check(non_empty())
      ->type_name("UNIT");
  app.add_flag("--decimal-comma", o.decimal_comma,
               "the numbers are written with a decimal comma (0,0013); cells are then "
               "separated by ';', tabs or blanks. Without it such a file is refused");
  app.add_option("--time-tolerance", o.time_tolerance,
                 "largest relative difference of a time step from the expected step (the "
                 "median of the first 1000 steps), plus 8 ulp of the timestamps for their "
                 "rounding; non-uniform or non-increasing timestamps are an error")
      ->check(real_in(1e-12, 0.5))
      ->capture_default_str();
  app.add_option("--input-kind", o.input_kind,
                 "rate: angular rate or fractional frequency samples (averages over each "
                 "interval); angle: integrated angle or phase samples")
      ->check(CLI::IsMember({"rate", "angle"}))
      ->capture_default_str();
  app.add_option("--units", o.units,
                 "unit of the samples. rate: " + join(units::symbols(units::Dimension::rate)) +
                     ", or 1 (dimensionless, e.g. fractional frequency); angle: " +
                     join(units::symbols(units::Dimension::angle)) +
                     ", or s (phase of fractional frequency; 1 means the same). Default: named "
                     "by the column ('rate_x_rad_s' or 'rate [rad/s]' -> rad/s, 'x_deg_h' -> "
                     "deg/h, 'x_dps' -> deg/s), else rad/s (rate) or rad (angle)")
      ->check(unit_name())
      ->type_name("UNIT");
  app.add_option("--output-units", o.output_units,
                 "rate unit to report results in (e.g. deg/h, deg/s, rad/s; 1 for "
                 "dimensionless data); TDEV goes to the angle unit it integrates to (deg/h -> "
                 "deg). Default: the input's unit (the --plot picture: deg/h)")
      ->check(rate_unit_name())
      ->type_name("UNIT");
  add_bag_options(app, o);
}

namespace {

/// Keeps the samples of [start_s, end_s) (times counted from the first sample, n * tau0).
/// The options' own rules were checked before (check_record_options); what is left is
/// the record's length, which only the file shows (exit 1). Returns the index of the
/// first sample kept.
std::size_t select_stretch(io::Record& record, const RecordOptions& o) {
  if (!o.start_s && !o.end_s) return 0;
  auto& values = record.series.values;
  const double tau0 = record.series.sample_interval_s;
  const double length_s = static_cast<double>(values.size()) * tau0;
  const double start_s = o.start_s.value_or(0.0);
  const double end_s = o.end_s.value_or(length_s);
  if (start_s >= length_s)
    throw InputError("must lie in [0, " + text::number(length_s, 10) + ") s, the record's length",
                     {.source = o.path, .key = "--start", .value = text::number(start_s, 10)});
  if (end_s > length_s * (1 + 1e-12))
    throw InputError("must lie in (--start, " + text::number(length_s, 10) + "] s, the record's length",
                     {.source = o.path, .key = "--end", .value = text::number(end_s, 10)});
  const auto first = static_cast<std::size_t>(std::ceil(start_s / tau0 - 1e-9));
  const auto last = std::min(values.size(), static_cast<std::size_t>(std::floor(end_s / tau0 + 1e-9)));
  if (last <= first)
    throw InputError("the stretch [" + text::number(start_s, 10) + ", " + text::number(end_s, 10) + ") s holds no sample (tau0 = " +
                         text::number(tau0, 10) + " s)",
                     o.end_s ? ErrorContext{.source = o.path, .key = "--end", .value = text::number(end_s, 10)}
                             : ErrorContext{.source = o.path, .key = "--start", .value = text::number(start_s, 10)});
  values = std::vector<double>(values.begin() + static_cast<std::ptrdiff_t>(first),
                               values.begin() + static_cast<std::ptrdiff_t>(last));
  return first;
}
}  // namespace

void check_record_options(const RecordOptions& o) {
  if (o.start_s && o.end_s && !(*o.end_s > *o.start_s))
    throw UsageError("--end " + text::number(*o.end_s, 10) + " s must be after --start " + text::number(*o.start_s, 10) + " s");
}

LoadedRecord load_record(const RecordOptions& options) {
  check_record_options(options);
  LoadedRecord loaded;
  try {
    loaded.record = io::read_record(options.path, options.read_options());
    loaded.first_sample = select_stretch(loaded.record, options);
  } catch (const InputError& e) {
    // The reader checks --units against --input-kind before it reads a byte: two
    // options that conflict, a usage error.
    if (e.context().source == "--units" && e.context().line == 0) throw UsageError(e.what());
    throw;
  }
  loaded.phase = analysis::record_phase(loaded.record.series, loaded.source());
  return loaded;
}

namespace {

/// The options of text records that have no meaning for a bag (usage errors there).
void check_no_record_options_on_bag(const RecordOptions& o, std::string_view format) {
  const std::vector<std::pair<const char*, bool>> given{
      {"--format", o.format != "auto"},      {"--rate", o.rate_hz != 0.0},
      {"--column", !o.column.empty()},       {"--time-column", !o.time_column.empty()},
      {"--time-unit", !o.time_unit.empty()}, {"--decimal-comma", o.decimal_comma},
      {"--input-kind", o.input_kind != "rate"}, {"--units", !o.units.empty()}};
  for (const auto& [option, is_given] : given)
    if (is_given)
      throw UsageError(std::string(option) + " applies to CSV, text and f64 records, but " + text::shown(o.path) +
                       " is a " + std::string(format) +
                       " bag (its messages name their axes, times and units; see --topic, --axis, --time)");
}

/// The messages of the analysed stretch of one axis as a rate record in the message's
/// SI unit: rad/s for angular velocity, m/s^2 for linear acceleration.
LoadedRecord axis_record(std::vector<double>&& values, io::ImuAxis axis, const io::StampReport& stamps,
                         const RecordOptions& o) {
  values.erase(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(stamps.first));
  values.resize(stamps.count);
  LoadedRecord loaded;
  io::Record& record = loaded.record;
  record.series.values = std::move(values);
  record.series.sample_interval_s = stamps.sample_interval_s;
  record.series.kind = SampleKind::rate;
  record.series.unit = io::is_gyro(axis) ? units::find_unit("rad/s", units::Dimension::rate)
                                         : units::find_unit("m/s^2", units::Dimension::acceleration);
  record.series.name = std::string(io::name(axis));
  record.info.source = o.path;
  record.info.data_column = record.series.name;
  record.info.unit_origin = io::RecordInfo::UnitOrigin::default_unit;
  loaded.first_sample = select_stretch(record, o);
  loaded.phase = analysis::record_phase(record.series, loaded.source());
  return loaded;
}

std::vector<LoadedAxis> load_bag_axes(const RecordOptions& o, io::BagFormat format) {
  check_no_record_options_on_bag(o, io::name(format));
  const std::vector<io::ImuAxis> axes = parse_axes(o.axis);
  io::BagReadOptions read;
  read.topic = o.topic;
  read.axes = axes;
  read.time = o.bag_time == "receive" ? io::BagTime::receive : io::BagTime::header;
  io::ImuSamples samples = io::read_imu_bag(o.path, read);
  if (samples.fell_back_to_receive_time)
    std::cerr << "gyronoise: warning: " << o.path << ", topic " << samples.topic
              << ": every header.stamp is zero; the bag's record times are used (--time receive)\n";
  io::StampReport stamps = io::analyse_stamps(samples.time_ns, o.path, samples.topic);
  stamps.fell_back_to_receive_time = samples.fell_back_to_receive_time;
  std::vector<std::int64_t>().swap(samples.time_ns);
  std::cerr << "gyronoise: " << o.path << ", topic " << samples.topic << ": " << stamps.summary() << "\n";
  std::vector<LoadedAxis> loaded;
  for (std::size_t k = 0; k < axes.size(); ++k) {
    LoadedAxis a;
    a.axis = std::string(io::name(axes[k]));
    a.topic = samples.topic;
    a.accelerometer = !io::is_gyro(axes[k]);
    a.record = axis_record(std::move(samples.values[k]), axes[k], stamps, o);
    a.bag_format = std::string(io::name(format));
    a.stamps = stamps;
    loaded.push_back(std::move(a));
  }
  return loaded;
}

}  // namespace

std::vector<LoadedAxis> load_axes(const RecordOptions& options) {
  check_record_options(options);
  const std::optional<io::BagFormat> format = options.path == "-" ? std::nullopt : io::detect_bag_format(options.path);
  if (format) return load_bag_axes(options, *format);
  if (options.bag_options_given())
    throw UsageError(std::string(!options.topic.empty() ? "--topic" : !options.axis.empty() ? "--axis" : "--time") +
                     " applies to bags (ROS 1 .bag, ROS 2 .db3 / .mcap or bag directory), but " +
                     text::shown(options.path) + " is not one");
  std::vector<LoadedAxis> loaded(1);
  loaded.front().record = load_record(options);
  return loaded;
}

analysis::AllanCurve LoadedRecord::curve(analysis::Estimator e, const analysis::AllanOptions& options) const {
  analysis::check_record_length(e, series(), source());
  return about(e, [&] {
    return analysis::allan(e, phase, series().sample_interval_s, series().rate_unit(), options);
  });
}

void LoadedRecord::rethrow_naming_record(const InputError& error, analysis::Estimator e) const {
  if (!error.context().source.empty()) throw error;
  ErrorContext context = error.context();
  context.source = source();
  throw InputError(error.rule() + " [" + std::string(analysis::name(e)) + ", " +
                       std::to_string(series().values.size()) + " samples]",
                   context);
}

ResultUnits result_units(const TimeSeries& record, const std::string& output_units) {
  // The record's own units: an estimate on phase x in the record's phase unit comes out
  // per second; for a rate record x = tau0 * y is in (rate unit) * s. Either way one SI
  // factor, the sample unit's, turns both kinds of result into SI (rad/s and rad, or 1 and s).
  const double to_si = record.unit.to_si;
  const units::Unit native_rate = record.rate_unit();
  ResultUnits r;
  r.rate = native_rate;
  if (!output_units.empty()) {
    const units::Unit* wanted = try_unit(output_units, native_rate.dimension);
    if (!wanted) {
      try {
        units::find_unit(output_units);
      } catch (const InputError& e) {  // not a unit at all
        throw InputError(e.rule(), {.source = "--output-units", .value = output_units});
      }
      const bool dimensionless = native_rate.dimension == units::Dimension::dimensionless;
      throw InputError(
          dimensionless ? "results of a dimensionless record are dimensionless: the only output "
                          "unit is 1"
                        : "not a rate unit; results of this record can be reported in: " +
                              join(units::symbols(units::Dimension::rate)),
          {.source = "--output-units", .value = output_units});
    }
    r.rate = *wanted;
  }
  r.angle = record.kind == SampleKind::angle && output_units.empty() ? record.unit
                                                                      : units::angle_unit_of_rate(r.rate);
  r.rate_factor = to_si / r.rate.to_si;
  r.angle_factor = to_si / r.angle.to_si;
  return r;
}

}  // namespace gyronoise::cli
