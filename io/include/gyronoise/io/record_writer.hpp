#pragma once
// Writers of simulated rate records, in the formats io/record_reader.hpp reads back
// (docs/truth-format.md describes the files):
//  * csv  header "t_s,rate_<axis>_<unit>,..." then one row per sample; t_s = n / fs is
//         the start of sample interval n, in s; numbers are written as the shortest
//         text that reads back to the same double (std::to_chars), so a file is
//         byte-identical for identical samples and reading it loses nothing.
//  * f64  raw little-endian IEEE-754 float64, one column: one file per axis, always in
//         rad/s (the file has no header that could name another unit).
// Files are written through io::AtomicFile: a failure leaves no partial file. Samples
// that are not finite in the written unit are refused (InputError) before any byte.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <vector>
#include <span>
#include <string>
#include <string_view>

#include "gyronoise/core/time_series.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/truth_json.hpp"

namespace gyronoise::io {

enum class RecordWriteFormat { csv, f64 };

/// Column-name suffix of a rate unit: its canonical symbol with '/' replaced by '_'
/// (rad/s -> rad_s, deg/s -> deg_s, deg/h -> deg_h, urad/s -> urad_s). The reader's
/// unit_from_column_name() maps it back. Precondition: a rate unit.
std::string unit_column_suffix(const units::Unit& unit);

/// "rate_<axis>_<suffix>", e.g. rate_x_rad_s.
std::string rate_column_name(std::string_view axis, const units::Unit& unit);

/// Throws InputError (naming the axis, the sample and its value) unless every sample,
/// converted to the unit it would be written in (`unit` for csv, rad/s for f64), is a
/// finite double. Preconditions as write_csv_record. `first_sample`: the index in the
/// record of the axes' first sample (a block of a record written in blocks), for the message.
void check_record_writable(std::span<const TimeSeries> axes, RecordWriteFormat format,
                           const units::Unit& unit, std::size_t first_sample = 0);

/// One data file entry of a run as write_record() names it (truth.json's "record").
using RecordFileName = RecordFiles::File;

/// The file names write_record() uses: data.csv for csv; data.f64 for one f64 axis,
/// else data_<axis>.f64.
std::vector<RecordFileName> record_file_names(std::span<const TimeSeries> axes, RecordWriteFormat format,
                                              const units::Unit& unit);

/// The CSV text of write_csv_record() into `out` (checked by the caller).
/// Precondition: check_record_writable() passed.
void write_csv_record(std::ostream& out, std::span<const TimeSeries> axes, const units::Unit& unit);

/// write_csv_record() in parts, for a record written in blocks: the header line, then
/// the rows of each block, `first_sample` being the index of the block's first sample
/// in the record (its time t_s = first_sample / fs). The concatenation is byte-identical
/// to write_csv_record() of the whole record.
void write_csv_header(std::ostream& out, std::span<const TimeSeries> axes, const units::Unit& unit);
void write_csv_rows(std::ostream& out, std::span<const TimeSeries> axes, const units::Unit& unit,
                    std::size_t first_sample);

/// An upper bound of the bytes of a run's data file(s) in `format` (all files together):
/// exact for f64 (8 bytes a sample), for csv the header plus the longest text of each
/// number (24 characters, std::to_chars' shortest round-trip form) and its separator.
std::uint64_t record_bytes_bound(std::span<const TimeSeries> axes, std::size_t samples, RecordWriteFormat format,
                                 const units::Unit& unit);

/// The f64 bytes of write_f64_record() into `out`. Precondition: check_record_writable().
void write_f64_record(std::ostream& out, const TimeSeries& axis);

/// Writes all axes as columns of one CSV file, converted to `unit` (a rate unit).
/// Preconditions: at least one axis; all axes rate records of equal length and
/// sample interval, in a rate unit.
void write_csv_record(const std::filesystem::path& path, std::span<const TimeSeries> axes,
                      const units::Unit& unit);

/// Writes one axis as raw little-endian float64 in rad/s.
void write_f64_record(const std::filesystem::path& path, const TimeSeries& axis);

/// Writes a run's record into `directory` (which must exist): data.csv for csv; for
/// f64 data.f64 when there is one axis, else data_<axis>.f64 per axis. `unit` applies
/// to csv only (f64 is rad/s; precondition: unit is rad/s for f64). Returns the files
/// written, as recorded under "record" in truth.json.
RecordFiles write_record(const std::filesystem::path& directory, std::span<const TimeSeries> axes,
                         RecordWriteFormat format, const units::Unit& unit);

}  // namespace gyronoise::io
