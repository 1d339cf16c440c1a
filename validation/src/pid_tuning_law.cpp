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
/// is as good as off) and two above (a swing of the whole bounds within a step or two).
/// The paper's index is in the record's rate unit (rad/s here, where the seed gyro's
/// noise is about 0.005 per sample), so its gains get two more decades above.
constexpr double kDecadesBelow = 2.0;
constexpr double kDecadesAbove = 2.0;
constexpr double kPaperExtraDecades = 2.0;
/// The set-point's range: its start +- this, in the index's units (docs/pid-tuning.md
/// s.3): for noise_ratio a 65 % rise of AVAR(tau0), for kurtosis 3 spreads of the
/// departure at 1001 samples, for paper (rad/s) far beyond the seed gyro's noise.
constexpr double kSetPointHalfSpan = 0.5;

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

SearchParameter gain_parameter(const char* name, double value, double kp, double decades_above) {
  const Reference r = reference(value, kp);
  SearchParameter p;
  p.name = name;
  p.lower = r.magnitude * std::pow(10.0, -kDecadesBelow);
  p.upper = r.magnitude * std::pow(10.0, decades_above);
  p.start = value != 0.0 ? std::abs(value) : p.lower;
  p.log_scale = true;
  return p;
}

/// The gains at a search point: magnitudes times the start's signs.
analysis::PidGains gains_at(analysis::FluctuationIndex index, std::span<const double> values) {
  const analysis::PidGains d = hand_chosen_start(index).gains;
  return {reference(d.kp, d.kp).sign * values[0], reference(d.ki, d.kp).sign * values[1],
          reference(d.kd, d.kp).sign * values[2]};
}

double set_point_at(const PidTuningOptions& o, std::span<const double> values) {
  return o.tune_set_point ? values[3] : hand_chosen_start(o.index).set_point;
}

/// The law's options with the given gains and set-point over the tuning's base options.
analysis::AdaptiveWindowOptions law_options(const PidTuningOptions& o, const analysis::PidGains& gains, double set_point) {
  analysis::AdaptiveWindowOptions a = o.base;
  a.index = o.index;
  a.gains = gains;
  a.set_point = set_point;
  return a;
}

/// The constant of an index in analysis/src/pid_defaults.hpp.
std::string constant_name(analysis::FluctuationIndex i) {
  switch (i) {
    case analysis::FluctuationIndex::paper: return "kPaper";
    case analysis::FluctuationIndex::kurtosis: return "kKurtosis";
    case analysis::FluctuationIndex::noise_ratio: break;
  }
  return "kNoiseRatio";
}

}  // namespace

void PidTuningOptions::validate() const {
  if (max_evaluations < 16 || max_evaluations > 100000)
    throw InputError("must be in [16, 100000]",
                     {.source = kSource, .key = "max_evaluations", .value = std::to_string(max_evaluations)});
  if (threads < 1 || threads > 256)
    throw InputError("must be in [1, 256]", {.source = kSource, .key = "threads", .value = std::to_string(threads)});
}

PidStart hand_chosen_start(analysis::FluctuationIndex index) {
  // docs/pid-davar.md, "Defaults": the hand-chosen values shipped before the first tuning.
  switch (index) {
    case analysis::FluctuationIndex::paper: return {{300.0, 20.0, 0.0}, 0.0};
    case analysis::FluctuationIndex::kurtosis: return {{100.0, 10.0, 0.0}, 0.25};
    case analysis::FluctuationIndex::noise_ratio: break;
  }
  return {{300.0, 20.0, 0.0}, 0.2};
}

std::vector<SearchParameter> pid_search_space(const PidTuningOptions& o) {
  const analysis::PidGains d = hand_chosen_start(o.index).gains;
  const double above = kDecadesAbove + (o.index == analysis::FluctuationIndex::paper ? kPaperExtraDecades : 0.0);
  std::vector<SearchParameter> space{gain_parameter("kp", d.kp, d.kp, above), gain_parameter("ki", d.ki, d.kp, above),
                                     gain_parameter("kd", d.kd, d.kp, above)};
  if (o.tune_set_point) {
    const double sp = hand_chosen_start(o.index).set_point;
    space.push_back({"set_point", sp - kSetPointHalfSpan, sp + kSetPointHalfSpan, sp, false});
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
  auto objective_of = [&](const analysis::PidGains& gains, double set_point) {
    return tuning_objective(records, pid_window_law(law_options(o, gains, set_point)), o.threads);
  };
  // The start itself (a gain starting at 0 is searched from its lower bound).
  const PidStart start = hand_chosen_start(o.index);
  result.start_gains = start.gains;
  result.start_set_point = start.set_point;
  result.objective_start = objective_of(result.start_gains, result.start_set_point);
  const SearchResult best = minimise_bounded(
      [&](std::span<const double> values) { return objective_of(gains_at(o.index, values), set_point_at(o, values)); },
      result.parameters, o.max_evaluations);
  result.evaluations = best.evaluations + 1;  // and the defaults' own evaluation
  if (best.objective < result.objective_start) {
    result.gains = gains_at(o.index, best.values);
    result.set_point = set_point_at(o, best.values);
    result.objective_tuned = best.objective;
  } else {  // nothing better found: the start stays
    result.gains = result.start_gains;
    result.set_point = result.start_set_point;
    result.objective_tuned = result.objective_start;
  }
  return result;
}

std::string pid_defaults_block(std::span<const PidTuningResult> results, int digits) {
  // A C++ double literal: text::number's %g, with ".0" where it printed an integer.
  auto literal = [digits](double v) {
    std::string t = text::number(v, digits);
    if (t.find_first_of(".en") == std::string::npos) t += ".0";
    return t;
  };
  std::ostringstream out;
  for (const PidTuningResult& r : results) {
    out << "// " << analysis::name(r.index) << ": training objective " << text::number(r.objective_start, 4)
        << " (hand-chosen start) -> " << text::number(r.objective_tuned, 4) << " (tuned), " << r.evaluations
        << " evaluations\n";
    out << "inline constexpr IndexDefaults " << constant_name(r.index) << "{.kp = " << literal(r.gains.kp)
        << ", .ki = " << literal(r.gains.ki) << ", .kd = " << literal(r.gains.kd)
        << ", .set_point = " << literal(r.set_point) << "};\n";
  }
  return out.str();
}

}  // namespace gyronoise::validation
