// The training records of the PID tuning: simulated once, with the truth's expected AVAR
// at tau0 at every sample (docs/pid-tuning.md s.1-2).
#include <algorithm>
#include <exception>
#include <cmath>
#include <string>
#include <thread>
#include <utility>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/simulator/expected.hpp"
#include "gyronoise/simulator/simulate.hpp"
#include "gyronoise/validation/pid_tuning.hpp"
#include "gyronoise/validation/seeds.hpp"

namespace gyronoise::validation {
namespace {

constexpr const char* kSource = "pid tuning";

/// What a segment holds that the AVAR at tau0 depends on, as numbers to interpolate.
struct SegmentLevels {
  NoiseCoefficients coefficients{};
  double gauss_markov_sigma = 0.0;
  double burst_amplitude = 0.0;
};

SegmentLevels levels_of(const simulator::TruthSegment& s) {
  return {s.coefficients, s.gauss_markov.sigma, s.in_burst ? s.vibration_amplitude : 0.0};
}

SegmentLevels mix(const SegmentLevels& a, const SegmentLevels& b, double w) {
  auto lerp = [w](double x, double y) { return x + w * (y - x); };
  SegmentLevels out;
  for (NoiseTerm t : kAllTerms) out.coefficients[t] = lerp(a.coefficients[t], b.coefficients[t]);
  out.gauss_markov_sigma = lerp(a.gauss_markov_sigma, b.gauss_markov_sigma);
  out.burst_amplitude = lerp(a.burst_amplitude, b.burst_amplitude);
  return out;
}

/// Expected AVAR at m tau0 of a segment's levels. The flicker in its stationary form: the
/// exact-from-rest correction (expected.hpp, at most 0.8 % at m <= n/8) is far below the
/// objective's statistical errors.
double avar_at(const simulator::AxisTruth& axis, const simulator::TruthSegment& seg, const SegmentLevels& levels,
               double tau0, long m) {
  simulator::ExpectedTerms terms;
  terms.coefficients = levels.coefficients;
  terms.gauss_markov = {levels.gauss_markov_sigma, seg.gauss_markov.correlation_time};
  terms.quantizer_step = axis.quantizer_step;
  terms.sinusoids = axis.vibration;
  if (seg.in_burst && levels.burst_amplitude > 0.0)
    terms.sinusoids.push_back({seg.vibration_frequency_hz, levels.burst_amplitude, 0.0});
  return simulator::expected_avar(terms, m, tau0);
}

/// Levels at time t in a ramping segment: piecewise linear through the previous
/// segment's levels at its start, its own (midpoint) levels, the next one's at its end;
/// the simulator's schedule ramps coefficients and burst amplitude linearly.
SegmentLevels ramp_levels(const simulator::AxisTruth& axis, std::size_t i, double t) {
  const simulator::TruthSegment& seg = axis.segments[i];
  const SegmentLevels mid = levels_of(seg);
  const double t_mid = 0.5 * (seg.start_s + seg.end_s);
  if (t < t_mid) {
    if (i == 0) return mid;
    const SegmentLevels before = levels_of(axis.segments[i - 1]);
    return mix(before, mid, (t - seg.start_s) / (t_mid - seg.start_s));
  }
  if (i + 1 == axis.segments.size()) return mid;
  const SegmentLevels after = levels_of(axis.segments[i + 1]);
  return mix(mid, after, (t - t_mid) / (seg.end_s - t_mid));
}

/// Neumaier-compensated running sum: each partial sum exact to about one rounding.
class CompensatedSum {
 public:
  void add(double term) {
    const double next = sum_ + term;
    compensation_ += std::abs(sum_) >= std::abs(term) ? (sum_ - next) + term : (term - next) + sum_;
    sum_ = next;
  }
  double value() const { return sum_ + compensation_; }

