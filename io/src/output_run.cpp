#include "gyronoise/io/output_run.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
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

/// A test's window into the protocol: with GYRONOISE_STOP_AT=<step> in the environment
/// the process stops itself (SIGSTOP) at that step, so that a test can SIGKILL it at
/// exactly that instant instead of hoping to catch a few microseconds by polling.
/// Steps: "old-truth-removed", "data-renamed". Unset: nothing happens.
void stop_point(const char* step) {
  const char* wanted = std::getenv("GYRONOISE_STOP_AT");
  if (wanted != nullptr && std::strcmp(wanted, step) == 0) ::raise(SIGSTOP);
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

/// flock(LOCK_EX) on a directory for the lifetime of the object (advisory: every
/// gyronoise run takes it; waits for the run holding it).
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::filesystem::path& directory)
      : fd_(::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0)
      throw InputError(std::string("cannot open the run directory: ") + std::strerror(errno), {.source = directory.string()});
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno == EINTR) continue;
      ::close(fd_);
      throw InputError(std::string("cannot lock the run directory: ") + std::strerror(errno), {.source = directory.string()});
    }
  }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;
  ~DirectoryLock() { ::close(fd_); }  // closing releases the lock

 private:
  int fd_;
};

std::uint32_t file_crc32(const std::filesystem::path& path, std::uint64_t& size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open the data file listed in truth.json", {.source = path.string()});
  uLong crc = crc32_z(0L, Z_NULL, 0);  // the CRC-32 FdStreamBuf computes (output_stream.cpp)
  std::vector<char> block(1 << 16);
  size = 0;
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    crc = crc32_z(crc, reinterpret_cast<const Bytef*>(block.data()), got);
    size += got;
  }
  if (in.bad()) throw InputError("cannot read the data file", {.source = path.string()});
  return static_cast<std::uint32_t>(crc);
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

namespace {

using DataFiles = std::vector<std::unique_ptr<AtomicFile>>;

/// Steps 2-4 of the protocol (one home for both forms of write_run): opens a temporary
/// for each distinct file of `record`, lets `write_data` fill them (in that order),
/// finishes them and records their sizes and CRCs, then truth.json, and the renames.
RecordFiles publish_run(const std::filesystem::path& directory, RecordFiles record, RecordWriteFormat format,
                        const std::function<void(DataFiles&)>& write_data, const simulator::Truth& truth) {
  (void)truth_to_json(truth);  // step 1 for the truth: throws naming the first non-finite key
  DataFiles data;
  for (const auto& name : distinct_files(record.files))
    data.push_back(std::make_unique<AtomicFile>(directory / name, format == RecordWriteFormat::f64));
  write_data(data);
  for (auto& file : data) {
    file->finish();
    for (auto& f : record.files)
      if (directory / f.path == file->path()) {
        f.size_bytes = file->bytes_written();
        f.crc32 = file->crc32();
      }
  }
  AtomicFile truth_file(directory / kTruthName);
  truth_file.stream() << truth_to_json(truth, &record);
  truth_file.finish();

  // Two runs into one directory at once (two seeds into the default out/<name>) must
  // not interleave their renames: the directory is locked from the old truth's removal
  // to the new truth's rename, so each run's data and truth land together.
  const DirectoryLock lock(directory);
  retire_old_truth(truth_file);
  sync_directory(directory);
  stop_point("old-truth-removed");
  for (auto& d : data) d->commit();
  sync_directory(directory);
  stop_point("data-renamed");
  truth_file.commit();
  return record;
}

RecordFiles record_entry(std::span<const TimeSeries> axes, RecordWriteFormat format, const units::Unit& unit) {
  const units::Unit& written = format == RecordWriteFormat::csv ? unit : units::si_unit(units::Dimension::rate);
  return {format == RecordWriteFormat::csv ? "csv" : "f64", std::string(written.symbol),
          record_file_names(axes, format, unit)};
}

/// A failed write stops the run at once (not after generating the rest of the record).
void stop_on_write_error(DataFiles& files) {
  for (auto& f : files)
    if (!f->stream()) f->finish();  // throws OutputError naming the file and the system error
}

/// `path` made absolute, or its nearest ancestor that exists (the directory may be created later).
std::filesystem::path existing_ancestor(std::filesystem::path path) {
  std::error_code ec;
  path = std::filesystem::absolute(path, ec);
  while (!std::filesystem::exists(path, ec) && path.has_relative_path()) path = path.parent_path();
  return path;
}

std::string count_text(long double v) {
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%.15Lg", v);
  return text.data();
}

}  // namespace

RecordFiles write_run(const std::filesystem::path& directory, std::span<const TimeSeries> axes,
                      RecordWriteFormat format, const units::Unit& unit, const simulator::Truth& truth) {
  check_run_writable(axes, format, unit, truth);
  const RecordFiles record = record_entry(axes, format, unit);
  const std::vector<std::string> names = distinct_files(record.files);
  return publish_run(
      directory, record, format,
      [&](DataFiles& files) {
        for (std::size_t i = 0; i < files.size(); ++i) write_data_file(*files[i], axes, record, unit, names[i]);
      },
      truth);
}

