// DAVAR windows: fixed windows, the placement at the record's ends, the options' checks
// (docs/davar.md, "Windows and their placement").
#include <algorithm>
#include <string>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::analysis {
namespace {

void check_window_length(long n_intervals, long length) {
  if (length < kMinWindowLength)
    throw InputError("a DAVAR window must span at least " + text::number(static_cast<double>(kMinWindowLength)) +
                         " samples (6 phase points, the fewest oadev and ohdev analyse)",
                     {.key = "window", .value = text::number(static_cast<double>(length))});
  if (length % 2 == 0)
    throw InputError("a DAVAR window must span an odd number of samples, so that it is centred "
                     "on its analysis sample (the seed paper's Eq. 10)",
                     {.key = "window", .value = text::number(static_cast<double>(length))});
  if (length > n_intervals)
    throw InputError("the DAVAR window is longer than the record, which has " +
                         text::number(static_cast<double>(n_intervals)) + " samples",
                     {.key = "window", .value = text::number(static_cast<double>(length))});
}

}  // namespace

std::string_view name(WindowPlacement p) {
  switch (p) {
    case WindowPlacement::inside: return "inside";
    case WindowPlacement::shifted: return "shifted";
  }
  return "inside";
}

WindowPlacement parse_window_placement(std::string_view text) {
  const std::string t = text::lower(text::trim(text));
  if (t == "inside") return WindowPlacement::inside;
  if (t == "shifted") return WindowPlacement::shifted;
  throw InputError("the window placement must be inside or shifted",
                   {.key = "placement", .value = std::string(text)});
}

DavarWindow place_window(long n_intervals, long centre, long length, WindowPlacement placement) {
  GYRONOISE_EXPECTS(length >= 1 && length <= n_intervals);
  GYRONOISE_EXPECTS(centre >= 0 && centre < n_intervals);
  long start = centre - (length - 1) / 2;
  if (placement == WindowPlacement::shifted)
    start = std::clamp(start, 0L, n_intervals - length);
  GYRONOISE_EXPECTS(start >= 0 && start + length <= n_intervals);
  return {.centre = centre, .start = start, .length = length};
}

std::vector<DavarWindow> fixed_windows(long n_intervals, long length, long step,
                                       WindowPlacement placement) {
  check_window_length(n_intervals, length);
  if (step < 1)
    throw InputError("the DAVAR step must be at least one sample",
                     {.key = "step", .value = text::number(static_cast<double>(step))});
  const long half = (length - 1) / 2;
  // Inside: every centre whose window lies in the record, [half, n - 1 - half].
  // Shifted: every sample is an analysis time; the window is moved inwards at the ends.
  const long first = placement == WindowPlacement::inside ? half : 0;
  const long last = placement == WindowPlacement::inside ? n_intervals - 1 - half : n_intervals - 1;
  std::vector<DavarWindow> out;
  out.reserve(static_cast<std::size_t>((last - first) / step + 1));
  for (long c = first; c <= last; c += step)
    out.push_back(place_window(n_intervals, c, length, placement));
  return out;
}

void DavarOptions::validate() const {
  if (estimator != Estimator::oadev && estimator != Estimator::ohdev)
    throw InputError("DAVAR computes oadev or ohdev",
                     {.key = "estimator", .value = std::string(name(estimator))});
  if (noise.mode == NoiseIdPolicy::Mode::per_tau)
    throw InputError(
        "per-tau noise types do not apply to DAVAR (each window has its own grid): use "
        "automatic, stable32 or a fixed alpha",
        {.key = "noise", .value = "per_tau"});
  AllanOptions{.taus = taus, .confidence = confidence, .noise = noise, .edf_model = edf_model,
               .threads = threads}
      .validate();
  if (noise.mode == NoiseIdPolicy::Mode::fixed &&
      (noise.alpha < traits(estimator).min_alpha || noise.alpha > traits(estimator).max_alpha))
    throw InputError("alpha must be an integer in [" + text::number(traits(estimator).min_alpha) +
                         ", " + text::number(traits(estimator).max_alpha) + "] (the range " +
                         std::string(name(estimator)) + " can measure)",
                     {.key = "noise.alpha", .value = text::number(noise.alpha)});
}

}  // namespace gyronoise::analysis
