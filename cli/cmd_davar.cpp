// gyronoise davar: the dynamic Allan variance of a record (Galleani and Tavella 2009;
// the seed paper's DAVAR and PID-DAVAR, its sections 3 and 4), with coefficient tracks.
//
// Loads the record with its phase (record_options.hpp, LoadedRecord: every record option
// of `gyronoise allan`), chooses the windows (fixed, analysis::fixed_windows; or adaptive,
// the PID law of analysis::adaptive_windows), computes the surface (analysis::davar), fits
// each window's curve (analysis::coefficient_tracks) and writes a summary table, the
// surface as CSV or everything as JSON (io/davar_output.hpp) to standard output, the files
// of --out DIR, and the pictures (plots/davar_plot.hpp). The outputs are checked before
// the work (io/output_target.hpp); each file and picture is written atomically.
//
// Lengths on the command line (--window, --step, --window-bounds, --initial-window) are
// sample counts ("1001") or seconds ("30s"), by the rules of analysis/davar_lengths.hpp
// (the Python davar() follows the same). A window in seconds becomes the nearest odd
// number of samples, 2 floor(T / (2 tau0)) + 1 (a tie, T / tau0 even, goes up); a step
// in seconds the nearest whole number of samples. What the typed text breaks by itself
// (an even or too short sample count, a step of 0, gains that are not three finite
// numbers) is a usage error (exit 2); what needs the record (a window longer than the
// record, seconds that round below 3 samples, a truth of another rate) is exit 1.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/davar_adaptive.hpp"
#include "gyronoise/analysis/davar_lengths.hpp"
#include "gyronoise/analysis/davar_tracks.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/io/davar_output.hpp"
#include "gyronoise/io/output_target.hpp"
#include "gyronoise/io/truth_json.hpp"
#include "gyronoise/plots/davar_plot.hpp"
#include "option_checks.hpp"
#include "record_truth.hpp"
#include "record_options.hpp"

