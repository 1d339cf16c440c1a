// Outputs never destroy anything: how every output path is classified (replace, stream,
// refused), that symlinks, FIFOs and devices survive a write, that every write is
// checked, that duplicates are refused, that temporaries go (also on a signal) and that
// a run directory's data and truth are checked as a pair.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/atomic_file.hpp"
#include "gyronoise/io/output_cleanup.hpp"
#include "gyronoise/io/output_run.hpp"
#include "gyronoise/io/output_stream.hpp"
#include "gyronoise/io/output_target.hpp"
#include "gyronoise/io/truth_json.hpp"
#include "file_support.hpp"

namespace {

using gyronoise::test::slurp;
using gyronoise::test::entries;
using gyronoise::test::make_socket;

namespace fs = std::filesystem;
namespace io = gyronoise::io;
namespace units = gyronoise::units;
using gyronoise::InputError;
using gyronoise::TimeSeries;
using gyronoise::UsageError;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

/// A pid that surely runs no process: a child that has been reaped.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

class OutputTarget : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // Short: a socket path must fit in sun_path (108 bytes).
    dir_ = fs::temp_directory_path() / ("gn_ot_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// --- Classification: one table over every kind of path --------------------------------

TEST_F(OutputTarget, AWriteProtectedFileIsRefusedAndKept) {
  // A rename would replace a file whatever its mode (and root passes every access()
  // check): a file with no write bit is refused by its mode, its bytes kept; a symlink to
  // it too. Giving the owner the write bit back makes it an output again.
  const fs::path file = dir_ / "protected.csv";
  std::ofstream(file) << "old";
  fs::permissions(file, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  fs::create_symlink(file, dir_ / "link");
  for (const fs::path& p : {file, dir_ / "link"}) {
    const std::string e = error_of([&] { (void)io::resolve_output_target(p); });
    EXPECT_NE(e.find("write-protected"), std::string::npos) << p << ": " << e;
    EXPECT_NE(e.find("protected.csv"), std::string::npos) << e;
  }
  EXPECT_EQ(slurp(file), "old");
  fs::permissions(file, fs::perms::owner_write, fs::perm_options::add);
  EXPECT_EQ(io::resolve_output_target(file).kind, io::OutputKind::replace);
}


TEST_F(OutputTarget, EveryKindOfPathIsClassifiedByTheOneRule) {
  std::ofstream(dir_ / "regular") << "old";
  fs::create_directory(dir_ / "directory");
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  make_socket(dir_ / "socket");
  fs::create_symlink(dir_ / "regular", dir_ / "link_to_regular");
  fs::create_symlink("regular", dir_ / "relative_link");
  fs::create_symlink(dir_ / "link_to_regular", dir_ / "link_to_link");
  fs::create_symlink(dir_ / "created_by_link", dir_ / "dangling_link");
  fs::create_symlink(dir_ / "directory", dir_ / "link_to_directory");
  fs::create_symlink(dir_ / "fifo", dir_ / "link_to_fifo");
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const fs::path proc_fd = "/proc/self/fd/" + std::to_string(pipe_fds[1]);

  struct Case {
    fs::path path;
    bool refused;
    io::OutputKind kind;
    fs::path resolved;       // where the bytes go (when not refused)
    std::string what;        // in the refusal
  };
  const std::vector<Case> cases{
      {dir_ / "regular", false, io::OutputKind::replace, dir_ / "regular", ""},
      {dir_ / "new_name", false, io::OutputKind::replace, dir_ / "new_name", ""},
      {dir_ / "link_to_regular", false, io::OutputKind::replace, dir_ / "regular", ""},
      {dir_ / "relative_link", false, io::OutputKind::replace, dir_ / "regular", ""},
      {dir_ / "link_to_link", false, io::OutputKind::replace, dir_ / "regular", ""},
      {dir_ / "dangling_link", false, io::OutputKind::replace, dir_ / "created_by_link", ""},
      {dir_ / "fifo", false, io::OutputKind::stream, dir_ / "fifo", ""},
      {dir_ / "link_to_fifo", false, io::OutputKind::stream, dir_ / "fifo", ""},
      {"/dev/null", false, io::OutputKind::stream, "/dev/null", ""},
      {"-", false, io::OutputKind::stream, "-", ""},
      {proc_fd, false, io::OutputKind::stream, proc_fd, ""},
      {dir_ / "directory", true, {}, {}, "is a directory"},
      {dir_ / "link_to_directory", true, {}, {}, "is a directory"},
      {dir_ / "socket", true, {}, {}, "is a socket"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.path.string());
    if (c.refused) {
      const std::string message = error_of([&] { io::check_output_target(c.path); });
      EXPECT_NE(message.find(c.what), std::string::npos) << message;
      EXPECT_NE(message.find(c.path.string()), std::string::npos) << message;
      continue;
    }
    const io::OutputTarget t = io::resolve_output_target(c.path);
    EXPECT_EQ(t.kind, c.kind);
    EXPECT_EQ(fs::path(t.path).lexically_normal(), c.resolved.lexically_normal());
  }
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
  EXPECT_EQ(slurp(dir_ / "regular"), "old") << "classifying touches nothing";
}

TEST_F(OutputTarget, BlockDeviceIsRefusedWhenTheMachineHasOne) {
  for (const char* dev : {"/dev/loop0", "/dev/sda", "/dev/vda", "/dev/nvme0n1"}) {
    struct stat st {};
    if (::stat(dev, &st) != 0 || !S_ISBLK(st.st_mode)) continue;
    const std::string message = error_of([&] { io::check_output_target(dev); });
    EXPECT_NE(message.find("is a block device"), std::string::npos) << message;
    return;
  }
  GTEST_SKIP() << "no block device node in this container";
}

// --- Writing: links stay links, FIFOs and devices stay what they are -------------------

TEST_F(OutputTarget, SymlinkIsFollowedAndItsTargetReplaced) {
  std::ofstream(dir_ / "target.txt") << "old";
  fs::create_symlink("target.txt", dir_ / "link.txt");
  io::write_file_atomically(dir_ / "link.txt", "new");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.txt"));
  EXPECT_EQ(slurp(dir_ / "target.txt"), "new");
  EXPECT_EQ(entries(dir_), (std::vector<std::string>{"link.txt", "target.txt"}));
}

TEST_F(OutputTarget, FifoIsWrittenAsAStreamAndStaysAFifo) {
  const fs::path fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  io::write_file_atomically(fifo, "through the pipe\n");
  reader.join();
  EXPECT_EQ(received, "through the pipe\n");
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(entries(dir_), (std::vector<std::string>{"fifo"})) << "no temporary";
}

TEST_F(OutputTarget, DevNullStaysACharacterDevice) {
  io::write_file_atomically("/dev/null", "discarded");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST_F(OutputTarget, ReplacingKeepsThePermissionBits) {
  const fs::path file = dir_ / "private.txt";
  std::ofstream(file) << "old";
  fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write);
  io::write_file_atomically(file, "new");
  EXPECT_EQ(fs::status(file).permissions(), fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(slurp(file), "new");
}

TEST_F(OutputTarget, RefusedTargetIsLeftAsItWas) {
  fs::create_directory(dir_ / "d");
  std::ofstream(dir_ / "d" / "keep") << "mine";
  const std::string message = error_of([&] { io::write_file_atomically(dir_ / "d", "x"); });
  EXPECT_NE(message.find("is a directory"), std::string::npos) << message;
  EXPECT_EQ(slurp(dir_ / "d" / "keep"), "mine");
  EXPECT_EQ(entries(dir_), (std::vector<std::string>{"d"}));
}

TEST_F(OutputTarget, UncommittedFileLeavesNoTemporaryAndTheOldContent) {
  std::ofstream(dir_ / "out.txt") << "old";
  {
    io::AtomicFile file(dir_ / "out.txt");
    file.stream() << "half";
    file.finish();
    EXPECT_EQ(file.temporary_path().filename().string(), ".out.txt.gyronoise-tmp." + std::to_string(::getpid()));
    if (file.is_unnamed())  // O_TMPFILE: nothing in the directory to leave behind
      EXPECT_EQ(entries(dir_), (std::vector<std::string>{"out.txt"}));
    else
      EXPECT_TRUE(fs::exists(file.temporary_path()));
  }
  EXPECT_EQ(slurp(dir_ / "out.txt"), "old");
  EXPECT_EQ(entries(dir_), (std::vector<std::string>{"out.txt"}));
}

// --- Every write checked --------------------------------------------------------------

TEST_F(OutputTarget, DiskFullNamesThePathAndTheSystemError) {
  const std::string message = error_of([] { io::write_file_atomically("/dev/full", std::string(100000, 'x')); });
  EXPECT_NE(message.find("/dev/full"), std::string::npos) << message;
  EXPECT_NE(message.find(std::strerror(ENOSPC)), std::string::npos) << message;
}

TEST_F(OutputTarget, StreamBufferKeepsTheFirstErrnoAndFailsEveryLaterWrite) {
  const int fd = ::open("/dev/full", O_WRONLY);
  ASSERT_GE(fd, 0);
  io::FdStreamBuf buffer(fd, 16);
  std::ostream out(&buffer);
  out << "more than sixteen bytes of text";
  EXPECT_FALSE(out);
  EXPECT_EQ(buffer.error(), ENOSPC);
  EXPECT_FALSE(buffer.flush_all());
  ::close(fd);
}

TEST_F(OutputTarget, StreamBufferCountsBytesAndCrc32) {
  const fs::path file = dir_ / "crc.txt";
  io::AtomicFile out(file);
  out.stream() << "123456789";  // the CRC-32 check value of this string is cbf43926
  out.commit();
  EXPECT_EQ(out.bytes_written(), 9u);
  EXPECT_EQ(out.crc32(), 0xcbf43926u);
}

// --- Two outputs naming one file -------------------------------------------------------

TEST_F(OutputTarget, TwoOutputsNamingOneFileAreAUsageError) {
  std::ofstream(dir_ / "x") << "old";
  fs::create_symlink(dir_ / "x", dir_ / "link");
  fs::create_hard_link(dir_ / "x", dir_ / "hard");
  fs::create_symlink(dir_ / "new", dir_ / "link_to_new");
  const std::string x = (dir_ / "x").string();
  struct Case {
    std::string a, b;
    bool refused;
  };
  const std::vector<Case> cases{
      {x, x, true},
      {x, (dir_ / "." / "x").string(), true},
      {x, (dir_ / "link").string(), true},
      {x, (dir_ / "hard").string(), true},
      {(dir_ / "new").string(), (dir_ / "sub" / ".." / "new").string(), true},
      {(dir_ / "new").string(), (dir_ / "link_to_new").string(), true},
      {"-", "-", true},
      {x, (dir_ / "y").string(), false},
      {x, "", false},
      {"/dev/null", "/dev/null", false},
  };
  fs::create_directory(dir_ / "sub");
  for (const auto& c : cases) {
    SCOPED_TRACE(c.a + " vs " + c.b);
    bool usage = false;
    try {
      io::check_distinct_outputs({{"--out", c.a}, {"--kalibr", c.b}});
    } catch (const UsageError& e) {
      usage = true;
      EXPECT_NE(std::string(e.what()).find("--kalibr"), std::string::npos) << e.what();
    }
    EXPECT_EQ(usage, c.refused);
  }
}

TEST_F(OutputTarget, OutputDirectoryMustBeADirectory) {
  std::ofstream(dir_ / "file") << "x";
  EXPECT_NO_THROW(io::check_output_directory(dir_));
  EXPECT_NO_THROW(io::check_output_directory(dir_ / "not_yet"));
  const std::string message = error_of([&] { io::check_output_directory(dir_ / "file"); });
  EXPECT_NE(message.find("not a directory"), std::string::npos) << message;
  EXPECT_NE(message.find("a regular file"), std::string::npos) << message;
}

// --- Temporaries: stale ones cleaned, signals remove them ------------------------------

TEST_F(OutputTarget, StaleTemporaryOfADeadProcessIsRemovedByTheNextWrite) {
  const fs::path stale = dir_ / (".out.csv.gyronoise-tmp." + std::to_string(dead_pid()));
  const fs::path alive = dir_ / (".out.csv.gyronoise-tmp." + std::to_string(::getppid()));
  const fs::path other = dir_ / ".other.csv.gyronoise-tmp.999999999";
  for (const auto& p : {stale, alive, other}) std::ofstream(p) << "leftover";
  io::write_file_atomically(dir_ / "out.csv", "new");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(alive)) << "its process still runs";
  EXPECT_TRUE(fs::exists(other)) << "another file's temporary";
  EXPECT_EQ(slurp(dir_ / "out.csv"), "new");
}

TEST_F(OutputTarget, SignalRemovesTheTemporaryAndKillsWithThatSignal) {
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) {
    SCOPED_TRACE(sig);
    const fs::path target = dir_ / ("sig" + std::to_string(sig) + ".txt");
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::signal(sig, SIG_DFL);
      io::install_interrupt_cleanup();
      io::AtomicFile file(target);
      file.stream() << "partial";
      file.stream().flush();
      // A named temporary as the registry knows them (the fallback without O_TMPFILE,
      // the moment inside commit(), gnuplot's scratch files).
      const fs::path named = io::temporary_path_for(target);
      std::ofstream(named) << "named";
      const io::TemporaryRegistration registered(named);
      ::raise(sig);
      ::_exit(0);  // not reached
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << status;
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_FALSE(fs::exists(target));
  }
  EXPECT_TRUE(entries(dir_).empty()) << "no temporary left";
}

// --- A run directory: data and truth as a pair ----------------------------------------

TimeSeries axis(const std::string& name, std::size_t n, double scale) {
  TimeSeries s;
  s.name = name;
  s.sample_interval_s = 0.01;
  for (std::size_t i = 0; i < n; ++i) s.values.push_back(scale * std::sin(0.1 * static_cast<double>(i)));
  return s;
}

gyronoise::simulator::Truth small_truth() {
  gyronoise::simulator::Truth t;
  t.scenario_name = "pair";
  t.generator_version = "test";
  t.sample_rate_hz = 100;
  t.duration_s = 1;
  t.flicker_method = "none";
  return t;
}

TEST_F(OutputTarget, RunDirectoryPairIsCheckedBySizeAndCrc) {
  for (const auto format : {io::RecordWriteFormat::csv, io::RecordWriteFormat::f64}) {
    const fs::path run = dir_ / (format == io::RecordWriteFormat::csv ? "csv" : "f64");
    fs::create_directory(run);
    std::ofstream(run / "notes.txt") << "the user's";
    const std::vector<TimeSeries> axes{axis("x", 100, 1e-3), axis("y", 100, 2e-3)};
    const io::RecordFiles record = io::write_run(run, axes, format, units::si_unit(units::Dimension::rate), small_truth());
    const io::TruthFile read = io::check_run_directory(run);
    ASSERT_TRUE(read.record);
    EXPECT_EQ(*read.record, record);
    for (const auto& f : record.files) {
      EXPECT_EQ(*f.size_bytes, fs::file_size(run / f.path));
      ASSERT_TRUE(f.crc32);
    }
    EXPECT_EQ(slurp(run / "notes.txt"), "the user's");
    // A data file from another run: refused, naming the file.
    const fs::path data = run / record.files.front().path;
    std::string bytes = slurp(data);
    bytes[bytes.size() / 2] ^= 1;
    std::ofstream(data, std::ios::binary | std::ios::trunc) << bytes;
    std::string message = error_of([&] { io::check_run_directory(run); });
    EXPECT_NE(message.find("CRC-32"), std::string::npos) << message;
    EXPECT_NE(message.find(data.string()), std::string::npos) << message;
    std::ofstream(data, std::ios::app) << "x";
    message = error_of([&] { io::check_run_directory(run); });
    EXPECT_NE(message.find("bytes"), std::string::npos) << message;
    fs::remove(run / "truth.json");
    message = error_of([&] { io::check_run_directory(run); });
    EXPECT_NE(message.find("incomplete"), std::string::npos) << message;
  }
}

TEST_F(OutputTarget, UnrepresentableRunIsRefusedBeforeAnyFileIsTouched) {
  const std::vector<TimeSeries> good{axis("x", 50, 1e-3)};
  const auto& rad_s = units::si_unit(units::Dimension::rate);
  io::write_run(dir_, good, io::RecordWriteFormat::csv, rad_s, small_truth());
  const std::string data_before = slurp(dir_ / "data.csv"), truth_before = slurp(dir_ / "truth.json");

  std::vector<TimeSeries> huge{axis("x", 50, 1e-3)};
  huge[0].values[7] = 1e306;  // finite in rad/s, infinite in deg/h
  gyronoise::simulator::Truth bad_truth = small_truth();
  bad_truth.axis_correlation = std::numeric_limits<double>::infinity();
  struct Case {
    const std::vector<TimeSeries>* axes;
    const units::Unit* unit;
    gyronoise::simulator::Truth truth;
    std::string named;
  };
  const std::vector<Case> cases{
      {&huge, &units::find_unit("deg/h", units::Dimension::rate), small_truth(), "sample 7"},
      {&good, &rad_s, bad_truth, "/axis_correlation"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.named);
    std::string message;
    try {
      io::write_run(dir_, *c.axes, io::RecordWriteFormat::csv, *c.unit, c.truth);
    } catch (const InputError& e) {
      message = e.what();
    }
    EXPECT_NE(message.find(c.named), std::string::npos) << message;
    EXPECT_EQ(slurp(dir_ / "data.csv"), data_before);
    EXPECT_EQ(slurp(dir_ / "truth.json"), truth_before);
    EXPECT_EQ(entries(dir_), (std::vector<std::string>{"data.csv", "truth.json"}));
  }
}

TEST_F(OutputTarget, TruthWithoutSizesOfAnOlderVersionStillReads) {
  io::write_run(dir_, std::vector<TimeSeries>{axis("x", 20, 1e-3)}, io::RecordWriteFormat::f64,
                units::si_unit(units::Dimension::rate), small_truth());
  io::TruthFile t = io::read_truth_json(dir_ / "truth.json");
  for (auto& f : t.record->files) {
    f.size_bytes.reset();
    f.crc32.reset();
  }
  io::write_truth_json(dir_ / "truth.json", t.truth, &*t.record);
  EXPECT_NO_THROW(io::check_run_directory(dir_));
  fs::remove(dir_ / "data.f64");
  EXPECT_NE(error_of([&] { io::check_run_directory(dir_); }).find("missing"), std::string::npos);
}

}  // namespace
