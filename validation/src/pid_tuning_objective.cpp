// The PID tuning's objective and its deterministic bounded search (docs/pid-tuning.md s.2-3).
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <thread>

#include <nlopt.hpp>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/validation/pid_tuning.hpp"

namespace gyronoise::validation {
namespace {

constexpr const char* kSource = "pid tuning";

/// The fixed seed NLopt's stochastic parts would draw from (DIRECT-L and BOBYQA draw
/// nothing; fixed anyway so that a future algorithm change stays reproducible).
constexpr unsigned long kNloptSeed = 20261222UL;

/// One record's windows in its own slot; slots are summed in record order afterwards.
std::vector<WindowScore> score_records(std::span<const TuningRecord> records, const WindowLaw& law, int threads) {
  std::vector<WindowScore> scores(records.size());
  const auto workers = static_cast<std::size_t>(std::clamp<long>(threads, 1, static_cast<long>(records.size())));
  std::vector<std::exception_ptr> errors(workers);
  auto work = [&](std::size_t w) {
    try {
      for (std::size_t k = w; k < records.size(); k += workers) {
        const std::vector<analysis::DavarWindow> windows = law(records[k].samples, records[k].tau0);
        scores[k] = score_windows(records[k], windows);
      }
    } catch (...) {
      errors[w] = std::current_exception();
    }
  };
  if (workers == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (std::size_t w = 0; w < workers; ++w) pool.emplace_back(work, w);
    for (std::thread& t : pool) t.join();
  }
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return scores;
}

void check_parameter(const SearchParameter& p) {
  const ErrorContext where{.source = kSource, .key = p.name, .value = text::number(p.start)};
  if (!(std::isfinite(p.lower) && std::isfinite(p.upper) && p.lower < p.upper))
    throw InputError("bounds must be finite with lower < upper, are [" + text::number(p.lower) + ", " +
                         text::number(p.upper) + "]",
                     where);
  if (p.log_scale && p.lower <= 0.0) throw InputError("a log-scale parameter needs bounds > 0", where);
  if (!(p.start >= p.lower && p.start <= p.upper))
    throw InputError("the start must lie in [" + text::number(p.lower) + ", " + text::number(p.upper) + "]", where);
}

double to_search(const SearchParameter& p, double v) { return p.log_scale ? std::log10(v) : v; }
double from_search(const SearchParameter& p, double u) {
  const double v = p.log_scale ? std::pow(10.0, u) : u;
  return std::clamp(v, p.lower, p.upper);  // pow may round past a bound
}

/// The NLopt objective over search coordinates, counting evaluations and keeping the best.
struct Tracked {
  const std::function<double(std::span<const double>)>* objective;
  std::span<const SearchParameter> parameters;
  long evaluations = 0;
  std::vector<double> best_values;
  double best = std::numeric_limits<double>::infinity();
  /// An exception of the objective: NLopt's wrapper would swallow it, so it is kept
  /// here, the run stopped, and it is rethrown after the stage.
  std::exception_ptr error;

