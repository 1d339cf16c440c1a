// Fuzz target: the f64 record reader (raw little-endian float64 samples), in memory
// (io::parse_record) and through a file (io::read_record, which reads a regular .f64
// file straight into the sample vector). The first input byte chooses the options:
// the sample rate (ordinary and extreme), --kind, --units, --column, explicit or
// automatic format, and memory or file; the rest is the file's content.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "gyronoise/io/record_reader.hpp"

namespace {

using gyronoise::SampleKind;
using gyronoise::io::RecordFormat;
using gyronoise::io::RecordReadOptions;

// 1e308 Hz and 3e-300 Hz: sample intervals near the ends of the double range.
constexpr double kRates[] = {100.0, 1.0, 1e308, 3e-300};
constexpr const char* kDataColumns[] = {"", "1", "", "2"};

RecordReadOptions options_from(std::uint8_t bits) {
  RecordReadOptions o;
  o.sample_rate_hz = kRates[bits & 3u];
  o.kind = (bits & 4u) ? SampleKind::angle : SampleKind::rate;
  o.format = (bits & 8u) ? RecordFormat::f64 : RecordFormat::automatic;  // auto: by ".f64"
  if (bits & 16u) o.unit = o.kind == SampleKind::angle ? "arcsec" : "deg/h";
  o.data_column = kDataColumns[(bits >> 5) & 3u];
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gyronoise::fuzz::Input input;
  if (!gyronoise::fuzz::split_input(data, size, input)) return 0;
  const RecordReadOptions options = options_from(input.options);
  const bool through_file = (input.options & 128u) != 0;
  gyronoise::fuzz::read_or_refuse([&] {
    if (through_file) {
      const auto path = gyronoise::fuzz::scratch_dir().write("record.f64", input.content);
      gyronoise::fuzz::check_record(gyronoise::io::read_record(path.string(), options));
    } else {
      gyronoise::fuzz::check_record(gyronoise::io::parse_record(input.content, "record.f64", options));
    }
  });
  return 0;
}
