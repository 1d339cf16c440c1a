#include "gyronoise/io/record_writer.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ostream>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/io/atomic_file.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::io {
namespace {

void expect_rate_records(std::span<const TimeSeries> axes) {
  GYRONOISE_EXPECTS(!axes.empty());
  for (const auto& a : axes) {
    GYRONOISE_EXPECTS(a.kind == SampleKind::rate);
    GYRONOISE_EXPECTS(a.unit.dimension == units::Dimension::rate);
    GYRONOISE_EXPECTS(a.values.size() == axes.front().values.size());
    GYRONOISE_EXPECTS(a.sample_interval_s == axes.front().sample_interval_s);
  }
}

/// Appends the shortest round-trip text of `value` (std::to_chars without a precision).
/// check_record_writable() has ruled out non-finite values before the first byte.
void append_number(std::string& out, double value) {
  GYRONOISE_EXPECTS(std::isfinite(value));
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  GYRONOISE_EXPECTS(result.ec == std::errc());
  out.append(buffer.data(), result.ptr);
}

/// Factor from a series' unit to `unit` (same dimension, checked).
double conversion_factor(const units::Unit& from, const units::Unit& to) {
  return units::convert(1.0, from, to);
}

std::uint64_t to_little_endian(std::uint64_t bits) {
  if constexpr (std::endian::native == std::endian::little) {
    return bits;
  } else {
    std::uint64_t swapped = 0;
    for (int i = 0; i < 8; ++i) swapped = (swapped << 8) | ((bits >> (8 * i)) & 0xffU);
    return swapped;
  }
}

}  // namespace

std::string unit_column_suffix(const units::Unit& unit) {
  GYRONOISE_EXPECTS(unit.dimension == units::Dimension::rate);
  std::string suffix(unit.symbol);
  std::replace(suffix.begin(), suffix.end(), '/', '_');
  return suffix;
}

std::string rate_column_name(std::string_view axis, const units::Unit& unit) {
  std::string name = "rate_";
  name += axis;
  name += '_';
  name += unit_column_suffix(unit);
  return name;
}

void check_record_writable(std::span<const TimeSeries> axes, RecordWriteFormat format,
                           const units::Unit& unit, std::size_t first_sample) {
  expect_rate_records(axes);
  const units::Unit& written = format == RecordWriteFormat::csv ? unit : units::si_unit(units::Dimension::rate);
  for (const auto& a : axes) {
    const double factor = conversion_factor(a.unit, written);
    for (std::size_t n = 0; n < a.values.size(); ++n) {
      const double v = a.values[n] * factor;
      if (std::isfinite(v)) continue;
      // %g: never a 300-digit number in the message
      const std::string value = text::number(a.values[n], 6) + " " + std::string(a.unit.symbol);
      throw InputError("the simulated sample is not a finite number in " + std::string(written.symbol) +
                           ": the scenario's coefficients are too large to be represented; nothing was written",
                       {.key = "axis " + a.name + ", sample " + std::to_string(first_sample + n), .value = value});
    }
  }
}

static std::string csv_header(std::span<const TimeSeries> axes, const units::Unit& unit) {
  std::string header = "t_s";
  for (const auto& a : axes) {
    header += ',';
    header += rate_column_name(a.name, unit);
  }
  header += '\n';
  return header;
}

void write_csv_header(std::ostream& out, std::span<const TimeSeries> axes, const units::Unit& unit) {
  expect_rate_records(axes);
  const std::string header = csv_header(axes, unit);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
}

void write_csv_rows(std::ostream& out, std::span<const TimeSeries> axes, const units::Unit& unit,
                    std::size_t first_sample) {
  expect_rate_records(axes);
  std::vector<double> factors;
  for (const auto& a : axes) factors.push_back(conversion_factor(a.unit, unit));
  // t_n = n / fs rather than n * tau0: for fs = 100 Hz, n / 100 is the double nearest
  // to the decimal time, so the column reads 0.07, not 0.07000000000000001.
  const double fs = axes.front().sample_rate_hz();
  const std::size_t count = axes.front().values.size();
  constexpr std::size_t kFlushBytes = 1 << 20;
  std::string chunk;
  chunk.reserve(std::min(kFlushBytes, count * 32 * (axes.size() + 1)) + 1024);
  for (std::size_t n = 0; n < count; ++n) {
    append_number(chunk, static_cast<double>(first_sample + n) / fs);
    for (std::size_t k = 0; k < axes.size(); ++k) {
      chunk += ',';
      append_number(chunk, axes[k].values[n] * factors[k]);
    }
    chunk += '\n';
    if (chunk.size() >= kFlushBytes) {
      if (!out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()))) return;  // the owner reports it
      chunk.clear();
    }
  }
  out.write(chunk.data(), static_cast<std::streamsize>(chunk.size()));
}