RecordFiles write_run(const std::filesystem::path& directory, const RecordBlocks& blocks, RecordWriteFormat format,
                      const units::Unit& unit, const simulator::Truth& truth) {
  const RecordFiles record = record_entry(blocks.layout, format, unit);
  const auto write_blocks = [&](DataFiles& files) {
    if (format == RecordWriteFormat::csv) write_csv_header(files.front()->stream(), blocks.layout, unit);
    std::vector<TimeSeries> block = blocks.layout;
    std::size_t position = 0;
    for (std::size_t count; (count = blocks.next(block)) > 0; position += count) {
      for (const auto& a : block) GYRONOISE_EXPECTS(a.values.size() == count);
      check_record_writable(block, format, unit, position);
      if (format == RecordWriteFormat::csv) {
        write_csv_rows(files.front()->stream(), block, unit, position);
      } else {
        // one f64 file per axis, in the order of the record's file entries
        for (std::size_t a = 0; a < block.size(); ++a) write_f64_record(files[a]->stream(), block[a]);
      }
      stop_on_write_error(files);
    }
    GYRONOISE_EXPECTS(position == blocks.samples);
  };
  return publish_run(directory, record, format, write_blocks, truth);
}

std::vector<TimeSeries> run_layout(const simulator::Scenario& scenario) {
  std::vector<TimeSeries> layout;
  for (const auto& a : scenario.axes) {
    TimeSeries ts;
    ts.sample_interval_s = 1.0 / scenario.sample_rate_hz;
    ts.kind = SampleKind::rate;
    ts.name = a.name;
    layout.push_back(std::move(ts));
  }
  return layout;
}

RecordBlocks record_blocks(simulator::RecordStream& stream, std::size_t block_samples) {
  GYRONOISE_EXPECTS(block_samples > 0);
  RecordBlocks blocks;
  for (const auto& name : stream.axis_names()) {
    TimeSeries ts;
    ts.sample_interval_s = 1.0 / stream.sample_rate_hz();
    ts.kind = SampleKind::rate;
    ts.name = name;
    blocks.layout.push_back(std::move(ts));
  }
  blocks.samples = stream.sample_count();
  auto buffers = std::make_shared<std::vector<std::vector<double>>>();
  blocks.next = [&stream, block_samples, buffers](std::vector<TimeSeries>& block) {
    for (std::size_t a = 0; a < block.size() && a < buffers->size(); ++a) (*buffers)[a].swap(block[a].values);
    const std::size_t count = stream.next(block_samples, *buffers);
    for (std::size_t a = 0; a < block.size(); ++a) (*buffers)[a].swap(block[a].values);
    return count;
  };
  return blocks;
}

void check_run_disk_space(const std::filesystem::path& directory, const simulator::Scenario& scenario,
                          RecordWriteFormat format, const units::Unit& unit) {
  const std::vector<TimeSeries> layout = run_layout(scenario);
  const std::size_t samples = scenario.sample_count();
  const RecordFiles record = record_entry(layout, format, unit);
  std::map<dev_t, std::pair<std::uint64_t, std::filesystem::path>> need;  // per file system: bytes, a directory on it
  for (const auto& name : distinct_files(record.files)) {
    const std::filesystem::path path = directory / name;
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);  // symlinks followed
    if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) continue;
    std::vector<TimeSeries> axes;  // the axes this file holds
    for (std::size_t a = 0; a < layout.size(); ++a)
      if (record.files[a].path == name) axes.push_back(layout[a]);
    const std::filesystem::path where =
        existing_ancestor(std::filesystem::exists(status) ? std::filesystem::canonical(path, ec).parent_path() : directory);
    struct stat st {};
    if (::stat(where.c_str(), &st) != 0) continue;  // nothing to measure: the write reports it
    auto& entry = need[st.st_dev];
    entry.first += record_bytes_bound(axes, samples, format, unit);
    entry.second = where;
  }
  for (const auto& [device, bytes_where] : need) {
    const auto& [bytes, where] = bytes_where;
    std::error_code ec;
    const std::filesystem::space_info space = std::filesystem::space(where, ec);
    if (ec || bytes <= space.available) continue;
    const bool exact = format == RecordWriteFormat::f64;
    throw InputError("a record of " + std::to_string(samples) + " samples per axis x " + std::to_string(layout.size()) +
                         " axis(es) takes " + (exact ? "" : "up to ") + count_text(bytes) + " bytes as " +
                         record.format + (exact ? " (8 bytes a sample)" : " (at most 25 bytes a number)") +
                         " but the file system of " + where.string() + " has " + count_text(space.available) +
                         " bytes free; free space, write elsewhere (--out), or shorten duration_s",
                     {.key = "duration_s", .value = count_text(scenario.duration_s)});
  }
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
