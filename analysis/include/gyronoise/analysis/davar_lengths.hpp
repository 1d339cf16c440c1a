#pragma once
// Window and step lengths as a user types them: `gyronoise davar --window 1001|30s`,
// --step, --window-bounds MIN,MAX, --initial-window, and the same arguments of the Python
// davar(). A length is a sample count ("1001") or seconds ("30s", "30 s"); on a record of
// sample interval tau0 a window in seconds becomes the nearest odd count, a step the
// nearest whole count (docs/davar.md, "Lengths in samples or seconds"). One home for these
// rules, so that the CLI and the Python module cannot drift apart.
//
// Two stages, because the CLI tells them apart: what the text breaks by itself (not a
// number, an even or too short sample count, a step of 0) is checked by parse_length with
// no record (a usage error there); what needs the record's tau0 (seconds that round below
// the minimum) by window_samples / step_samples.
#include <string>
#include <string_view>
#include <utility>

#include "gyronoise/core/error.hpp"

namespace gyronoise::analysis {

/// A length as typed.
struct TypedLength {
  std::string text;      ///< as typed (errors quote it)
  double value = 0.0;    ///< samples (a whole number) or seconds
  bool seconds = false;  ///< typed with a trailing "s"
};

/// What a length measures: a window (an odd sample count >= kMinWindowLength, davar.hpp)
/// or a step between analysis times (>= 1 sample).
enum class LengthKind { window, step };

/// "1001" (samples) or "30s" / "30 s" (seconds): a finite number; seconds > 0; a sample
/// count whole and at most 1e15, a window's odd and >= kMinWindowLength, a step's >= 1.
/// Throws InputError {.key = key, .value = text} naming the rule broken.
TypedLength parse_length(std::string_view text, std::string_view key, LengthKind kind);

/// MIN and MAX of an adaptive window, each a parsed window length: when both are sample
/// counts, MIN <= MAX (with seconds that needs tau0: AdaptiveWindowOptions::validate).
/// Throws InputError with `where` ("MIN is longer than MAX").
void check_window_bounds(const TypedLength& min, const TypedLength& max, const ErrorContext& where);

/// "MIN,MAX" (text::comma_list), two window lengths, check_window_bounds. Throws
/// InputError {.key = key, .value = text}.
std::pair<TypedLength, TypedLength> parse_window_bounds(std::string_view text, std::string_view key);

/// A window length in samples at tau0 (s): a sample count as parsed; seconds T the nearest
/// odd count 2 floor(T / (2 tau0)) + 1 (a tie, T / tau0 even, goes up), refused when it is
/// below kMinWindowLength or T / tau0 > 1e15. Throws InputError with `where` (the
/// record's source and the option's key, say) and the typed text as its value.
long window_samples(const TypedLength& length, double tau0, const ErrorContext& where);

/// A step in samples at tau0 (s): a sample count as parsed; seconds T round(T / tau0),
/// refused below 1 sample or above 1e15. Throws InputError as window_samples does.
long step_samples(const TypedLength& length, double tau0, const ErrorContext& where);

/// window_samples of a fixed window on a record of `n_intervals` sample intervals,
/// refused when longer than the record.
long fixed_window_samples(const TypedLength& length, double tau0, long n_intervals, const ErrorContext& where);

/// Fixed windows' step when none is asked for ("auto"): about kAutoAnalysisTimes analysis
/// times over the record, max(1, floor(n_intervals / 1000)): what a picture resolves (one
/// per pixel column or so) and what keeps the tracks' fits few.
inline constexpr long kAutoAnalysisTimes = 1000;
long auto_fixed_step(long n_intervals);

}  // namespace gyronoise::analysis