void write_csv_record(std::ostream& out, std::span<const TimeSeries> axes, const units::Unit& unit) {
  write_csv_header(out, axes, unit);
  if (out) write_csv_rows(out, axes, unit, 0);
}

std::uint64_t record_bytes_bound(std::span<const TimeSeries> axes, std::size_t samples, RecordWriteFormat format,
                                 const units::Unit& unit) {
  const auto n = static_cast<long double>(samples), columns = static_cast<long double>(axes.size());
  constexpr long double kLongestNumber = 24;  // "-2.2250738585072014e-308"
  const long double bytes = format == RecordWriteFormat::f64
                                ? n * columns * sizeof(double)
                                : static_cast<long double>(csv_header(axes, unit).size()) + n * (columns + 1) * (kLongestNumber + 1);
  return bytes >= 18446744073709551615.0L ? UINT64_MAX : static_cast<std::uint64_t>(bytes);  // saturated
}

void write_csv_record(const std::filesystem::path& path, std::span<const TimeSeries> axes,
                      const units::Unit& unit) {
  check_record_writable(axes, RecordWriteFormat::csv, unit);
  AtomicFile file(path);
  write_csv_record(file.stream(), axes, unit);
  file.commit();
}

void write_f64_record(std::ostream& out, const TimeSeries& axis) {
  expect_rate_records(std::span(&axis, 1));
  const double factor = conversion_factor(axis.unit, units::si_unit(units::Dimension::rate));
  // In blocks, so that the output needs no second copy of the record in memory.
  constexpr std::size_t kBlockWords = 1 << 16;
  std::vector<std::uint64_t> words;
  words.reserve(std::min(kBlockWords, axis.values.size()));
  for (std::size_t start = 0; start < axis.values.size(); start += kBlockWords) {
    const std::size_t end = std::min(axis.values.size(), start + kBlockWords);
    words.clear();
    for (std::size_t n = start; n < end; ++n) {
      const double v = axis.values[n] * factor;
      GYRONOISE_EXPECTS(std::isfinite(v));
      words.push_back(to_little_endian(std::bit_cast<std::uint64_t>(v)));
    }
    if (!out.write(reinterpret_cast<const char*>(words.data()),
                   static_cast<std::streamsize>(words.size() * sizeof(std::uint64_t))))
      return;  // the owner reports it
  }
}

void write_f64_record(const std::filesystem::path& path, const TimeSeries& axis) {
  check_record_writable(std::span(&axis, 1), RecordWriteFormat::f64, units::si_unit(units::Dimension::rate));
  AtomicFile file(path, /*binary=*/true);
  write_f64_record(file.stream(), axis);
  file.commit();
}

std::vector<RecordFileName> record_file_names(std::span<const TimeSeries> axes, RecordWriteFormat format,
                                              const units::Unit& unit) {
  std::vector<RecordFileName> names;
  for (const auto& a : axes) {
    if (format == RecordWriteFormat::csv)
      names.push_back({a.name, "data.csv", rate_column_name(a.name, unit)});
    else
      names.push_back({a.name, axes.size() == 1 ? "data.f64" : "data_" + a.name + ".f64", ""});
  }
  return names;
}

RecordFiles write_record(const std::filesystem::path& directory, std::span<const TimeSeries> axes,
                         RecordWriteFormat format, const units::Unit& unit) {
  check_record_writable(axes, format, unit);
  const bool csv = format == RecordWriteFormat::csv;
  const units::Unit& si = units::si_unit(units::Dimension::rate);
  GYRONOISE_EXPECTS(csv || unit.symbol == si.symbol);
  RecordFiles record{csv ? "csv" : "f64", std::string(csv ? unit.symbol : si.symbol),
                     record_file_names(axes, format, unit)};
  if (csv) {
    write_csv_record(directory / "data.csv", axes, unit);
    return record;
  }
  for (std::size_t k = 0; k < axes.size(); ++k) write_f64_record(directory / record.files[k].path, axes[k]);
  return record;
}

}  // namespace gyronoise::io