  double operator()(const std::vector<double>& u) {
    std::vector<double> values(u.size());
    for (std::size_t i = 0; i < u.size(); ++i) values[i] = from_search(parameters[i], u[i]);
    double f = 0.0;
    try {
      f = (*objective)(values);
    } catch (...) {
      error = std::current_exception();
      throw nlopt::forced_stop();
    }
    ++evaluations;
    if (f < best) {
      best = f;
      best_values = values;
    }
    return f;
  }
};

double nlopt_trampoline(const std::vector<double>& u, std::vector<double>& /*gradient*/, void* data) {
  return (*static_cast<Tracked*>(data))(u);
}

void run_stage(nlopt::algorithm algorithm, Tracked& tracked, std::vector<double> start, long budget) {
  const std::size_t dims = tracked.parameters.size();
  nlopt::opt opt(algorithm, static_cast<unsigned>(dims));
  std::vector<double> lower(dims), upper(dims);
  for (std::size_t i = 0; i < dims; ++i) {
    lower[i] = to_search(tracked.parameters[i], tracked.parameters[i].lower);
    upper[i] = to_search(tracked.parameters[i], tracked.parameters[i].upper);
    start[i] = std::clamp(start[i], lower[i], upper[i]);
  }
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(nlopt_trampoline, &tracked);
  opt.set_maxeval(static_cast<int>(budget));
  opt.set_xtol_rel(1e-4);
  double value = 0.0;
  try {
    opt.optimize(start, value);
  } catch (const nlopt::roundoff_limited&) {  // the best point so far is kept by Tracked
  } catch (const nlopt::forced_stop&) {
  }
  if (tracked.error) std::rethrow_exception(tracked.error);
}

}  // namespace

double WindowScore::mean() const { return terms > 0 ? sum_squared_log_error / static_cast<double>(terms) : 0.0; }

WindowScore score_windows(const TuningRecord& record, std::span<const analysis::DavarWindow> windows) {
  const auto n = static_cast<long>(record.samples.size());
  const long largest = record.factors.back();
  WindowScore score;
  for (const analysis::DavarWindow& w : windows) {
    GYRONOISE_EXPECTS(w.start >= 0 && w.length >= 1 && w.start + w.length <= n && w.centre >= 0 && w.centre < n);
    const ErrorContext where{.source = kSource, .key = "window",
                             .value = std::to_string(w.length) + " samples at sample " + std::to_string(w.start)};
    if (w.length < 3 * largest)
      throw InputError("the objective's largest tau, " + std::to_string(largest) + " samples, needs windows of at least " +
                           std::to_string(3 * largest) + " samples (the DAVAR grid's floor(L / 3))",
                       where);
    const auto centre = static_cast<std::size_t>(w.centre);
    for (std::size_t f = 0; f < record.factors.size(); ++f) {
      // Phase points [start, start + length]: terms j = start .. start + length - 2m.
      const long m = record.factors[f];
      const auto first = static_cast<std::size_t>(w.start);
      const auto end = static_cast<std::size_t>(w.start + w.length - 2 * m + 1);
      const double avar = (record.avar_prefix[f][end] - record.avar_prefix[f][first]) / static_cast<double>(end - first);
      if (!(avar > 0.0))
        throw InputError("the window's Allan variance at " + std::to_string(m) + " tau0 is 0 (constant samples): no log error",
                         where);
      const double e = std::log(avar) - std::log(record.truth_avar[f][centre]);
      score.sum_squared_log_error += e * e;
      ++score.terms;
    }
    ++score.windows;
  }
  return score;
}

WindowLaw fixed_window_law(double window_s, double step_s) {
  if (!(std::isfinite(window_s) && window_s > 0.0 && std::isfinite(step_s) && step_s > 0.0))
    throw InputError("a fixed window and its step must be finite and > 0 s",
                     {.source = kSource, .key = "fixed", .value = text::number(window_s)});
  return [window_s, step_s](std::span<const double> y, double tau0) {
    const auto n = static_cast<long>(y.size());
    // The odd count nearest window_s / tau0, as the law's own defaults in seconds.
    const long length = std::max(3L, 2 * std::lround(std::floor((window_s / tau0 - 1.0) / 2.0 + 0.5)) + 1);
    if (length > n)
      throw InputError("a fixed window of " + std::to_string(length) + " samples is longer than the record (" +
                           std::to_string(n) + ")",
                       {.source = kSource, .key = "fixed", .value = text::number(window_s)});
    const long step = std::max(1L, std::lround(step_s / tau0));
    const long half = (length - 1) / 2;
    std::vector<analysis::DavarWindow> windows;
    for (long c = half; c + half < n; c += step) windows.push_back({c, c - half, length});
    return windows;
  };
}

double tuning_objective(std::span<const TuningRecord> records, const WindowLaw& law, int threads) {
  GYRONOISE_EXPECTS(!records.empty());
  const std::vector<WindowScore> scores = score_records(records, law, threads);
  double sum = 0.0;
  for (const WindowScore& s : scores) {
    if (s.windows == 0)
      throw InputError("the window law gave no analysis time on this record", {.source = kSource, .key = "record"});
    sum += s.mean();
  }
  return sum / static_cast<double>(scores.size());
}

SearchResult minimise_bounded(const std::function<double(std::span<const double>)>& objective,
                              std::span<const SearchParameter> parameters, long max_evaluations) {
  if (parameters.empty()) throw InputError("no parameter to search", {.source = kSource, .key = "parameters"});
  for (const SearchParameter& p : parameters) check_parameter(p);
  const auto dims = static_cast<long>(parameters.size());
  if (max_evaluations < 2 * (dims + 2))
    throw InputError("the budget must be at least " + std::to_string(2 * (dims + 2)) + " evaluations",
                     {.source = kSource, .key = "max_evaluations", .value = std::to_string(max_evaluations)});
  nlopt::srand(kNloptSeed);
  Tracked tracked{&objective, parameters};
  std::vector<double> start(parameters.size());
  for (std::size_t i = 0; i < parameters.size(); ++i) start[i] = to_search(parameters[i], parameters[i].start);
  // The defaults first: the result is never worse than where the search started.
  try {
    tracked(start);
  } catch (const nlopt::forced_stop&) {
    std::rethrow_exception(tracked.error);
  }
  const long global_budget = (max_evaluations - 1) / 2;
  run_stage(nlopt::GN_DIRECT_L, tracked, start, global_budget);
  std::vector<double> local_start(parameters.size());
  for (std::size_t i = 0; i < parameters.size(); ++i) local_start[i] = to_search(parameters[i], tracked.best_values[i]);
  const long local_budget = max_evaluations - tracked.evaluations;
  if (local_budget >= 2 * dims + 1) run_stage(nlopt::LN_BOBYQA, tracked, local_start, local_budget);
  return {tracked.best_values, tracked.best, tracked.evaluations};
}

}  // namespace gyronoise::validation
