// Fuzz target: the csv/text record reader (io::parse_record, the in-memory entry point
// that read_record uses after mapping the file) with the options the CLI can pass.
// The first input byte chooses the options, bit by bit, so that one mutated byte moves
// to another combination of --format, the source name, --kind, --rate, --column,
// --time-column, --units and the two-thread parser; the rest is the file's content.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "gyronoise/io/record_reader.hpp"

namespace {

using gyronoise::SampleKind;
using gyronoise::io::RecordFormat;
using gyronoise::io::RecordReadOptions;

struct Source {
  RecordFormat format;
  const char* name;  // picks the format by extension (auto) or by content ("-")
};
constexpr Source kSources[] = {{RecordFormat::automatic, "record.csv"},
                               {RecordFormat::csv, "record.csv"},
                               {RecordFormat::text, "record.txt"},
                               {RecordFormat::automatic, "-"}};
constexpr const char* kDataColumns[] = {"", "2", "rate", "rate_x_deg_h"};

RecordReadOptions options_from(std::uint8_t bits) {
  RecordReadOptions o;
  o.format = kSources[bits & 3u].format;
  o.kind = (bits & 4u) ? SampleKind::angle : SampleKind::rate;
  o.sample_rate_hz = (bits & 8u) ? 100.0 : 0.0;
  o.data_column = kDataColumns[(bits >> 4) & 3u];
  o.time_column = (bits & 64u) ? "none" : "";
  if (bits & 128u) {
    // An explicit unit, and the parallel parser on every input long enough for it
    // (after the first 1001 rows) instead of only on records of 16 MiB and more.
    o.unit = o.kind == SampleKind::angle ? "deg" : "deg/h";
    o.parser_threads = 2;
    o.parallel_min_bytes = 0;
  }
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  gyronoise::fuzz::Input input;
  if (!gyronoise::fuzz::split_input(data, size, input)) return 0;
  const RecordReadOptions options = options_from(input.options);
  const std::string source = kSources[input.options & 3u].name;
  gyronoise::fuzz::read_or_refuse(
      [&] { gyronoise::fuzz::check_record(gyronoise::io::parse_record(input.content, source, options)); });
  return 0;
}
