// _davar: the dynamic Allan variance surface of an array over fixed windows
// (analysis/davar.hpp, docs/davar.md; python/gyronoise/__init__.py: davar()).
//
// The window and step follow `gyronoise davar --window/--step` by the same functions
// (analysis/davar_lengths.hpp): a window is an odd sample count (at least
// analysis::kMinWindowLength) or seconds, taken to the nearest odd count
// 2 floor(T / (2 tau0)) + 1; a step is a sample count >= 1 or seconds (rounded to
// samples); step "auto" gives about 1000 analysis times over the record. An int argument
// is read as its text. The surface is analysis::davar (the fast exact engine) on the
// record's phase, its
// deviations in output_units by one factor as the CLI converts them.
//
// window "adaptive" is the CLI's PID-DAVAR (analysis/davar_adaptive.hpp, docs/pid-davar.md):
// index, gains, set-point, bounds, L0 and step as `--index --pid --set-point
// --window-bounds --initial-window --step`, each default the CLI's (the analysis layer's).
// The index of fixed windows is the CLI's too (the zero-gain law, cmd_davar.cpp). Tracks
// are analysis::coefficient_tracks of the native-unit surface, as `--tracks`, returned in
// each coefficient's conventional unit as io/davar_output writes them (docs/davar-tracks.md).
#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/davar_adaptive.hpp"
#include "gyronoise/analysis/davar_lengths.hpp"
#include "gyronoise/analysis/davar_tracks.hpp"
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "options.hpp"

