// Fuzz target: the Allan-curve reader of `gyronoise fit` (io::looks_like_curve, which
// the CLI asks first, then io::parse_curve_text). The first input byte chooses the
// options: --units, --estimator, --duration and --tau0 (ordinary and extreme values);
// the rest is the file's content.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz_support.hpp"
#include "gyronoise/io/curve_reader.hpp"

namespace {

using gyronoise::io::CurveReadOptions;

constexpr const char* kUnits[] = {"", "deg/h", "rad/s", "arcsec"};  // arcsec: not a rate
constexpr const char* kEstimators[] = {"", "oadev", "adev", "totdev"};
constexpr std::optional<double> kDurations[] = {std::nullopt, 100.0, 1e300, 1e-300};
constexpr std::optional<double> kTau0s[] = {std::nullopt, 0.01, 1e300, 1e-300};

CurveReadOptions options_from(std::uint8_t bits) {
  CurveReadOptions o;
  o.unit = kUnits[bits & 3u];
  o.estimator = kEstimators[(bits >> 2) & 3u];
  o.duration_s = kDurations[(bits >> 4) & 3u];
  o.tau0_s = kTau0s[(bits >> 6) & 3u];
  return o;
}

// What curve_reader.hpp promises of an accepted curve.
void check_curve(const gyronoise::io::CurveFile& curve) {
  using gyronoise::fuzz::require;
  const auto& points = curve.input.points;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    require(std::isfinite(p.tau_s) && p.tau_s > 0.0, "tau_s finite and > 0");
    require(i == 0 || p.tau_s > points[i - 1].tau_s, "tau_s strictly increasing");
    require(std::isfinite(p.deviation) && p.deviation > 0.0, "deviation finite and > 0");
    require(!curve.has_edf || (std::isfinite(p.edf) && p.edf > 0.0), "edf finite and > 0");
  }
  require(std::isfinite(curve.input.tau0) && curve.input.tau0 >= 0.0, "tau0 finite, >= 0");
  require(curve.input.n_phase_points >= 0, "record length >= 0");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gyronoise::fuzz::Input input;
  if (!gyronoise::fuzz::split_input(data, size, input)) return 0;
  const CurveReadOptions options = options_from(input.options);
  gyronoise::fuzz::read_or_refuse([&] {
    (void)gyronoise::io::looks_like_curve(input.content);
    check_curve(gyronoise::io::parse_curve_text(input.content, "curve.csv", options));
  });
  return 0;
}
