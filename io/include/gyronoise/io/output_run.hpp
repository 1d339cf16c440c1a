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
#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <vector>

#include "gyronoise/core/time_series.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/record_writer.hpp"
#include "gyronoise/io/truth_json.hpp"
#include "gyronoise/simulator/record_stream.hpp"
#include "gyronoise/simulator/scenario.hpp"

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

/// A record produced block by block, for a run too long to hold in memory.
struct RecordBlocks {
  /// One series per axis with its name, unit, kind and sample interval; values empty.
  std::vector<TimeSeries> layout;
  std::size_t samples = 0;  ///< per axis, in the whole record
  /// Fills block[a].values (block starts as a copy of layout) with the next samples of
  /// every axis, all of one length; returns it, 0 once the record is complete.
  std::function<std::size_t(std::vector<TimeSeries>& block)> next;
};

/// The axes of `scenario` as write_run names and writes them (rad/s rate series, no samples).
std::vector<TimeSeries> run_layout(const simulator::Scenario& scenario);

/// `stream`'s record in blocks of at most `block_samples` samples per axis.
RecordBlocks record_blocks(simulator::RecordStream& stream, std::size_t block_samples);

/// write_run for a record in blocks, by the same protocol, except that step 1 checks
/// each block just before it is written: a non-finite sample throws InputError after
/// some blocks went to the temporaries, which are then removed (nothing in `directory`
/// changed). The bytes are those of write_run for the same samples.
RecordFiles write_run(const std::filesystem::path& directory, const RecordBlocks& record, RecordWriteFormat format,
                      const units::Unit& unit, const simulator::Truth& truth);

/// Throws InputError (key duration_s, naming the samples, the bytes needed and free)
/// when the file system of `directory` (or of its nearest existing ancestor; of each
/// data file's target where it is a symlink) has less room for this user (statvfs
/// f_bavail) than record_bytes_bound() of the scenario's data files. Data files that
/// exist and are not regular files (a FIFO, a device: streams) are not counted.
void check_run_disk_space(const std::filesystem::path& directory, const simulator::Scenario& scenario,
                          RecordWriteFormat format, const units::Unit& unit);

/// Reads `directory`/truth.json and checks each data file it lists against the size and
/// CRC-32 recorded there. Throws InputError naming the file and the mismatch (or a
/// missing truth.json: the run is incomplete). Entries without a recorded size or CRC
/// (truth files of older versions) are checked for existence only.
TruthFile check_run_directory(const std::filesystem::path& directory);

}  // namespace gyronoise::io
