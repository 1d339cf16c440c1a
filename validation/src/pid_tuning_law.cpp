// Tuning the PID-DAVAR law's gains (and set-point) on the training records
// (docs/pid-tuning.md s.3-4).
#include <cmath>
#include <sstream>
#include <string>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/validation/pid_tuning.hpp"

namespace gyronoise::validation {
namespace {

constexpr const char* kSource = "pid tuning";
/// The gains' search range around their reference: two decades below (a term that small
/// is as good as off), one above (beyond it the window jumps between its bounds).
constexpr double kDecadesBelow = 2.0;
constexpr double kDecadesAbove = 1.0;
/// The set-point's range: its default +- this fraction of it (docs/pid-tuning.md s.3).
constexpr double kSetPointSpan = 0.5;

/// A gain's reference magnitude and sign: the default's, or kp's for a gain whose
/// default is 0 (the sign convention is the law's, davar_adaptive.hpp).
struct Reference {
  double magnitude = 1.0;
  double sign = 1.0;
};

Reference reference(double value, double kp) {
  const double v = value != 0.0 ? value : (kp != 0.0 ? kp : 1.0);
  return {std::abs(v), v < 0.0 ? -1.0 : 1.0};
}

SearchParameter gain_parameter(const char* name, double value, double kp) {
  const Reference r = reference(value, kp);
  SearchParameter p;
  p.name = name;
  p.lower = r.magnitude * std::pow(10.0, -kDecadesBelow);
  p.upper = r.magnitude * std::pow(10.0, kDecadesAbove);
  p.start = value != 0.0 ? std::abs(value) : p.lower;
  p.log_scale = true;
  return p;
}

/// The law's options at a search point: magnitudes times the defaults' signs.
analysis::AdaptiveWindowOptions options_at(const PidTuningOptions& o, std::span<const double> values) {
  const analysis::PidGains d = analysis::default_gains(o.index);
  analysis::AdaptiveWindowOptions a = o.base;
  a.index = o.index;
  a.gains.kp = reference(d.kp, d.kp).sign * values[0];
  a.gains.ki = reference(d.ki, d.kp).sign * values[1];
  a.gains.kd = reference(d.kd, d.kp).sign * values[2];
  a.set_point = o.tune_set_point ? values[3] : analysis::default_set_point(o.index);
  return a;
}

std::string constant_prefix(analysis::FluctuationIndex i) {
  switch (i) {
    case analysis::FluctuationIndex::paper: return "kPaper";
    case analysis::FluctuationIndex::kurtosis: return "kKurtosis";
    case analysis::FluctuationIndex::noise_ratio: return "kNoiseRatio";
  }
  return "kUnknown";
}

}  // namespace

void PidTuningOptions::validate() const {
  if (max_evaluations < 16 || max_evaluations > 100000)
    throw InputError("must be in [16, 100000]",
                     {.source = kSource, .key = "max_evaluations", .value = std::to_string(max_evaluations)});
  if (threads < 1 || threads > 256)
    throw InputError("must be in [1, 256]", {.source = kSource, .key = "threads", .value = std::to_string(threads)});
}

std::vector<SearchParameter> pid_search_space(const PidTuningOptions& o) {
  const analysis::PidGains d = analysis::default_gains(o.index);
  std::vector<SearchParameter> space{gain_parameter("kp", d.kp, d.kp), gain_parameter("ki", d.ki, d.kp),
                                     gain_parameter("kd", d.kd, d.kp)};
  if (o.tune_set_point) {
    const double sp = analysis::default_set_point(o.index);
    const double half = kSetPointSpan * (sp != 0.0 ? std::abs(sp) : 1.0);
    space.push_back({"set_point", sp - half, sp + half, sp, false});
  }
  return space;
}

WindowLaw pid_window_law(analysis::AdaptiveWindowOptions base) {
  return [base](std::span<const double> samples, double tau0) {
    return analysis::adaptive_windows(samples, tau0, base).windows;
  };
}

PidTuningResult tune_pid(std::span<const TuningRecord> records, const PidTuningOptions& o) {
  o.validate();
  if (records.empty()) throw InputError("no training record", {.source = kSource, .key = "scenarios"});
  PidTuningResult result;
  result.index = o.index;
  result.parameters = pid_search_space(o);
  auto objective = [&](std::span<const double> values) {
    return tuning_objective(records, pid_window_law(options_at(o, values)), o.threads);
  };
  std::vector<double> start;
  for (const SearchParameter& p : result.parameters) start.push_back(p.start);
  const analysis::AdaptiveWindowOptions start_options = options_at(o, start);
  result.start_gains = start_options.gains;
  result.start_set_point = start_options.set_point;
  result.objective_start = objective(start);
  const SearchResult best = minimise_bounded(objective, result.parameters, o.max_evaluations);
  const analysis::AdaptiveWindowOptions tuned = options_at(o, best.values);
  result.gains = tuned.gains;
  result.set_point = tuned.set_point;
  result.objective_tuned = best.objective;
  result.evaluations = best.evaluations + 1;  // the start's own evaluation above
  return result;
}

std::string pid_defaults_block(std::span<const PidTuningResult> results, int digits) {
  std::ostringstream out;
  for (const PidTuningResult& r : results) {
    const std::string k = constant_prefix(r.index);
    out << "// " << analysis::name(r.index) << ": training objective " << text::number(r.objective_start, 4)
        << " (start) -> " << text::number(r.objective_tuned, 4) << " (tuned), " << r.evaluations
        << " evaluations\n";
    out << "inline constexpr PidGains " << k << "Gains{" << text::number(r.gains.kp, digits) << ", "
        << text::number(r.gains.ki, digits) << ", " << text::number(r.gains.kd, digits) << "};\n";
    out << "inline constexpr double " << k << "SetPoint = " << text::number(r.set_point, digits) << ";\n";
  }
  return out.str();
}

}  // namespace gyronoise::validation
