// Lengths in samples or seconds (davar_lengths.hpp; docs/davar.md, "Lengths in samples or
// seconds").
#include "gyronoise/analysis/davar_lengths.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::analysis {
namespace {

/// The largest sample count a length may have: far beyond any record, and exact in a
/// double and a long.
constexpr double kMaxSamples = 1e15;

ErrorContext quoting(ErrorContext where, const std::string& text) {
  where.value = text;
  return where;
}

}  // namespace

TypedLength parse_length(std::string_view text, std::string_view key, LengthKind kind) {
  TypedLength l{.text = std::string(text)};
  const ErrorContext where{.key = std::string(key), .value = l.text};
  std::string_view body = text::trim(text);
  l.seconds = !body.empty() && body.back() == 's';
  if (l.seconds) body = text::trim(body.substr(0, body.size() - 1));
  const char* last = body.data() + body.size();
  const auto [ptr, ec] = std::from_chars(body.data(), last, l.value);
  const bool number = !body.empty() && ptr == last && ec == std::errc{} && std::isfinite(l.value);
  if (!number) throw InputError("not a length: a sample count (1001) or seconds (30s)", where);
  if (l.seconds) {
    if (!(l.value > 0)) throw InputError("a length in seconds must be > 0", where);
    return l;
  }
  if (l.value != std::floor(l.value) || l.value > kMaxSamples)
    throw InputError("a sample count is a whole number (or give seconds: 30s)", where);
  if (kind == LengthKind::step && l.value < 1) throw InputError("a step is at least 1 sample", where);
  if (kind == LengthKind::window && (l.value < kMinWindowLength || std::fmod(l.value, 2.0) == 0.0))
    throw InputError("a window is an odd number of samples, at least " + std::to_string(kMinWindowLength) +
                         " (centred on its analysis sample; the fewest the estimators take)",
                     where);
  return l;
}

void check_window_bounds(const TypedLength& min, const TypedLength& max, const ErrorContext& where) {
  if (!min.seconds && !max.seconds && min.value > max.value) throw InputError("MIN is longer than MAX", where);
}

std::pair<TypedLength, TypedLength> parse_window_bounds(std::string_view text, std::string_view key) {
  const ErrorContext where{.key = std::string(key), .value = std::string(text)};
  const auto items = text::comma_list(text, {.key = std::string(key)});
  if (items.size() != 2) throw InputError("give two lengths, MIN,MAX", where);
  auto bounds = std::make_pair(parse_length(items[0], key, LengthKind::window),
                               parse_length(items[1], key, LengthKind::window));
  check_window_bounds(bounds.first, bounds.second, where);
  return bounds;
}

long window_samples(const TypedLength& length, double tau0, const ErrorContext& where) {
  if (!length.seconds) return static_cast<long>(length.value);
  const double x = length.value / tau0;
  if (x > kMaxSamples) throw InputError("is far longer than any record", quoting(where, length.text));
  const long samples = 2 * static_cast<long>(std::floor(x / 2)) + 1;
  if (samples < kMinWindowLength)
    throw InputError("is " + std::to_string(samples) + " samples at tau0 = " + text::number(tau0, 6) +
                         " s (the nearest odd count); a window needs at least " + std::to_string(kMinWindowLength),
                     quoting(where, length.text));
  return samples;
}

long step_samples(const TypedLength& length, double tau0, const ErrorContext& where) {
  if (!length.seconds) return static_cast<long>(length.value);
  const double x = std::round(length.value / tau0);
  if (x < 1)
    throw InputError("is less than one sample interval (tau0 = " + text::number(tau0, 6) + " s)",
                     quoting(where, length.text));
  if (x > kMaxSamples) throw InputError("is far longer than any record", quoting(where, length.text));
  return static_cast<long>(x);
}

long fixed_window_samples(const TypedLength& length, double tau0, long n_intervals, const ErrorContext& where) {
  const long samples = window_samples(length, tau0, where);
  if (samples > n_intervals)
    throw InputError("is longer than the record: " + std::to_string(samples) + " samples, the record has " +
                         std::to_string(n_intervals) + " sample intervals",
                     quoting(where, length.text));
  return samples;
}

long auto_fixed_step(long n_intervals) { return std::max(1L, n_intervals / kAutoAnalysisTimes); }

}  // namespace gyronoise::analysis
