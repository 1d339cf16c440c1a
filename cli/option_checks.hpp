#pragma once
// The rules of command-line values, in one home for every sub-command.
//
// The exit-code rule (README.md, "Exit codes"): a value that breaks its option's
// documented rule, seen without opening any file, is a usage error (exit 2), as are
// two options that conflict; what only a file shows to be wrong is an input error
// (exit 1). The validators below run on the text as the user typed it, before CLI11
// converts it, so a message quotes what was typed (cut to a readable length) and says
// which rule it broke, with numbers printed readably ("must be in (0, 1e+09]").
// Each validator also rewrites an accepted number into a form CLI11's own conversion
// reads back exactly (CLI11 reads integers with base 0, so "010" would be octal).
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::cli {

/// A typed value as messages show it (core/text.hpp: escaped, cut, the length stated).
using text::shown;


/// Whether an end of a range belongs to it.
enum class End { closed, open };

/// A finite real number in the range low..high. Messages: "value 'abc': not a number",
/// "value 'nan': not a finite number", "value '0': must be in (0, 1e+09]" (one-sided when
/// an end is infinite: "must be > 0").
CLI::Validator real_in(double low, double high, End low_end = End::closed, End high_end = End::closed);

/// A decimal integer in [low, high], quoted as typed when it is out of range.
CLI::Validator integer_in(std::int64_t low, std::int64_t high);

/// A validator from a parser of the library's (or the CLI's) that throws InputError or
/// UsageError on a bad value: the parser's rule becomes the message, quoted with the
/// value, and the option's value stays as typed.
template <typename Parse>
CLI::Validator parsed_by(Parse parse, std::string type_name) {
  return CLI::Validator(
      [parse](std::string& text) -> std::string {
        try {
          parse(text);
          return {};
        } catch (const InputError& e) {
          return "value '" + shown(text) + "': " + e.rule();
        } catch (const UsageError& e) {
          return "value '" + shown(text) + "': " + e.what();
        }
      },
      type_name, type_name);
}

/// --noise-id of allan and fit: "auto" (the engine's default, NoiseIdPolicy::Mode::automatic),
/// "stable32" (each tau identified alone) or an integer alpha in -4..2 (fixed).
/// Throws InputError (key --noise-id) otherwise.
analysis::NoiseIdPolicy parse_noise_id(const std::string& text);

/// --terms of fit and validate, --tracks of davar: "auto" (nullopt) or a comma-separated
/// list of Q, N, B, K, R, none twice. Throws InputError naming `key` and the item.
std::optional<std::vector<NoiseTerm>> parse_terms(const std::string& text, const std::string& key = "terms");

/// --taus of allan: any grid analysis::TauGrid::parse accepts.
CLI::Validator tau_grid();

/// --taus of fit and validate: a grid the fit can take (analysis/fit.hpp): log:K with
/// K <= kMaxFitPointsPerDecade, a list of at most kMaxFitPoints taus.
CLI::Validator fit_tau_grid();

/// A name or an index that must not be empty (--column, --time-column, --axis): an
/// empty value would silently mean the default. A positional file name has none.
enum class Default { exists, none };
CLI::Validator non_empty(Default fallback = Default::exists);

/// --plot: a picture name the plots can draw (FILE.png or FILE.svg).
CLI::Validator picture_name();

/// --units of a record or curve, --units of simulate, --output-units: a unit name the
/// unit table knows (of the given kind: any unit, or rate-like, i.e. a rate unit or 1).
CLI::Validator unit_name();
CLI::Validator rate_unit_name();

/// --confidence of every sub-command: the usable range of the chi-square and normal
/// quantiles behind the intervals (see analysis/edf.hpp, kMinConfidence / kMaxConfidence).
CLI::Validator confidence_level();

}  // namespace gyronoise::cli
