// Raw float64 records (record_f64.hpp).
#include "record_f64.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "input_text.hpp"
#include "record_columns.hpp"
#include "record_samples.hpp"
#include "timestamps.hpp"

namespace gyronoise::io::detail {
namespace {

using text::shown;

void check_f64_options(const RecordReadOptions& options, const std::string& source) {
  if (options.decimal_comma)
    throw UsageError("--decimal-comma applies to text records; " + shown(source) + " is read as raw float64");
  if (!options.data_column.empty() && options.data_column != "1")
    throw InputError("a .f64 file has one column (1) and no names",
                     {.source = source, .key = "--column", .value = options.data_column});
  if (!options.time_column.empty() && options.time_column != "none")
    throw InputError("a .f64 file has no time column: give the sample rate with --rate",
                     {.source = source, .key = "--time-column", .value = options.time_column});
}

void check_f64_size(std::size_t bytes, const std::string& source) {
  if (bytes == 0) throw InputError("no samples: the file is empty", {.source = source});
  if (bytes % sizeof(double) != 0)
    throw InputError("size " + std::to_string(bytes) +
                         " bytes is not a whole number of float64 samples (8 bytes each)",
                     {.source = source});
}

// Raw samples are little-endian; swap on a big-endian host, then reject NaN and Inf.
void finish_f64_samples(std::vector<double>& values, const std::string& source) {
  if constexpr (std::endian::native == std::endian::big) {
    for (double& v : values) {
      std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
      bits = __builtin_bswap64(bits);
      v = std::bit_cast<double>(bits);
    }
  }
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InputError("not a finite number (NaN and infinite values are not allowed)",
                       {.source = source,
                        .key = "sample " + std::to_string(i + 1) + " (byte offset " +
                               std::to_string(i * sizeof(double)) + ")",
                        .value = text::number(values[i])});
}

Record finish_f64(std::vector<double> values, const std::string& source,
                  const RecordReadOptions& options) {
  finish_f64_samples(values, source);
  check_sample_count(values.size(), options.kind, source);
  RecordInfo info{.source = source, .format = RecordFormat::f64, .data_column = "column 1"};
  const units::Unit unit = resolve_unit(options, "", false, source, info.unit_origin);
  const double tau0 = sample_interval(options, 0.0, false, source);
  check_record_times(tau0, values.size(), "", source);
  return assemble(std::move(values), tau0, unit, options, std::move(info));
}

}  // namespace

Record parse_f64(std::string_view bytes, const std::string& source, const RecordReadOptions& options) {
  check_f64_options(options, source);
  check_f64_size(bytes.size(), source);
  check_binary_bytes(bytes, source);
  const std::size_t n = bytes.size() / sizeof(double);
  std::vector<double> values = sample_vector(n, source);
  values.resize(n);
  std::memcpy(values.data(), bytes.data(), bytes.size());
  return finish_f64(std::move(values), source, options);
}

Record read_f64_file(const std::string& path, const RecordReadOptions& options) {
  check_f64_options(options, path);
  long long size = -1;
  FileDescriptor file = open_input(path, size);
  if (size < 0) {
    const StreamBytes bytes = read_stream(file.get(), path, StreamContent::binary);
    return parse_f64(bytes.view(), path, options);
  }
  check_f64_size(static_cast<std::size_t>(size), path);
  const std::size_t n = static_cast<std::size_t>(size) / sizeof(double);
  std::vector<double> values = sample_vector(n, path);
  values.resize(n);
  read_exactly(file.get(), reinterpret_cast<char*>(values.data()), static_cast<std::size_t>(size), path);
  check_binary_bytes(std::string_view(reinterpret_cast<const char*>(values.data()), static_cast<std::size_t>(size)), path);
  return finish_f64(std::move(values), path, options);
}

}  // namespace gyronoise::io::detail