namespace gyronoise::python {
namespace {

/// A length argument: an int (samples) or a str "30s" (seconds) / "1001" (samples), read
/// by the CLI's rules (analysis/davar_lengths.hpp) from its text.
analysis::TypedLength length_of(const py::handle& value, const std::string& key, analysis::LengthKind kind) {
  if (py::isinstance<py::int_>(value) && !py::isinstance<py::bool_>(value))
    return analysis::parse_length(std::string(py::str(value)), key, kind);
  if (!py::isinstance<py::str>(value))
    throw InputError("expected a sample count (1001) or seconds as text (\"30s\")",
                     {.key = key, .value = std::string(py::repr(value))});
  return analysis::parse_length(value.cast<std::string>(), key, kind);
}

long window_samples(const py::handle& value, double tau0, const std::string& key) {
  return analysis::window_samples(length_of(value, key, analysis::LengthKind::window), tau0, {.key = key});
}

bool is_auto(const py::handle& step) { return py::isinstance<py::str>(step) && step.cast<std::string>() == "auto"; }

/// step: "auto" (fixed windows: analysis::auto_fixed_step) or a length.
long step_samples(const py::handle& step, double tau0, long intervals) {
  if (is_auto(step)) return analysis::auto_fixed_step(intervals);
  return analysis::step_samples(length_of(step, "step", analysis::LengthKind::step), tau0, {.key = "step"});
}

py::dict surface_dict(const analysis::DavarSurface& s, const std::string& unit, long step) {
  const std::size_t n = s.size();
  std::vector<double> t(n), tau(n), deviation(n), low(n), high(n), edf(n);
  std::vector<std::int64_t> window(n), m(n), terms(n), alpha(n);
  for (std::size_t k = 0; k < s.windows.size(); ++k)
    for (std::size_t j = 0, i = s.first_point[k]; i < s.first_point[k + 1]; ++i, ++j) {
      const analysis::AllanPoint p = s.point(k, j);
      window[i] = static_cast<std::int64_t>(k);
      t[i] = static_cast<double>(s.windows[k].centre) * s.tau0_s;
      tau[i] = p.tau_s;
      m[i] = p.m;
      terms[i] = p.n_terms;
      deviation[i] = p.deviation;
      low[i] = p.ci_low;
      high[i] = p.ci_high;
      edf[i] = p.edf;
      alpha[i] = p.alpha;
    }
  std::vector<double> centre_t(s.windows.size());
  std::vector<std::int64_t> start(s.windows.size()), length(s.windows.size());
  for (std::size_t k = 0; k < s.windows.size(); ++k) {
    centre_t[k] = static_cast<double>(s.windows[k].centre) * s.tau0_s;
    start[k] = s.windows[k].start;
    length[k] = s.windows[k].length;
  }
  py::dict d;
  d["estimator"] = std::string(analysis::name(s.estimator));
  d["unit"] = unit;
  d["tau0_s"] = s.tau0_s;
  d["step_samples"] = step;
  d["window_t_s"] = to_array(centre_t);
  d["window_start"] = to_int_array(start);
  d["window_samples"] = to_int_array(length);
  d["window"] = to_int_array(window);
  d["t_s"] = to_array(t);
  d["tau_s"] = to_array(tau);
  d["m"] = to_int_array(m);
  d["n"] = to_int_array(terms);
  d["deviation"] = to_array(deviation);
  d["ci_low"] = to_array(low);
  d["ci_high"] = to_array(high);
  d["edf"] = to_array(edf);
  d["alpha"] = to_int_array(alpha);
  return d;
}

/// The adaptive law's options as given (an empty one takes the analysis layer's default).
struct AdaptiveArgs {
  py::object pid = py::none();
  std::optional<double> set_point;
  py::object window_bounds = py::none();
  py::object initial_window = py::none();
};

/// pid: (KP, KI, KD) numbers, or the CLI's text "KP,KI,KD" (analysis::parse_pid_gains);
/// three finite numbers, a string item of the tuple read as one gain of the text.
analysis::PidGains gains_of(const py::handle& pid) {
  const ErrorContext where{.key = "pid"};
  if (py::isinstance<py::str>(pid)) return analysis::parse_pid_gains(pid.cast<std::string>(), where);
  std::vector<double> g;
  const auto number = [&](const py::handle& item) {
    if (py::isinstance<py::str>(item)) return analysis::parse_pid_gain(text::trim(item.cast<std::string>()), where);
    if (!py::isinstance<py::float_>(item) && !(py::isinstance<py::int_>(item) && !py::isinstance<py::bool_>(item)))
      throw InputError("a gain is not a number", {.key = "pid", .value = std::string(py::repr(item))});
    return item.cast<double>();
  };
  if (py::isinstance<py::sequence>(pid))
    for (const py::handle item : pid) g.push_back(number(item));
  if (g.size() != 3)
    throw InputError("give three gains, (KP, KI, KD)", {.key = "pid", .value = std::string(py::repr(pid))});
  for (const double x : g) analysis::check_pid_gain(x, where);
  return {.kp = g[0], .ki = g[1], .kd = g[2]};
}

/// window_bounds: (MIN, MAX) of lengths, or the CLI's text "MIN,MAX" (analysis::parse_window_bounds).
std::pair<long, long> bounds_of(const py::handle& bounds, double tau0) {
  const ErrorContext where{.key = "window_bounds"};
  std::pair<analysis::TypedLength, analysis::TypedLength> typed;
  if (py::isinstance<py::str>(bounds)) {
    typed = analysis::parse_window_bounds(bounds.cast<std::string>(), where.key);
  } else {
    std::vector<py::handle> items;
    if (py::isinstance<py::sequence>(bounds))
      for (const py::handle item : bounds) items.push_back(item);
    const std::string shown = py::repr(bounds);
    if (items.size() != 2) throw InputError("give two lengths, (MIN, MAX)", {.key = where.key, .value = shown});
    typed = {length_of(items[0], where.key, analysis::LengthKind::window),
             length_of(items[1], where.key, analysis::LengthKind::window)};
    analysis::check_window_bounds(typed.first, typed.second, {.key = where.key, .value = shown});
  }
  return {analysis::window_samples(typed.first, tau0, where), analysis::window_samples(typed.second, tau0, where)};
}

/// The library names the law's options by field; name them as the Python arguments.
[[noreturn]] void rethrow_as_argument(const InputError& error) {
  static const std::pair<const char*, const char*> kArguments[] = {{"gains", "pid"},
                                                                   {"initial_length", "initial_window"}};
  ErrorContext c = error.context();
  for (const auto& [field, argument] : kArguments)
    if (c.key == field) c.key = argument;
  throw InputError(error.rule(), c);
}

/// The rate samples the index is computed on, as the CLI's: a rate record's samples, an
/// angle record's first differences over tau0 (analysis::angle_rate_samples).
std::vector<double> rate_samples(const ArrayRecord& r) {
  const std::span<const double> v = r.samples.values;
  if (r.kind == SampleKind::rate) return {v.begin(), v.end()};
  return analysis::angle_rate_samples(v, r.tau0_s);
}

struct ChosenWindows {
  std::vector<analysis::DavarWindow> windows;
  std::vector<double> index;
  std::string rule;
  long step = 1;
};

ChosenWindows choose_fixed(const ArrayRecord& record, const py::handle& window, const py::handle& step,
                            analysis::WindowPlacement where, analysis::FluctuationIndex index, long intervals) {
  ChosenWindows c;
  const long length = analysis::fixed_window_samples(length_of(window, "window", analysis::LengthKind::window),
                                                     record.tau0_s, intervals, {.key = "window"});
  c.step = step_samples(step, record.tau0_s, intervals);
  c.windows = analysis::fixed_windows(intervals, length, c.step, where);
  {
    py::gil_scoped_release free_interpreter;
    c.index = analysis::fixed_window_index(rate_samples(record), record.tau0_s, c.windows, index, length, c.step, where);
  }
  c.rule = "fixed, " + std::to_string(length) + " samples (" +
           text::number(static_cast<double>(length) * record.tau0_s, 6) + " s)";
  return c;
}

ChosenWindows choose_adaptive(const ArrayRecord& record, const py::handle& step, analysis::WindowPlacement where,
                               analysis::FluctuationIndex index, const AdaptiveArgs& a) {
  analysis::AdaptiveWindowOptions o;
  o.index = index;
  if (!a.pid.is_none()) o.gains = gains_of(a.pid);
  if (a.set_point && !std::isfinite(*a.set_point))
    throw InputError("a set-point is a finite number", {.key = "set_point", .value = text::number(*a.set_point)});
  o.set_point = a.set_point;
  o.placement = where;
  if (!a.initial_window.is_none())
    o.initial_length = window_samples(a.initial_window, record.tau0_s, "initial_window");
  if (!a.window_bounds.is_none()) std::tie(o.min_length, o.max_length) = bounds_of(a.window_bounds, record.tau0_s);
  if (!is_auto(step)) o.step = step_samples(step, record.tau0_s, 0);
  analysis::AdaptiveTrace trace;
  {
    py::gil_scoped_release free_interpreter;
    trace = analysis::adaptive_windows(rate_samples(record), record.tau0_s, o);
  }
  const analysis::AdaptiveWindowOptions& r = trace.options;  // every default filled
  ChosenWindows c;
  c.windows = std::move(trace.windows);
  c.index = std::move(trace.index);
  c.step = r.step.value_or(1);
  c.rule = analysis::describe_law(r);
  return c;
}

/// tracks: "none", "auto" or a list of Q, N, B, K, R; nullopt: no tracks. The CLI's rule:
/// the five-term model is the Allan variance's, so ohdev has none unless asked (refused).
std::optional<analysis::TrackOptions> track_options(const std::string& tracks, analysis::Estimator estimator,
                                                     double confidence, int threads) {
  const bool asked = tracks != "default";
  if (tracks == "none" || (!asked && estimator == analysis::Estimator::ohdev)) return std::nullopt;
  if (estimator == analysis::Estimator::ohdev)
    throw InputError("tracks fit the five-term model of the Allan variance, which ohdev does not estimate; use "
                     "estimator='oadev' or tracks='none'",
                     {.key = "tracks", .value = tracks});
  analysis::TrackOptions o;
  const std::string list = asked ? tracks : "N,B,K";
  if (list != "auto") {
    std::vector<NoiseTerm> terms;
    for (const std::string& item : text::comma_list(list, {.key = "tracks"}, "Q, N, B, K, R")) {
      NoiseTerm t{};
      try {
        t = parse_noise_term(item);
      } catch (const InputError& e) {
        throw InputError(e.rule(), {.key = "tracks", .value = item});
      }
      if (std::find(terms.begin(), terms.end(), t) != terms.end())
        throw InputError("a term is listed twice", {.key = "tracks", .value = item});
      terms.push_back(t);
    }
    o.terms = terms;
  } else {
    o.terms = std::nullopt;
  }
  o.fit.confidence = confidence;
  o.threads = threads;
  o.validate();
  return o;
}

/// One coefficient's track in its conventional unit; `present` false where the window has
/// no estimate of it (outside the window's model, or the fit failed): value 0 there.
py::dict track_dict(const analysis::CoefficientTracks& tracks, NoiseTerm t) {
  const std::size_t n = tracks.points.size();
  std::vector<double> value(n, 0.0), low(n, 0.0), high(n, 0.0);
  std::vector<std::int64_t> present(n, 0), resolved(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const analysis::TrackPoint& p = tracks.points[k];
    const analysis::TermEstimate& e = p.terms[static_cast<std::size_t>(t)];
    if (!p.ok || !e.fitted) continue;
    present[k] = 1;
    resolved[k] = e.resolved ? 1 : 0;
    value[k] = to_conventional(t, e.value);
    low[k] = to_conventional(t, e.ci_low);
    high[k] = to_conventional(t, e.ci_high);
  }
  py::dict d;
  d["unit"] = std::string(conventional_unit_symbol(t));
  d["value"] = to_array(value);
  d["ci_low"] = to_array(low);
  d["ci_high"] = to_array(high);
  d["present"] = to_int_array(present);
  d["resolved"] = to_int_array(resolved);
  return d;
}

py::dict tracks_dict(const analysis::CoefficientTracks& tracks, const analysis::DavarSurface& surface) {
  const std::size_t n = tracks.points.size();
  std::vector<double> window_s(n), chi2(n, 0.0);
  std::vector<std::int64_t> ok(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    window_s[k] = static_cast<double>(surface.windows[k].length) * surface.tau0_s;
    ok[k] = tracks.points[k].ok ? 1 : 0;
    if (tracks.points[k].ok) chi2[k] = tracks.points[k].chi2_per_dof;
  }
  py::dict terms;
  for (const NoiseTerm t : tracks.terms) terms[py::str(std::string(symbol(t)))] = track_dict(tracks, t);
  py::dict d;
  d["confidence"] = tracks.confidence;
  d["window_s"] = to_array(window_s);
  d["fit_ok"] = to_int_array(ok);
  d["chi2_per_dof"] = to_array(chi2);
  d["terms"] = terms;
  return d;
}

py::dict davar(const py::handle& data, double rate_hz, const py::handle& window, const py::handle& step,
               const std::string& placement, const std::string& input_kind, const std::string& estimator,
               const py::handle& taus, double confidence, const py::handle& noise, const std::string& edf,
               const std::string& units, const std::string& output_units, int threads, const std::string& index_name,
               const AdaptiveArgs& adaptive, const std::string& tracks, double track_confidence) {
  const ArrayRecord record = array_record(data, rate_hz, input_kind, units);
  analysis::DavarOptions o;
  o.estimator = analysis::parse_estimator(estimator);
  const analysis::AllanOptions allan = allan_options(taus, confidence, noise, edf, threads);
  o.taus = allan.taus;
  o.confidence = allan.confidence;
  o.noise = allan.noise;
  o.edf_model = allan.edf_model;
  o.threads = allan.threads;
  o.validate();
  const units::Unit& native = record.rate_unit();
  const units::Unit* shown = &native;
  if (!output_units.empty()) {
    try {
      shown = &units::find_unit(output_units, native.dimension);
    } catch (const InputError& e) {
      throw InputError(e.rule(), {.key = "output_units", .value = output_units});
    }
  }
  const analysis::WindowPlacement where = analysis::parse_window_placement(placement);
  const analysis::FluctuationIndex index = [&] {
    try {
      return analysis::parse_fluctuation_index(index_name);
    } catch (const InputError& e) {
      throw InputError(e.rule(), {.key = "index", .value = index_name});
    }
  }();
  const bool is_adaptive = py::isinstance<py::str>(window) && window.cast<std::string>() == "adaptive";
  if (!is_adaptive && (!adaptive.pid.is_none() || adaptive.set_point || !adaptive.window_bounds.is_none() ||
                       !adaptive.initial_window.is_none()))
    throw InputError("pid, set_point, window_bounds and initial_window set the PID law; they need window='adaptive'",
                     {.key = "window", .value = std::string(py::repr(window))});
  const std::optional<analysis::TrackOptions> track = track_options(tracks, o.estimator, track_confidence, threads);
  // Sample intervals of the record: rate samples, or angle readings - 1 (the phase's).
  const long intervals = static_cast<long>(record.samples.values.size()) - (record.kind == SampleKind::angle ? 1 : 0);
  ChosenWindows chosen;
  try {
    chosen = is_adaptive ? choose_adaptive(record, step, where, index, adaptive)
                         : choose_fixed(record, window, step, where, index, intervals);
  } catch (const InputError& e) {
    rethrow_as_argument(e);
  }
  analysis::DavarSurface surface;
  std::optional<analysis::CoefficientTracks> fitted;
  {
    py::gil_scoped_release free_interpreter;
    const std::vector<double> phase = record_phase(record);
    surface = analysis::davar(phase, record.tau0_s, native, chosen.windows, o);
    if (track) fitted = analysis::coefficient_tracks(surface, *track);
  }
  surface = analysis::in_unit(std::move(surface), *shown);  // as the CLI converts it
  py::dict d = surface_dict(surface, std::string(shown->symbol), chosen.step);
  d["index_name"] = std::string(analysis::name(index));
  d["index"] = to_array(chosen.index);
  d["window_rule"] = chosen.rule;
  d["tracks"] = fitted ? py::object(tracks_dict(*fitted, surface)) : py::object(py::none());
  return d;
}

py::dict davar_entry(const py::handle& data, double rate_hz, const py::handle& window, const py::handle& step,
                     const std::string& placement, const std::string& input_kind, const std::string& estimator,
                     const py::handle& taus, double confidence, const py::handle& noise, const std::string& edf,
                     const std::string& units, const std::string& output_units, int threads,
                     const std::string& index_name, const py::object& pid,
                     std::optional<double> set_point, const py::object& window_bounds,
                     const py::object& initial_window, const std::string& tracks, double track_confidence) {
  const AdaptiveArgs adaptive{pid, set_point, window_bounds, initial_window};
  return davar(data, rate_hz, window, step, placement, input_kind, estimator, taus, confidence, noise, edf, units,
               output_units, threads, index_name, adaptive, tracks, track_confidence);
}

}  // namespace

void bind_davar(py::module_& m) {
  m.def("_davar", &davar_entry, py::arg("data"), py::arg("rate"), py::arg("window"), py::arg("step"),
        py::arg("placement"), py::arg("input_kind"), py::arg("estimator"), py::arg("taus"), py::arg("confidence"),
        py::arg("noise_id"), py::arg("edf_model"), py::arg("units"), py::arg("output_units"), py::arg("threads"),
        py::arg("index"), py::arg("pid"), py::arg("set_point"), py::arg("window_bounds"), py::arg("initial_window"),
        py::arg("tracks"), py::arg("track_confidence"),
        "Internal: a DAVAR surface (fixed or adaptive windows), its index and tracks as a dict of arrays; see "
        "gyronoise.davar.");
}

}  // namespace gyronoise::python
