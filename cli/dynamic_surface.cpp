#include "dynamic_surface.hpp"

#include <algorithm>

#include "gyronoise/analysis/davar_adaptive.hpp"
#include "gyronoise/analysis/phase.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/plots/gnuplot.hpp"
#include "gyronoise/simulator/simulate.hpp"
#include "gyronoise/validation/seeds.hpp"

namespace gyronoise::cli {
namespace {

using validation::DynamicMethod;

/// The method drawn: davar:adaptive when trial 0 ran it, else the first DAVAR method that ran.
std::optional<DynamicMethod> chosen_method(const validation::DynamicStudyResult& r) {
  if (r.first_traces.empty()) return std::nullopt;
  std::optional<DynamicMethod> first;
  for (const validation::FirstTrace& f : r.first_traces) {
    const DynamicMethod m = DynamicMethod::parse(f.method);
    if (m.kind == DynamicMethod::Kind::davar_adaptive) return m;
    if (!first) first = m;
  }
  return first;
}

/// Trial 0 as the study simulated it (validation/dynamic_study.hpp: seed trial_seed(seed, 0)).
simulator::SimulationResult trial_zero(const simulator::Scenario& scenario, const validation::DynamicStudyResult& r) {
  simulator::Scenario as_run = scenario;
  if (r.options.duration_s) as_run.duration_s = *r.options.duration_s;
  simulator::SimulateOptions so;
  so.seed = validation::trial_seed(r.options.seed, 0);
  so.threads = 1;  // the samples are the same bits for any thread count
  return simulator::simulate(as_run, so);
}

const TimeSeries& axis_of(const simulator::SimulationResult& s, const std::string& name) {
  for (const TimeSeries& a : s.axes)
    if (a.name == name) return a;
  throw InputError("the study's axis is not in the re-simulated record",
                   ErrorContext{.source = "report.html", .key = "axis", .value = name});
}

struct ChosenWindows {
  std::vector<analysis::DavarWindow> windows;
  std::vector<double> index;  // davar:adaptive: the law's; fixed windows: index_fixed_windows
  std::string index_name;
};

ChosenWindows study_windows(const validation::DynamicStudyResult& r, const DynamicMethod& m,
                            const std::vector<double>& rate, double tau0) {
  ChosenWindows c;
  if (m.kind == DynamicMethod::Kind::davar_fixed) {
    c.windows = analysis::fixed_windows(static_cast<long>(rate.size()), m.window, r.step_samples,
                                        analysis::WindowPlacement::inside);
    return c;
  }
  analysis::AdaptiveWindowOptions a = r.options.adaptive;
  a.step = r.step_samples;  // as the study runs the law
  analysis::AdaptiveTrace trace = analysis::adaptive_windows(rate, tau0, a);
  c.windows = std::move(trace.windows);
  c.index = std::move(trace.index);
  c.index_name = std::string(analysis::name(trace.options.index));
  return c;
}

/// The record simulated again is trial 0's only if its windows are the study's: the same
/// count and lengths as the trace the study kept (a defect otherwise, e.g. a changed seed rule).
void check_same_windows(const validation::DynamicStudyResult& r, const DynamicMethod& m, const ChosenWindows& c,
                        double tau0) {
  for (const validation::FirstTrace& f : r.first_traces) {
    if (f.method != m.name()) continue;
    GYRONOISE_EXPECTS(f.trace.window_s.size() == c.windows.size());
    for (std::size_t k = 0; k < c.windows.size(); ++k)
      GYRONOISE_EXPECTS(f.trace.window_s[k] == static_cast<double>(c.windows[k].length) * tau0);
  }
}

/// Every stride-th window (and its index), at most max_windows of them.
void thin(ChosenWindows& c, std::size_t max_windows) {
  const std::size_t stride = std::max<std::size_t>(1, (c.windows.size() + max_windows - 1) / max_windows);
  if (stride == 1) return;
  ChosenWindows kept;
  kept.index_name = c.index_name;
  for (std::size_t k = 0; k < c.windows.size(); k += stride) {
    kept.windows.push_back(c.windows[k]);
    if (!c.index.empty()) kept.index.push_back(c.index[k]);
  }
  c = std::move(kept);
}

/// Fixed windows carry no index of their own; the pictures' contract wants one per window:
/// the study's adaptive index of each (drawn) window, computed directly from its samples.
void index_fixed_windows(ChosenWindows& c, const validation::DynamicStudyResult& r, const std::vector<double>& rate,
                         double tau0) {
  if (!c.index.empty()) return;
  const analysis::AdaptiveWindowOptions o =
      analysis::resolved(r.options.adaptive, static_cast<long>(rate.size()), tau0);
  const std::span<const double> samples(rate);
  const double baseline =
      o.index == analysis::FluctuationIndex::noise_ratio ? analysis::noise_baseline(samples, *o.min_length) : 1.0;
  for (const analysis::DavarWindow& w : c.windows) {
    const auto first = static_cast<std::size_t>(w.start);
    const std::size_t count = std::min(static_cast<std::size_t>(w.length), samples.size() - first);
    c.index.push_back(analysis::fluctuation_index(o.index, samples.subspan(first, count), baseline));
  }
  c.index_name = std::string(analysis::name(o.index));
}

}  // namespace

std::optional<FirstSurface> first_trial_surface(const simulator::Scenario& scenario,
                                                const validation::DynamicStudyResult& result,
                                                std::size_t max_windows) {
  const std::optional<DynamicMethod> method = chosen_method(result);
  if (!method) return std::nullopt;
  simulator::SimulationResult simulated = trial_zero(scenario, result);
  const TimeSeries& series = axis_of(simulated, result.axis_name);
  const double tau0 = series.sample_interval_s;
  std::vector<double> rate = series.values;
  for (double& v : rate) v *= series.unit.to_si;
  ChosenWindows chosen = study_windows(result, *method, rate, tau0);
  check_same_windows(result, *method, chosen, tau0);
  thin(chosen, max_windows);
  index_fixed_windows(chosen, result, rate, tau0);
  // The windows come from the SI rate, as in the study (the paper index is not scale
  // invariant); the deviation is linear in the data, so the surface of the rate in the
  // picture unit is the SI surface in that unit.
  const units::Unit& unit = plots::default_deviation_unit();
  for (double& v : rate) v /= unit.to_si;
  const std::vector<double> phase = analysis::phase_from_rate(rate, tau0);
  FirstSurface out;
  out.method = method->name();
  out.adaptive = method->kind == DynamicMethod::Kind::davar_adaptive;
  // The octave grid stopping at L / 3, as the study's tracked surface (dynamic_study.cpp).
  out.surface = analysis::davar(phase, tau0, unit, chosen.windows, analysis::DavarOptions{});
  for (const analysis::DavarWindow& w : chosen.windows) out.times_s.push_back(static_cast<double>(w.centre) * tau0);
  out.index = std::move(chosen.index);
  out.index_name = std::move(chosen.index_name);
  out.truth = std::move(simulated.truth);
  return out;
}

}  // namespace gyronoise::cli
