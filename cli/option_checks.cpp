#include "option_checks.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>

#include "gyronoise/analysis/edf.hpp"
#include "gyronoise/analysis/fit.hpp"
#include "gyronoise/analysis/tau_grid.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/plots/gnuplot.hpp"

namespace gyronoise::cli {
namespace {

/// "in [1e-12, 0.5]", "in (0, 1e+09]"; a range with an infinite end is one-sided ("> 0").
std::string range_text(double low, double high, End low_end, End high_end) {
  const bool no_low = std::isinf(low), no_high = std::isinf(high);
  if (no_low && no_high) return "finite";
  if (no_high) return std::string(low_end == End::open ? "> " : ">= ") + text::number(low);
  if (no_low) return std::string(high_end == End::open ? "< " : "<= ") + text::number(high);
  return "in " + std::string(low_end == End::open ? "(" : "[") + text::number(low) + ", " + text::number(high) +
         (high_end == End::open ? ")" : "]");
}

bool inside(double v, double low, double high, End low_end, End high_end) {
  const bool above = low_end == End::open ? v > low : v >= low;
  const bool below = high_end == End::open ? v < high : v <= high;
  return above && below;
}

/// Why `text` is not a finite decimal real, or "" (and the value) when it is one.
std::string parse_finite_real(std::string_view text, double& value) {
  const char* first = text.data();
  const char* last = first + text.size();
  if (first != last && *first == '+') ++first;  // CLI11 and strtod accept a leading '+'
  const auto [ptr, ec] = std::from_chars(first, last, value, std::chars_format::general);
  if (text.empty() || ptr != last || (ec != std::errc{} && ec != std::errc::result_out_of_range))
    return "not a number";
  if (ec == std::errc::result_out_of_range)
    return "out of the range of a double (magnitudes from about 2.2e-308 to 1.8e+308)";
  if (!std::isfinite(value)) return "not a finite number";
  return {};
}

std::string message(std::string_view text, const std::string& rule) {
  return "value '" + shown(text) + "': " + rule;
}

/// The exact text CLI11's conversion (strtold) reads back as `v`: a hexadecimal float.
std::string exact_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

std::string unit_rule(std::string_view symbol, bool rate_like) {
  try {
    const units::Unit& unit = units::find_unit(symbol);
    if (rate_like && unit.dimension != units::Dimension::rate && unit.dimension != units::Dimension::dimensionless) {
      std::string known;
      for (const auto s : units::symbols(units::Dimension::rate)) known += (known.empty() ? "" : ", ") + std::string(s);
      return message(symbol, "not a rate unit; expected one of " + known + ", or 1 (dimensionless)");
    }
    return {};
  } catch (const InputError& e) {
    return message(symbol, e.rule());
  }
}

}  // namespace

CLI::Validator real_in(double low, double high, End low_end, End high_end) {
  const std::string range = range_text(low, high, low_end, high_end);
  const std::string rule = "must be " + range;
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0.0;
        if (const std::string why = parse_finite_real(text, v); !why.empty()) return message(text, why);
        if (!inside(v, low, high, low_end, high_end)) return message(text, rule);
        text = exact_text(v);
        return {};
      },
      range, "real " + range);
}

CLI::Validator integer_in(std::int64_t low, std::int64_t high) {
  const std::string range = "[" + std::to_string(low) + ", " + std::to_string(high) + "]";
  const std::string rule = "must be an integer in " + range;
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const char* first = text.data();
        const char* last = first + text.size();
        if (first != last && *first == '+') ++first;
        std::int64_t v = 0;
        const auto [ptr, ec] = std::from_chars(first, last, v);
        if (text.empty() || ptr != last || (ec != std::errc{} && ec != std::errc::result_out_of_range))
          return message(text, "not an integer");
        if (ec == std::errc::result_out_of_range || v < low || v > high) return message(text, rule);
        text = std::to_string(v);  // decimal: CLI11 would read a leading 0 as octal
        return {};
      },
      "in " + range, "integer in " + range);
}

analysis::NoiseIdPolicy parse_noise_id(const std::string& text) {
  analysis::NoiseIdPolicy policy;  // auto: Mode::automatic
  if (text == "auto") return policy;
  if (text == "stable32") {
    policy.mode = analysis::NoiseIdPolicy::Mode::stable32;
    return policy;
  }
  int alpha = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, alpha);
  if (ec != std::errc{} || ptr != end || alpha < -4 || alpha > 2)
    throw InputError("expected auto, stable32 or an integer alpha in -4..2", {.key = "--noise-id", .value = shown(text)});
  policy.mode = analysis::NoiseIdPolicy::Mode::fixed;
  policy.alpha = alpha;
  return policy;
}

CLI::Validator tau_grid() {
  return parsed_by([](const std::string& t) { analysis::TauGrid::parse(t); }, "GRID");
}

CLI::Validator fit_tau_grid() {
  return parsed_by([](const std::string& t) { analysis::check_fit_grid(analysis::TauGrid::parse(t), {.source = "--taus"}); },
                   "GRID");
}

CLI::Validator non_empty(Default fallback) {
  const std::string rule = fallback == Default::exists ? "value '': must not be empty (leave the option out for its default)"
                                                       : "value '': must not be empty (a file name, or - where standard input serves)";
  return CLI::Validator([rule](std::string& text) -> std::string { return text.empty() ? rule : ""; }, "", "non-empty");
}

CLI::Validator picture_name() {
  return parsed_by([](const std::string& t) { plots::image_format(t); }, "FILE.png|FILE.svg");
}

CLI::Validator unit_name() {
  return CLI::Validator([](std::string& text) { return unit_rule(text, false); }, "UNIT", "unit name");
}

CLI::Validator rate_unit_name() {
  return CLI::Validator([](std::string& text) { return unit_rule(text, true); }, "UNIT", "rate unit name");
}

CLI::Validator confidence_level() {
  return real_in(analysis::kMinConfidence, analysis::kMaxConfidence);
}

std::optional<std::vector<NoiseTerm>> parse_terms(const std::string& text, const std::string& key) {
  if (text == "auto") return std::nullopt;
  std::vector<NoiseTerm> terms;
  for (const std::string& item : text::comma_list(text, {.key = key}, "Q, N, B, K, R")) {
    const NoiseTerm t = parse_noise_term(item);
    if (std::find(terms.begin(), terms.end(), t) != terms.end())
      throw InputError("a term is listed twice", {.key = key, .value = item});
    terms.push_back(t);
  }
  return terms;
}

}  // namespace gyronoise::cli
