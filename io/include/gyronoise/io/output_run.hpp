#pragma once
// A simulated run directory: its data file(s) and truth.json, made visible together.
//
// Protocol of write_run (a reader never sees a new record with an old truth, even after
// a SIGKILL at any instant):
//  1. every sample and every truth number is checked finite (InputError) before any
//     file is touched;
//  2. every data file is written to a temporary beside its target, each counted and
//     CRC-32'd, flushed, fsynced and closed;
//  3. truth.json, which records each data file's size and CRC-32, is written to its
//     temporary;
//  4. the old truth.json is unlinked, then the data files are renamed into place, then
//     truth.json is renamed last.
// So at every instant the directory holds either the old pair, data without a
// truth.json (a run in progress or broken off: check_run_directory refuses it), or
// the new pair. Other files in the directory are left alone.
#include <filesystem>
#include <span>

#include "gyronoise/core/time_series.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/record_writer.hpp"
#include "gyronoise/io/truth_json.hpp"

namespace gyronoise::io {

/// The targets write_run would write in `directory` (data files, then truth.json).
std::vector<std::filesystem::path> run_file_paths(const std::filesystem::path& directory,
                                                  std::span<const TimeSeries> axes, RecordWriteFormat format,
                                                  const units::Unit& unit);

/// Throws InputError unless write_run could write `axes` and `truth` (every value
/// finite in the unit it is written in). Touches no file.
void check_run_writable(std::span<const TimeSeries> axes, RecordWriteFormat format, const units::Unit& unit,
                        const simulator::Truth& truth);

/// Writes the run into `directory` (which must exist) by the protocol above and returns
/// the record entry written into truth.json.
RecordFiles write_run(const std::filesystem::path& directory, std::span<const TimeSeries> axes,
                      RecordWriteFormat format, const units::Unit& unit, const simulator::Truth& truth);

/// Reads `directory`/truth.json and checks each data file it lists against the size and
/// CRC-32 recorded there. Throws InputError naming the file and the mismatch (or a
/// missing truth.json: the run is incomplete). Entries without a recorded size or CRC
/// (truth files of older versions) are checked for existence only.
TruthFile check_run_directory(const std::filesystem::path& directory);

}  // namespace gyronoise::io
