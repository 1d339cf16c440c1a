#pragma once
// Raw float64 records (record_reader.hpp, "f64"): little-endian samples, one column,
// no names; a regular file read with one read() straight into the sample vector.
// Private to the io library.
#include <string>
#include <string_view>

#include "gyronoise/io/record_reader.hpp"

namespace gyronoise::io::detail {

/// A record from raw float64 bytes held in memory.
Record parse_f64(std::string_view bytes, const std::string& source, const RecordReadOptions& options);

/// A record from a raw float64 file ("-" = standard input).
Record read_f64_file(const std::string& path, const RecordReadOptions& options);

}  // namespace gyronoise::io::detail