 private:
  double sum_ = 0.0, compensation_ = 0.0;
};

/// P[i] = sum_{j < i} (y[j] - mean), size n + 1. Removing the mean keeps |P| at the
/// noise's random-walk size, so that the differences of P below lose no digits to a bias.
std::vector<double> centred_prefix_sums(const std::vector<double>& y) {
  CompensatedSum mean_sum;
  for (double v : y) mean_sum.add(v);
  const double mean = mean_sum.value() / static_cast<double>(y.size());
  std::vector<double> p(y.size() + 1);
  CompensatedSum s;
  for (std::size_t j = 0; j < y.size(); ++j) {
    s.add(y[j] - mean);
    p[j + 1] = s.value();
  }
  return p;
}

/// Q[i] = sum_{j < i} (P[j + 2m] - 2 P[j + m] + P[j])^2 / (2 m^2), i up to n - 2m + 1:
/// the overlapping AVAR at m tau0 of phase points [s, s + L] is
/// (Q[s + L - 2m + 1] - Q[s]) / (L - 2m + 1) (NIST SP 1065 eq. 5.4, in rate samples).
std::vector<double> second_difference_prefix(const std::vector<double>& p, long m) {
  const auto mu = static_cast<std::size_t>(m);
  const std::size_t terms = p.size() - 2 * mu;  // j = 0 .. n - 2m
  std::vector<double> q(terms + 1);
  const double scale = 1.0 / (2.0 * static_cast<double>(m) * static_cast<double>(m));
  CompensatedSum s;
  for (std::size_t j = 0; j < terms; ++j) {
    const double d = p[j + 2 * mu] - 2.0 * p[j + mu] + p[j];
    s.add(d * d * scale);
    q[j + 1] = s.value();
  }
  return q;
}

}  // namespace

std::vector<double> truth_avar_at(const simulator::AxisTruth& axis, double sample_rate_hz, std::size_t samples,
                                  long m) {
  GYRONOISE_EXPECTS(sample_rate_hz > 0.0 && !axis.segments.empty() && m >= 1);
  const double tau0 = 1.0 / sample_rate_hz;
  std::vector<double> out(samples);
  std::size_t i = 0;
  double stationary_value = avar_at(axis, axis.segments[0], levels_of(axis.segments[0]), tau0, m);
  for (std::size_t n = 0; n < samples; ++n) {
    const double t = static_cast<double>(n) / sample_rate_hz;
    bool moved = false;
    while (i + 1 < axis.segments.size() && t >= axis.segments[i].end_s) {
      ++i;
      moved = true;
    }
    const simulator::TruthSegment& seg = axis.segments[i];
    if (moved && seg.stationary) stationary_value = avar_at(axis, seg, levels_of(seg), tau0, m);
    out[n] = seg.stationary ? stationary_value : avar_at(axis, seg, ramp_levels(axis, i, t), tau0, m);
  }
  return out;
}

std::vector<long> octave_factors(long max_factor) {
  GYRONOISE_EXPECTS(max_factor >= 1);
  std::vector<long> out;
  for (long m = 1; m <= max_factor; m *= 2) out.push_back(m);
  return out;
}

TuningRecord make_tuning_record(std::string scenario, std::uint64_t seed, double tau0, std::vector<double> samples,
                                std::vector<long> factors, std::vector<std::vector<double>> truth_avar) {
  const ErrorContext where{.source = kSource, .key = "record", .value = scenario};
  if (!(std::isfinite(tau0) && tau0 > 0.0)) throw InputError("tau0 must be finite and > 0, is " + text::number(tau0), where);
  if (factors.empty() || truth_avar.size() != factors.size())
    throw InputError("one truth per averaging factor is needed, and at least one factor", where);
  for (long m : factors)
    if (m < 1 || static_cast<double>(samples.size()) < 2.0 * static_cast<double>(m) + 1.0)
      throw InputError("averaging factor " + std::to_string(m) + " needs 1 <= m and 2m + 1 <= the " +
                           std::to_string(samples.size()) + " samples",
                       where);
  for (const std::vector<double>& truth : truth_avar) {
    if (truth.size() != samples.size())
      throw InputError("the truth has " + std::to_string(truth.size()) + " values for " +
                           std::to_string(samples.size()) + " samples",
                       where);
    for (double v : truth)
      if (!(std::isfinite(v) && v > 0.0)) throw InputError("every truth AVAR must be finite and > 0, one is " + text::number(v), where);
  }
  for (double v : samples)
    if (!std::isfinite(v)) throw InputError("every sample must be finite", where);
  TuningRecord r{std::move(scenario), seed, tau0, std::move(samples), std::move(factors), std::move(truth_avar), {}};
  const std::vector<double> sums = centred_prefix_sums(r.samples);
  for (long m : r.factors) r.avar_prefix.push_back(second_difference_prefix(sums, m));
  return r;
}

void TrainingSetOptions::validate() const {
  if (trials < 1 || trials > 1000)
    throw InputError("must be in [1, 1000]", {.source = kSource, .key = "trials", .value = std::to_string(trials)});
  if (threads < 1 || threads > 256)
    throw InputError("must be in [1, 256]", {.source = kSource, .key = "threads", .value = std::to_string(threads)});
  if (max_factor < 1 || max_factor > 4096)
    throw InputError("must be in [1, 4096]", {.source = kSource, .key = "max_factor", .value = std::to_string(max_factor)});
}

std::vector<TuningRecord> simulate_training_set(std::span<const simulator::Scenario> scenarios,
                                                const TrainingSetOptions& options) {
  options.validate();
  if (scenarios.empty()) throw InputError("at least one training scenario is needed", {.source = kSource, .key = "scenarios"});
  const std::size_t trials = static_cast<std::size_t>(options.trials);
  const std::size_t count = scenarios.size() * trials;
  std::vector<TuningRecord> records(count);
  auto run_one = [&](std::size_t k) {
    const simulator::Scenario& scenario = scenarios[k / trials];
    simulator::SimulateOptions so;
    so.seed = trial_seed(options.seed, k);
    simulator::SimulationResult sim = simulator::simulate(scenario, so);
    std::vector<double> samples = std::move(sim.axes[0].values);
    std::vector<long> factors = octave_factors(options.max_factor);
    std::vector<std::vector<double>> truth;
    for (long m : factors) truth.push_back(truth_avar_at(sim.truth.axes[0], scenario.sample_rate_hz, samples.size(), m));
    records[k] = make_tuning_record(scenario.name, *so.seed, sim.axes[0].sample_interval_s, std::move(samples),
                                    std::move(factors), std::move(truth));
  };
  // Each record depends on its index only; workers take indices k = w, w + threads, ...
  const auto workers = static_cast<std::size_t>(std::min<long>(options.threads, static_cast<long>(count)));
  std::vector<std::exception_ptr> errors(workers);
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < workers; ++w)
    pool.emplace_back([&, w] {
      try {
        for (std::size_t k = w; k < count; k += workers) run_one(k);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return records;
}

}  // namespace gyronoise::validation
