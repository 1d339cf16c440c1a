// Tau grids: which averaging factors an analysis evaluates (see tau_grid.hpp).
#include "gyronoise/analysis/tau_grid.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::analysis {

namespace {

constexpr std::string_view kGridRule =
    "a tau grid is 'octave', 'decade', 'all', 'log:K' (K points per decade, an integer "
    "in 1..1000) or a comma-separated list of taus in s (each finite and > 0)";

/// Stable32's "all tau" thinning: after m comes m + 1 + floor(m / 71). Inferred from
/// the AF columns of Stable32 1.60's all-tau tables of PHASE.DAT (N = 1001, every
/// estimator): the step is 1 up to 71, then grows by one after 71, 143, 215, 287, 357
/// and 429 (...69, 70, 71, 73, 75, ..., 141, 143, 146, ...). A rule step =
/// 1 + floor(m / d) reproduces all seven columns exactly for d in (70.75, 71] only; 71
/// is the one integer there. The tables end where each estimator's stop ends them
/// (max_averaging_factor), never through this rule.
constexpr long kAllTauStepDivisor = 71;

[[noreturn]] void bad_grid(std::string_view text, const std::string& why) {
  throw InputError(why + "; " + std::string(kGridRule),
                   {.key = "taus", .value = std::string(text)});
}

/// Parses all of `item` as a number of type T, or returns false.
template <class T>
bool parse_number(const std::string& item, T& value) {
  const char* end = item.data() + item.size();
  const auto [ptr, ec] = std::from_chars(item.data(), end, value);
  return ec == std::errc() && ptr == end;
}

std::vector<double> parse_tau_list(std::string_view text) {
  std::vector<std::string> items;
  try {
    items = text::comma_list(text, {.key = "taus"});
  } catch (const InputError& e) {
    bad_grid(text, e.rule());
  }
  std::vector<double> taus;
  for (const std::string& item : items) {
    double tau = 0.0;
    if (!parse_number(item, tau)) bad_grid(text, "'" + item + "' is not a number");
    if (!std::isfinite(tau) || tau <= 0.0) bad_grid(text, "tau " + item + " s is not > 0");
    taus.push_back(tau);
  }
  return taus;
}

std::vector<long> octave_factors(long max_m) {
  std::vector<long> out;
  for (long m = 1; m <= max_m; m *= 2) {
    out.push_back(m);
    if (m > max_m / 2) break;  // no overflow for any max_m
  }
  return out;
}

std::vector<long> decade_factors(long max_m) {
  std::vector<long> out;
  for (long decade = 1; decade <= max_m; decade *= 10) {
    for (const long mantissa : {1L, 2L, 4L})
      if (decade <= max_m / mantissa) out.push_back(mantissa * decade);
    if (decade > max_m / 10) break;  // no overflow for any max_m
  }
  return out;
}

std::vector<long> all_factors(long max_m) {
  std::vector<long> out;
  for (long m = 1; m <= max_m;) {
    out.push_back(m);
    const long step = 1 + m / kAllTauStepDivisor;
    if (m > max_m - step) break;
    m += step;
  }
  return out;
}

std::vector<long> per_decade_factors(int per_decade, long max_m) {
  GYRONOISE_EXPECTS(per_decade >= 1);
  std::vector<long> out;
  for (long k = 0;; ++k) {
    const double m = std::round(std::pow(10.0, static_cast<double>(k) / per_decade));
    if (m > static_cast<double>(max_m)) break;
    const long mi = static_cast<long>(m);
    if (out.empty() || out.back() != mi) out.push_back(mi);
  }
  return out;
}

/// The averaging factor of a listed tau, or InputError if it is not a multiple of tau0.
long factor_of(double tau, double tau0) {
  const double ratio = tau / tau0;
  const double m = std::round(ratio);
  if (m < 1.0 || std::fabs(m - ratio) > 1e-9 * ratio)
    throw InputError("tau must be a positive integer multiple of the sample interval tau0 = " +
                         text::number(tau0) + " s (to 1e-9 relative)",
                     {.key = "taus", .value = text::number(tau)});
  if (m > static_cast<double>(std::numeric_limits<long>::max() / 16))
    throw InputError("tau is absurdly large for the sample interval",
                     {.key = "taus", .value = text::number(tau)});
  return static_cast<long>(m);
}

/// Listed taus as sorted, unique averaging factors; `too_few(tau, m)` throws for m > max_m.
template <class TooFew>
std::vector<long> list_factors(const std::vector<double>& taus, double tau0, long max_m,
                               const TooFew& too_few) {
  if (taus.empty()) throw InputError("the tau list is empty", {.key = "taus"});
  std::vector<long> out;
  for (const double tau : taus) {
    const long m = factor_of(tau, tau0);
    if (m > max_m) too_few(tau, m);
    out.push_back(m);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// Generated grids stop at max_generated; listed taus may go up to max_listed.
template <class TooFew>
std::vector<long> factors(const TauGrid& grid, double tau0, long max_generated, long max_listed,
                          const TooFew& too_few) {
  GYRONOISE_EXPECTS(tau0 > 0.0 && std::isfinite(tau0));
  switch (grid.kind) {
    case TauGrid::Kind::octave: return octave_factors(max_generated);
    case TauGrid::Kind::decade: return decade_factors(max_generated);
    case TauGrid::Kind::all: return all_factors(max_generated);
    case TauGrid::Kind::per_decade: return per_decade_factors(grid.points_per_decade, max_generated);
    case TauGrid::Kind::list: return list_factors(grid.taus_s, tau0, max_listed, too_few);
  }
  GYRONOISE_EXPECTS(false && "unknown TauGrid::Kind");
  return {};
}

}  // namespace

TauGrid TauGrid::parse(std::string_view text) {
  const std::string t = text::lower(text::trim(text));
  TauGrid grid;
  if (t == "octave") {
    grid.kind = Kind::octave;
  } else if (t == "decade") {
    grid.kind = Kind::decade;
  } else if (t == "all") {
    grid.kind = Kind::all;
  } else if (t.starts_with("log:")) {
    int k = 0;
    if (!parse_number(std::string(text::trim(std::string_view(t).substr(4))), k) || k < 1 || k > 1000)
      bad_grid(text, "the number of points per decade is not an integer in 1..1000");
    grid.kind = Kind::per_decade;
    grid.points_per_decade = k;
  } else if (t.empty()) {
    bad_grid(text, "the tau grid is empty");
  } else {
    grid.kind = Kind::list;
    grid.taus_s = parse_tau_list(text);
  }
  return grid;
}

std::vector<long> averaging_factors(const TauGrid& grid, double tau0, long max_m) {
  return factors(grid, tau0, max_m, max_m, [max_m](double tau, long m) {
    throw InputError("too few samples for tau = " + text::number(tau) + " s (needs m = " +
                         std::to_string(m) + ", at most m = " + std::to_string(max_m) +
                         " fits the record)",
                     {.key = "taus", .value = text::number(tau)});
  });
}

namespace {

/// Smallest record on which estimator e is defined at factor m (largest_defined_factor
/// is monotone in the record length).
long phase_points_for(Estimator e, long m, long n_phase_points) {
  long lo = std::max<long>(n_phase_points, 1), hi = lo;
  while (largest_defined_factor(e, hi) < m) hi = hi * 2 + 8;
  while (lo < hi) {
    const long mid = lo + (hi - lo) / 2;
    if (largest_defined_factor(e, mid) >= m) hi = mid; else lo = mid + 1;
  }
  return lo;
}

}  // namespace

std::vector<long> averaging_factors(const TauGrid& grid, double tau0, Estimator e,
                                    long n_phase_points) {
  const long max_listed = largest_defined_factor(e, n_phase_points);
  return factors(grid, tau0, max_averaging_factor(e, n_phase_points), max_listed,
                 [&](double tau, long m) {
    const long needed = phase_points_for(e, m, n_phase_points);
    const std::string largest =
        max_listed >= 1 ? "the largest tau " + std::string(name(e)) + " computes on this record is " +
                              text::number(static_cast<double>(max_listed) * tau0) + " s (m = " +
                              std::to_string(max_listed) + ")"
                        : "no tau fits this record";
    throw InputError("too few samples for tau = " + text::number(tau) + " s (m = " +
                         std::to_string(m) + "): " + std::string(name(e)) + " needs " +
                         std::to_string(needed) + " phase points = " + std::to_string(needed - 1) +
                         " rate samples there, the record has " + std::to_string(n_phase_points) +
                         " phase points; " + largest,
                     {.key = "taus", .value = text::number(tau)});
  });
}

}  // namespace gyronoise::analysis