namespace gyronoise::cli {
namespace {

struct DavarArgs {
  RecordOptions record;
  std::string window = "adaptive";
  std::string step = "auto";
  std::string placement = "inside";
  std::string taus = "octave";
  std::string estimator = "oadev";
  double confidence = 0.683;
  std::string noise_id = "auto";
  std::string edf_model = "sampled";
  std::string tracks = "N,B,K";
  double track_confidence = 0.95;
  std::string index = "noise-ratio";
  std::string pid;             // "": the tuned gains of --index
  std::optional<double> set_point;
  std::string window_bounds;   // "": the defaults of docs/pid-davar.md
  std::string initial_window;  // "": the default of docs/pid-davar.md
  std::string truth_file;
  std::string output = "table";
  std::string out_dir;
  std::string plot_surface, plot_heatmap, plot_window, plot_tracks, plots_dir;
  int threads = 1;
  CLI::App* app = nullptr;
};

// -------- lengths (samples or seconds: analysis/davar_lengths.hpp) and gains

using analysis::LengthKind;

/// --pid KP,KI,KD: three finite numbers (analysis::parse_pid_gains).
const ErrorContext kPidOption{.key = "--pid"};

/// A length's errors that need the record name the record and the option.
ErrorContext on_record(const LoadedRecord& r, const char* option) { return {.source = r.source(), .key = option}; }

bool adaptive(const DavarArgs& a) { return a.window == "adaptive"; }

/// Tracks fit the five-term model of the Allan variance: with --estimator ohdev they are
/// off unless asked for, and asking for them is refused (check_usage).
bool tracks_on(const DavarArgs& a) { return a.tracks != "none" && a.estimator != "ohdev"; }

// -------- the rules between options (usage, exit 2)

void check_usage(const DavarArgs& a) {
  check_record_options(a.record);
  if (!adaptive(a))
    for (const char* o : {"--pid", "--set-point", "--window-bounds", "--initial-window"})
      if (a.app->count(o) > 0)
        throw UsageError(std::string(o) + " sets the PID law of an adaptive window; it needs --window adaptive");
  if (a.estimator == "ohdev" && a.app->count("--tracks") > 0 && a.tracks != "none")
    throw UsageError("--tracks fits the five-term model of the Allan variance, which --estimator ohdev does not "
                     "estimate; use --estimator oadev, or --tracks none");
  if (!tracks_on(a) && a.app->count("--plot-tracks") > 0)
    throw UsageError("--plot-tracks draws the coefficient tracks, which " +
                     std::string(a.tracks == "none" ? "--tracks none" : "--estimator ohdev") + " turns off");
}

// -------- outputs

struct Pictures {
  std::string surface, heatmap, window, tracks;
};

Pictures picture_paths(const DavarArgs& a) {
  Pictures p{a.plot_surface, a.plot_heatmap, a.plot_window, a.plot_tracks};
  if (a.plots_dir.empty()) return p;
  const std::filesystem::path dir(a.plots_dir);
  if (p.surface.empty()) p.surface = (dir / "davar-surface.png").string();
  if (p.heatmap.empty()) p.heatmap = (dir / "davar-heatmap.png").string();
  if (p.window.empty()) p.window = (dir / "davar-window.png").string();
  if (p.tracks.empty() && tracks_on(a)) p.tracks = (dir / "davar-tracks.png").string();
  return p;
}

/// Whether the directory of `path` exists already (--out and --plots create theirs later).
bool directory_exists(const std::string& path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return std::filesystem::is_directory(dir.empty() ? std::filesystem::path(".") : dir);
}

/// Every output checked before the work: directories, kinds, two naming one file.
void check_outputs(const DavarArgs& a, const Pictures& p) {
  for (const std::string* dir : {&a.out_dir, &a.plots_dir})
    if (!dir->empty()) io::check_output_directory(*dir);
  std::vector<std::pair<std::string, std::string>> outputs{
      {"--plot-surface", p.surface}, {"--plot-heatmap", p.heatmap}, {"--plot-window", p.window}, {"--plot-tracks", p.tracks}};
  if (!a.out_dir.empty())
    for (const auto& f : io::davar_file_paths(a.out_dir, tracks_on(a))) outputs.emplace_back("--out", f.string());
  io::check_distinct_outputs(outputs);
  for (const auto& [option, path] : outputs)
    if (!path.empty() && directory_exists(path)) io::check_output_target(path);
}

void make_directory(const std::string& dir) {
  if (dir.empty()) return;
  io::check_output_directory(dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError("cannot create the output directory" + (ec ? ": " + ec.message() : ""), {.source = dir});
}

// -------- the analysis

analysis::Estimator estimator(const DavarArgs& a) { return analysis::parse_estimator(a.estimator); }

analysis::DavarOptions davar_options(const DavarArgs& a) {
  analysis::DavarOptions o;
  o.estimator = estimator(a);
  o.taus = analysis::TauGrid::parse(a.taus);
  o.confidence = a.confidence;
  o.noise = parse_noise_id(a.noise_id);
  o.edf_model = a.edf_model == "stable32" ? analysis::EdfModel::stable32 : analysis::EdfModel::sampled_phase;
  o.threads = a.threads;
  o.validate();
  return o;
}

/// Sample intervals of the record: the rate samples, or the angle readings less one.
long intervals(const LoadedRecord& r) { return static_cast<long>(r.phase.size()) - 1; }

/// The rate samples the fluctuation index is computed on: a rate record's samples, an
/// angle record's first differences over tau0.
std::vector<double> rate_samples(const LoadedRecord& r) {
  const TimeSeries& s = r.series();
  return s.kind == SampleKind::rate ? s.values : analysis::angle_rate_samples(s.values, s.sample_interval_s);
}

/// An InputError of the adaptive law names its option by field: name the CLI option and the record.
[[noreturn]] void rethrow_as_option(const InputError& error, const std::string& source) {
  static const std::pair<const char*, const char*> kOptions[] = {{"gains", "--pid"},
                                                                 {"set_point", "--set-point"},
                                                                 {"window_bounds", "--window-bounds"},
                                                                 {"initial_length", "--initial-window"},
                                                                 {"step", "--step"},
                                                                 {"window", "--window"}};
  ErrorContext c = error.context();
  for (const auto& [field, option] : kOptions)
    if (c.key == field) c.key = option;
  if (c.source.empty()) c.source = source;
  throw InputError(error.rule(), c);
}

struct ChosenWindows {
  std::vector<analysis::DavarWindow> windows;
  std::vector<double> index;
  std::string rule;
  long step = 1;
};

ChosenWindows fixed(const DavarArgs& a, const LoadedRecord& r, analysis::WindowPlacement placement,
                    analysis::FluctuationIndex index) {
  const double tau0 = r.series().sample_interval_s;
  const long n = intervals(r);
  const long length = analysis::fixed_window_samples(analysis::parse_length(a.window, "--window", LengthKind::window),
                                                     tau0, n, on_record(r, "--window"));
  ChosenWindows c;
  c.step = a.step == "auto" ? analysis::auto_fixed_step(n)
                            : analysis::step_samples(analysis::parse_length(a.step, "--step", LengthKind::step), tau0,
                                                     on_record(r, "--step"));
  try {
    c.windows = analysis::fixed_windows(n, length, c.step, placement);
  } catch (const InputError& e) {
    rethrow_as_option(e, r.source());
  }
  try {
    c.index = analysis::fixed_window_index(rate_samples(r), tau0, c.windows, index, length, c.step, placement);
  } catch (const InputError& e) {  // a constant window has no kurtosis, ...
    rethrow_as_option(e, r.source());
  }
  c.rule = "fixed, " + std::to_string(length) + " samples (" + text::number(static_cast<double>(length) * tau0, 6) + " s)";
  return c;
}

analysis::AdaptiveWindowOptions adaptive_options(const DavarArgs& a, const LoadedRecord& r,
                                                 analysis::WindowPlacement placement, analysis::FluctuationIndex index) {
  const double tau0 = r.series().sample_interval_s;
  analysis::AdaptiveWindowOptions o;
  o.index = index;
  if (!a.pid.empty()) o.gains = analysis::parse_pid_gains(a.pid, kPidOption);
  o.set_point = a.set_point;
  o.placement = placement;
  if (!a.initial_window.empty())
    o.initial_length = analysis::window_samples(
        analysis::parse_length(a.initial_window, "--initial-window", LengthKind::window), tau0,
        on_record(r, "--initial-window"));
  if (!a.window_bounds.empty()) {
    const auto [low, high] = analysis::parse_window_bounds(a.window_bounds, "--window-bounds");
    o.min_length = analysis::window_samples(low, tau0, on_record(r, "--window-bounds"));
    o.max_length = analysis::window_samples(high, tau0, on_record(r, "--window-bounds"));
  }
  if (a.step != "auto")
    o.step = analysis::step_samples(analysis::parse_length(a.step, "--step", LengthKind::step), tau0,
                                    on_record(r, "--step"));
  return o;
}

ChosenWindows adaptive_trace(const DavarArgs& a, const LoadedRecord& r, analysis::WindowPlacement placement,
                             analysis::FluctuationIndex index) {
  const double tau0 = r.series().sample_interval_s;
  ChosenWindows c;
  try {
    analysis::AdaptiveTrace trace = analysis::adaptive_windows(rate_samples(r), tau0, adaptive_options(a, r, placement, index));
    const analysis::AdaptiveWindowOptions& o = trace.options;  // every default filled
    c.windows = std::move(trace.windows);
    c.index = std::move(trace.index);
    c.step = o.step.value_or(1);
    c.rule = analysis::describe_law(o);
  } catch (const InputError& e) {
    rethrow_as_option(e, r.source());
  }
  return c;
}

ChosenWindows choose_windows(const DavarArgs& a, const LoadedRecord& r) {
  const analysis::WindowPlacement placement = analysis::parse_window_placement(a.placement);
  const analysis::FluctuationIndex index = analysis::parse_fluctuation_index(a.index);
  return adaptive(a) ? adaptive_trace(a, r, placement, index) : fixed(a, r, placement, index);
}

std::optional<analysis::CoefficientTracks> fit_tracks(const DavarArgs& a, const analysis::DavarSurface& surface,
                                                      const LoadedRecord& r) {
  if (!tracks_on(a)) return std::nullopt;
  analysis::TrackOptions o;
  o.terms = parse_terms(a.tracks, "--tracks");
  o.fit.confidence = a.track_confidence;
  o.threads = a.threads;
  o.validate();
  return r.about(estimator(a), [&] { return analysis::coefficient_tracks(surface, o); });
}

// -------- truth

struct TruthOverlay {
  simulator::Truth truth;
  std::string axis;
};


std::optional<TruthOverlay> read_truth(const DavarArgs& a, const LoadedRecord& r) {
  if (a.truth_file.empty()) return std::nullopt;
  io::TruthFile file = io::read_truth_json(a.truth_file);
  check_truth_matches(file.truth, r, a.record.start_s || a.record.end_s, a.truth_file);
  TruthOverlay overlay{.truth = std::move(file.truth), .axis = {}};
  file.truth = overlay.truth;  // truth_axis reads the axes
  overlay.axis = truth_axis(file, r, a.truth_file);
  return overlay;
}

// -------- report and pictures

io::DavarReport build_report(const DavarArgs& a, const LoadedRecord& r, const ChosenWindows& w,
                             const analysis::DavarSurface& surface, std::optional<analysis::CoefficientTracks> tracks) {
  const TimeSeries& s = r.series();
  const ResultUnits units = result_units(s, a.record.output_units);
  io::DavarReport report;
  report.source = r.source();
  report.data_column = r.record.info.data_column;
  report.input_kind = s.kind;
  report.input_unit = std::string(s.unit.symbol);
  report.samples = static_cast<long>(s.values.size());
  report.sample_interval_s = s.sample_interval_s;
  report.time_offset_s = static_cast<double>(r.first_sample) * s.sample_interval_s;
  report.window_rule = w.rule;
  report.placement = analysis::parse_window_placement(a.placement);
  report.step_samples = w.step;
  report.confidence = a.confidence;
  report.surface = analysis::in_unit(surface, units.rate);
  report.deviation_unit = std::string(units.rate.symbol);
  report.index_name = a.index;
  report.index = w.index;
  report.tracks = std::move(tracks);
  return report;
}

/// Pictures are in --output-units when given, else in deg/h as every picture of the tool
/// (plots::default_deviation_unit); dimensionless data in its own unit.
units::Unit picture_unit(const DavarArgs& a, const LoadedRecord& r) {
  const units::Unit native = r.series().rate_unit();
  if (!a.record.output_units.empty()) return result_units(r.series(), a.record.output_units).rate;
  const units::Unit& standard = plots::default_deviation_unit();
  return standard.dimension == native.dimension ? standard : native;
}

void draw_pictures(const DavarArgs& a, const Pictures& paths, const io::DavarReport& report,
                   const analysis::DavarSurface& surface, const LoadedRecord& r,
                   const std::optional<TruthOverlay>& truth) {
  if (paths.surface.empty() && paths.heatmap.empty() && paths.window.empty() && paths.tracks.empty()) return;
  make_directory(a.plots_dir);
  const units::Unit unit = picture_unit(a, r);
  const analysis::DavarSurface drawn = analysis::in_unit(surface, unit);
  plots::DavarPicture p;
  p.surface = &drawn;
  p.deviation_unit = std::string(unit.symbol);
  for (std::size_t k = 0; k < report.surface.windows.size(); ++k) p.times_s.push_back(report.time_s(k));
  p.index = report.index;
  p.index_name = report.index_name;
  if (report.tracks) p.tracks = &*report.tracks;
  if (truth) {
    p.truth = &truth->truth;
    p.truth_axis = truth->axis;
  }
  const std::string name = r.source() == "-" ? "standard input" : std::filesystem::path(r.source()).filename().string();
  p.title = "gyronoise davar: " + name + ", " + r.record.info.data_column;
  if (!paths.surface.empty()) plots::plot_davar_surface(paths.surface, p);
  if (!paths.heatmap.empty()) plots::plot_davar_heatmap(paths.heatmap, p);
  if (!paths.window.empty()) plots::plot_davar_window(paths.window, p);
  if (!paths.tracks.empty()) plots::plot_davar_tracks(paths.tracks, p);
}

/// --out DIR: the files of the record; a bag of several axes, one directory DIR/<axis> each.
template <class Runs>
void write_out_dir(const DavarArgs& a, const std::vector<LoadedAxis>& axes, const Runs& runs) {
  make_directory(a.out_dir);
  if (axes.size() == 1) {
    io::write_davar_directory(a.out_dir, runs.front().report);
    return;
  }
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const std::string dir = (std::filesystem::path(a.out_dir) / axes[k].axis).string();
    make_directory(dir);
    io::write_davar_directory(dir, runs[k].report);
  }
}

/// Everything of one analysed record: its surface, its report.
struct AxisRun {
  io::DavarReport report;
  analysis::DavarSurface surface;
};

/// The coefficient tracks are fitted with the gyro's five-term model (davar_tracks.hpp):
/// an accelerometer axis gets none unless --tracks asks (which the fit then refuses).
bool tracks_for(const DavarArgs& a, const LoadedAxis& axis) {
  return !axis.accelerometer || a.app->count("--tracks") > 0;
}

AxisRun run_axis(const DavarArgs& a, const analysis::DavarOptions& options, const LoadedAxis& axis) {
  const LoadedRecord& record = axis.record;
  const ChosenWindows windows = choose_windows(a, record);
  analysis::DavarSurface surface = record.about(options.estimator, [&] {
    return analysis::davar(record.phase, record.series().sample_interval_s, record.series().rate_unit(),
                           windows.windows, options);
  });
  auto tracks = tracks_for(a, axis) ? fit_tracks(a, surface, record) : std::nullopt;
  io::DavarReport report = build_report(a, record, windows, surface, std::move(tracks));
  return {std::move(report), std::move(surface)};
}

/// A bag of several axes: pictures and a truth overlay are drawn for one axis only.
void check_bag_axes(const DavarArgs& a, const Pictures& pictures, std::size_t axes) {
  if (axes < 2) return;
  if (!a.truth_file.empty()) throw UsageError("--truth describes one record; choose one axis with --axis");
  if (!pictures.surface.empty() || !pictures.heatmap.empty() || !pictures.window.empty() || !pictures.tracks.empty())
    throw UsageError("the pictures show one axis; choose it with --axis (gx, gy, ...)");
}

int run_davar(const DavarArgs& a) {
  check_usage(a);
  const Pictures pictures = picture_paths(a);
  check_outputs(a, pictures);
  const analysis::DavarOptions options = davar_options(a);
  const std::vector<LoadedAxis> axes = load_axes(a.record);
  const bool bag = axes.front().stamps.has_value();
  check_bag_axes(a, pictures, axes.size());
  const std::optional<TruthOverlay> truth = read_truth(a, axes.front().record);
  std::vector<AxisRun> runs;
  for (const LoadedAxis& axis : axes) runs.push_back(run_axis(a, options, axis));
  const io::DavarOutputFormat format = io::parse_davar_output_format(a.output);
  std::string text;
  if (bag) {
    io::BagDavarReport report{axes.front().record.source(), axes.front().bag_format, axes.front().topic,
                              *axes.front().stamps, {}};
    for (std::size_t k = 0; k < axes.size(); ++k) report.axes.push_back({axes[k].axis, runs[k].report});
    text = io::format_davar_bag(report, format);
  } else {
    text = io::format_davar(runs.front().report, format);
  }
  draw_pictures(a, pictures, runs.front().report, runs.front().surface, axes.front().record, truth);
  if (!a.out_dir.empty()) write_out_dir(a, axes, runs);
  std::cout << text << std::flush;
  return 0;
}

// -------- options

CLI::Validator length_check(const char* key, LengthKind kind) {
  return parsed_by([key, kind](const std::string& t) { analysis::parse_length(t, key, kind); }, "SAMPLES|SECONDSs");
}

void add_window_options(CLI::App& sub, DavarArgs& a) {
  sub.add_option("--window", a.window,
                 "window length: an odd sample count (1001), seconds (30s: the nearest odd count, "
                 "2 floor(T / (2 tau0)) + 1), or adaptive (the seed's PID-DAVAR: the window shortens where "
                 "the fluctuation index rises; its gains, set-point, bounds and L0 are the tuned defaults "
                 "of docs/pid-davar.md unless --pid, --set-point, --window-bounds, --initial-window say "
                 "otherwise). Default adaptive, the seed's method")
      ->check(parsed_by([](const std::string& t) {
        if (t != "adaptive") analysis::parse_length(t, "--window", LengthKind::window);
      }, "L|Ts|adaptive"))
      ->capture_default_str();
  sub.add_option("--step", a.step,
                 "samples (10) or seconds (0.1s, the nearest whole count) between analysis times. Default "
                 "auto: fixed windows about 1000 analysis times over the record (what a picture resolves; "
                 "step 1 on request); adaptive windows the step the PID gains were tuned for "
                 "(docs/pid-davar.md), since the law moves the window once per step")
      ->check(parsed_by([](const std::string& t) {
        if (t != "auto") analysis::parse_length(t, "--step", LengthKind::step);
      }, "auto|N|Ts"))
      ->capture_default_str();
  sub.add_option("--placement", a.placement,
                 "windows near the ends: inside (analysis times only where the centred window lies in the "
                 "record) or shifted (analysis times over the whole record, the end windows moved inwards; "
                 "windows.csv keeps each window's centre). docs/davar.md")
      ->check(CLI::IsMember({"inside", "shifted"}))
      ->capture_default_str();
  sub.add_option("--index", a.index,
                 "fluctuation index of each window (the PID's input; also reported for fixed windows): "
                 "noise-ratio (this project's, invariant to the gyro's bias and scale), kurtosis (the seed's "
                 "Figure 6), paper (the seed's Eq. 26 as printed: standard deviation minus mean). docs/pid-davar.md")
      ->check(CLI::IsMember({"noise-ratio", "kurtosis", "paper"}))
      ->capture_default_str();
  sub.add_option("--pid", a.pid,
                 "adaptive: gains KP,KI,KD of the incremental law (window samples per unit of the index). "
                 "Default: the tuned gains of --index (docs/pid-davar.md, with the command that reproduces them)")
      ->check(parsed_by([](const std::string& t) { analysis::parse_pid_gains(t, kPidOption); }, "KP,KI,KD"));
  sub.add_option("--set-point", a.set_point,
                 "adaptive: the index value the law holds the window at (index units). Default: the tuned "
                 "set-point of --index (docs/pid-davar.md)")
      ->check(real_in(-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()))
      ->type_name("X");
  sub.add_option("--window-bounds", a.window_bounds,
                 "adaptive: shortest and longest window, MIN,MAX, each samples (odd) or seconds. Default: "
                 "docs/pid-davar.md")
      ->check(parsed_by([](const std::string& t) { analysis::parse_window_bounds(t, "--window-bounds"); }, "MIN,MAX"));
  sub.add_option("--initial-window", a.initial_window,
                 "adaptive: the first window L0, samples (odd) or seconds. Default: docs/pid-davar.md")
      ->check(length_check("--initial-window", LengthKind::window));
}

void add_estimator_options(CLI::App& sub, DavarArgs& a) {
  sub.add_option("--estimator,-e", a.estimator,
                 "oadev (overlapping Allan, the seed's DAVAR) or ohdev (overlapping Hadamard: insensitive to "
                 "a rate drift)")
      ->check(CLI::IsMember({"oadev", "ohdev"}))
      ->capture_default_str();
  sub.add_option("--taus", a.taus,
                 "averaging times of every window: octave, decade, all, log:K (each window's grid stops at "
                 "floor(L / 3) samples, the seed's Eq. 14), or a list of taus in s (each must fit the shortest "
                 "window)")
      ->check(tau_grid())
      ->capture_default_str();
  sub.add_option("--confidence", a.confidence,
                 "two-sided probability of each surface point's interval [ci_low, ci_high] (chi-square with "
                 "the Greenhall-Riley EDF, as allan); 0.683 is Stable32's default")
      ->check(confidence_level())
      ->capture_default_str();
  sub.add_option("--edf-model", a.edf_model, "EDF model of the intervals, as allan: sampled or stable32")
      ->check(CLI::IsMember({"sampled", "stable32"}))
      ->capture_default_str();
  sub.add_option("--noise-id", a.noise_id,
                 "noise type alpha behind each EDF, as allan's --noise-id: auto, stable32 or a fixed integer "
                 "alpha in -4..2")
      ->check(parsed_by([](const std::string& t) { parse_noise_id(t); }, "auto|stable32|ALPHA"))
      ->capture_default_str();
  sub.add_option("--tracks", a.tracks,
                 "coefficient tracks: the weighted fit of every window's curve with these terms (Q, N, B, K, "
                 "R), auto (terms chosen per window), or none. Default N,B,K, the seed's Figure 7: one model "
                 "for every window keeps each track one quantity; a window too short for B or K says so "
                 "(resolved 0, an upper bound) rather than drawing noise as a track")
      ->check(parsed_by([](const std::string& t) {
        if (t != "none") parse_terms(t, "--tracks");
      }, "LIST|auto|none"))
      ->capture_default_str();
  sub.add_option("--track-confidence", a.track_confidence,
                 "two-sided probability of each coefficient's interval (as fit's --confidence)")
      ->check(confidence_level())
      ->capture_default_str();
  sub.add_option("--threads", a.threads, "worker threads; the results are identical for every count")
      ->check(integer_in(1, 256))
      ->capture_default_str();
}

void add_output_options(CLI::App& sub, DavarArgs& a) {
  sub.add_option("--truth", a.truth_file,
                 "a simulator's truth.json for this record: its piecewise coefficients and burst spans are "
                 "drawn on the pictures (its sample rate and duration must be the record's)")
      ->type_name("truth.json");
  sub.add_option("--output", a.output,
                 "standard output: table (a summary: windows, taus, time range, median deviation per tau, per "
                 "coefficient its median track and the windows resolving it), csv (the surface in long form: "
                 "t_s,window_samples,tau_s,m,n,deviation [U],ci_low [U],ci_high [U],edf,alpha) or json "
                 "(everything, column arrays)")
      ->check(CLI::IsMember({"table", "csv", "json"}))
      ->capture_default_str();
  sub.add_option("--out", a.out_dir,
                 "also write DIR/surface.csv, DIR/windows.csv (t_s,window_samples,index,window_centre_s), "
                 "DIR/tracks.csv (t_s,window_s, per coefficient value, ci_low, ci_high in its conventional "
                 "unit and resolved) and DIR/davar.json; each replaced atomically, all complete before the "
                 "first is renamed")
      ->type_name("DIR");
  const std::string units = "; deviations in --output-units if given, else deg/h";
  sub.add_option("--plot-surface", a.plot_surface,
                 "draw the surface, deviation over time and tau (log), as a 3-D pm3d surface (the seed's "
                 "Figure 5) to FILE.png or FILE.svg" + units)
      ->check(picture_name());
  sub.add_option("--plot-heatmap", a.plot_heatmap, "draw the surface as a heat map over time and tau" + units)
      ->check(picture_name());
  sub.add_option("--plot-window", a.plot_window,
                 "draw the window length (samples) and the fluctuation index against time (the seed's Figure 6)")
      ->check(picture_name());
  sub.add_option("--plot-tracks", a.plot_tracks,
                 "draw the coefficient tracks with their interval bands in conventional units, unresolved "
                 "windows as grey upper bounds, and the truth (the seed's Figure 7)")
      ->check(picture_name());
  sub.add_option("--plots", a.plots_dir,
                 "draw every picture not named by its own option into DIR: davar-surface.png, "
                 "davar-heatmap.png, davar-window.png, davar-tracks.png")
      ->type_name("DIR");
}

void add_davar_options(CLI::App& sub, DavarArgs& a) {
  a.app = &sub;
  add_record_options(sub, a.record);
  add_window_options(sub, a);
  add_estimator_options(sub, a);
  add_output_options(sub, a);
  sub.footer(
      "Analysis times are the times of their analysis samples from the record's first sample "
      "(t_s = (first sample of --start + centre) * tau0), so they line up with a truth's segments. "
      "The engine and the window placement: docs/davar.md; the tracks: docs/davar-tracks.md; the PID "
      "law, its index and its tuned defaults: docs/pid-davar.md.");
}

const Registrar kRegistrar{CommandSpec{
    "davar",
    "dynamic Allan variance of a record (fixed or PID-adaptive windows), with coefficient tracks N(t), B(t), K(t)",
    25,
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<DavarArgs>();
      add_davar_options(sub, *args);
      return [args] { return run_davar(*args); };
    }}};

}  // namespace
}  // namespace gyronoise::cli
