#include "gyronoise/io/output_run.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <boost/crc.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/io/atomic_file.hpp"

namespace gyronoise::io {
namespace {

constexpr const char* kTruthName = "truth.json";

/// The distinct data file names (a CSV holds every axis).
std::vector<std::string> distinct_files(const std::vector<RecordFileName>& names) {
  std::vector<std::string> files;
  for (const auto& n : names)
    if (std::find(files.begin(), files.end(), n.path) == files.end()) files.push_back(n.path);
  return files;
}

/// Writes data file `name` (an entry of record_file_names) into `file` and finishes it.
void write_data_file(AtomicFile& file, std::span<const TimeSeries> axes, const RecordFiles& record,
                     const units::Unit& unit, const std::string& name) {
  if (record.format == "csv") {
    write_csv_record(file.stream(), axes, unit);
  } else {
    const auto entry = std::find_if(record.files.begin(), record.files.end(),
                                    [&](const RecordFiles::File& f) { return f.path == name; });
    GYRONOISE_EXPECTS(entry != record.files.end());
    write_f64_record(file.stream(), axes[static_cast<std::size_t>(entry - record.files.begin())]);
  }
  file.finish();
}

/// Unlinks the old truth.json (only a regular file: a FIFO or device stays).
void retire_old_truth(const AtomicFile& truth) {
  if (truth.is_stream()) return;
  if (::unlink(truth.target_path().c_str()) != 0 && errno != ENOENT)
    throw InputError(std::string("cannot remove the previous truth file: ") + std::strerror(errno),
                     {.source = truth.path().string()});
}

/// Makes the renames and the unlink so far durable before the next step (after a power
/// loss the directory must not show truth.json renamed before its data). Best effort:
/// a file system that cannot sync a directory still keeps the order for a SIGKILL.
void sync_directory(const std::filesystem::path& directory) {
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

std::uint32_t file_crc32(const std::filesystem::path& path, std::uint64_t& size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open the data file listed in truth.json", {.source = path.string()});
  boost::crc_32_type crc;
  std::vector<char> block(1 << 16);
  size = 0;
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    crc.process_bytes(block.data(), got);
    size += got;
  }
  if (in.bad()) throw InputError("cannot read the data file", {.source = path.string()});
  return crc.checksum();
}

}  // namespace

std::vector<std::filesystem::path> run_file_paths(const std::filesystem::path& directory,
                                                  std::span<const TimeSeries> axes, RecordWriteFormat format,
                                                  const units::Unit& unit) {
  std::vector<std::filesystem::path> paths;
  for (const auto& f : distinct_files(record_file_names(axes, format, unit))) paths.push_back(directory / f);
  paths.push_back(directory / kTruthName);
  return paths;
}

void check_run_writable(std::span<const TimeSeries> axes, RecordWriteFormat format, const units::Unit& unit,
                        const simulator::Truth& truth) {
  check_record_writable(axes, format, unit);
  (void)truth_to_json(truth);  // throws naming the first non-finite key
}

RecordFiles write_run(const std::filesystem::path& directory, std::span<const TimeSeries> axes,
                      RecordWriteFormat format, const units::Unit& unit, const simulator::Truth& truth) {
  check_run_writable(axes, format, unit, truth);
  const units::Unit& written = format == RecordWriteFormat::csv ? unit : units::si_unit(units::Dimension::rate);
  RecordFiles record{format == RecordWriteFormat::csv ? "csv" : "f64", std::string(written.symbol),
                     record_file_names(axes, format, unit)};

  std::vector<std::unique_ptr<AtomicFile>> data;
  for (const auto& name : distinct_files(record.files)) {
    data.push_back(std::make_unique<AtomicFile>(directory / name, format == RecordWriteFormat::f64));
    write_data_file(*data.back(), axes, record, unit, name);
    for (auto& f : record.files)
      if (f.path == name) {
        f.size_bytes = data.back()->bytes_written();
        f.crc32 = data.back()->crc32();
      }
  }
  AtomicFile truth_file(directory / kTruthName);
  truth_file.stream() << truth_to_json(truth, &record);
  truth_file.finish();

  retire_old_truth(truth_file);
  sync_directory(directory);
  for (auto& d : data) d->commit();
  sync_directory(directory);
  truth_file.commit();
  return record;
}

TruthFile check_run_directory(const std::filesystem::path& directory) {
  const std::filesystem::path truth_path = directory / kTruthName;
  std::error_code ec;
  if (!std::filesystem::exists(truth_path, ec))
    throw InputError("no truth.json: not a run directory, or its run is incomplete (interrupted or failed)",
                     {.source = directory.string()});
  TruthFile truth = read_truth_json(truth_path);
  if (!truth.record) return truth;
  for (const auto& f : truth.record->files) {
    const std::filesystem::path path = directory / f.path;
    if (!f.size_bytes || !f.crc32) {
      if (!std::filesystem::exists(path, ec))
        throw InputError("the data file listed in truth.json is missing", {.source = path.string()});
      continue;
    }
    std::uint64_t size = 0;
    const std::uint32_t crc = file_crc32(path, size);
    if (size != *f.size_bytes)
      throw InputError("the data file has " + std::to_string(size) + " bytes, truth.json records " +
                           std::to_string(*f.size_bytes) + ": data and truth are not from the same run",
                       {.source = path.string()});
    if (crc != *f.crc32) {
      std::array<char, 64> text{};
      std::snprintf(text.data(), text.size(), "CRC-32 %08x, truth.json records %08x", crc, *f.crc32);
      throw InputError(std::string("the data file's ") + text.data() + ": data and truth are not from the same run",
                       {.source = path.string()});
    }
  }
  return truth;
}

}  // namespace gyronoise::io
