// End-to-end: outputs never destroy anything (docs/reliability.md, "Where each case is
// tested": the output rules and the two messages about outputs). One table over the sub-commands for each rule: output
// kinds (FIFO, device, symlink, directory, socket), checked writes to standard output
// and files, the quiet stop on a broken pipe, two outputs naming one file, validate's
// --out checked before the first trial, simulate's data and truth made visible
// together (also under SIGKILL at several points) and temporaries removed on signals.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "gyronoise/core/error.hpp"
#include "gyronoise/io/output_run.hpp"

#include "cli/cli_support.hpp"
#include "file_support.hpp"

namespace {

using gyronoise::test::entries;
using gyronoise::test::make_socket;

using gyronoise::test::CliRun;
using gyronoise::test::shell_quote;
using gyronoise::test::slurp;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

const fs::path kStatic = fs::path(GYRONOISE_SOURCE_DIR) / "scenarios" / "pid_davar_paper_static.yaml";

bool has_temporary(const fs::path& dir) {
  for (const auto& name : entries(dir))
    if (name.find(".gyronoise-tmp.") != std::string::npos) return true;
  return false;
}

/// The size of a file `pid` has open for writing in `dir` that has no name yet (an
/// O_TMPFILE, "/dir/#123 (deleted)" in /proc) or a named temporary's; -1 when none.
long long temporary_size(pid_t pid, const fs::path& dir) {
  std::error_code ec;
  const std::string prefix = dir.string() + "/";
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    const std::string target = fs::read_symlink(e.path(), ec).string();
    if (ec || target.rfind(prefix, 0) != 0) continue;
    const std::string name = target.substr(prefix.size());
    if (name.rfind('#', 0) == 0 || name.find(".gyronoise-tmp.") != std::string::npos) {
      struct stat st {};
      if (::stat(e.path().c_str(), &st) == 0) return st.st_size;
    }
  }
  return -1;
}

/// Starts the executable with `args`, stdout and stderr to the given descriptors (-1:
/// /dev/null), SIGPIPE as `sigpipe` (SIG_DFL or SIG_IGN, inherited through exec).
pid_t spawn(const std::vector<std::string>& args, int out_fd = -1, int err_fd = -1,
            void (*sigpipe)(int) = SIG_DFL, bool named_temporaries = false, const char* stop_at = nullptr) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  if (named_temporaries) ::setenv("GYRONOISE_NAMED_TEMPORARIES", "1", 1);
  if (stop_at != nullptr) ::setenv("GYRONOISE_STOP_AT", stop_at, 1);
  const int null_fd = ::open("/dev/null", O_WRONLY);
  ::dup2(out_fd >= 0 ? out_fd : null_fd, STDOUT_FILENO);
  ::dup2(err_fd >= 0 ? err_fd : null_fd, STDERR_FILENO);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::signal(sig, SIG_DFL);
  ::signal(SIGPIPE, sigpipe);
  std::vector<char*> argv{const_cast<char*>(GYRONOISE_CLI)};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(GYRONOISE_CLI, argv.data());
  ::_exit(127);
}

int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

/// Polls `ready` every millisecond for up to `limit`; true once it held.
bool wait_until(const std::function<bool()>& ready, std::chrono::milliseconds limit = 60000ms) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return false;
}

class OutputSafetyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    // Short (a socket path must fit in 108 bytes).
    dir_ = fs::temp_directory_path() /
           ("gn_os_" + std::to_string(::getpid()) + "_" +
            std::to_string(reinterpret_cast<std::uintptr_t>(this) % 100000));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  CliRun run(const std::string& args) const {
    return gyronoise::test::run_shell(shell_quote(GYRONOISE_CLI) + " " + args, dir_);
  }
  /// A small record made by simulate: dir_/rec/data.csv.
  std::string record() {
    const fs::path data = dir_ / "rec" / "data.csv";
    if (!fs::exists(data)) {
      const CliRun r = run("simulate " + shell_quote(kStatic.string()) + " --duration 30 --out " +
                           shell_quote((dir_ / "rec").string()));
      EXPECT_EQ(r.exit_code, 0) << r.err;
    }
    return shell_quote(data.string());
  }
  /// A good pair in dir_/o, its bytes kept for comparison.
  void make_previous_run() {
    const CliRun r = run("simulate " + shell_quote(kStatic.string()) + " --duration 5 --out " +
                         shell_quote((dir_ / "o").string()));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::ofstream(dir_ / "o" / "notes.txt") << "the user's own file";
    previous_data_ = slurp(dir_ / "o" / "data.csv");
    previous_truth_ = slurp(dir_ / "o" / "truth.json");
  }
  void expect_previous_run_intact() const {
    EXPECT_EQ(slurp(dir_ / "o" / "data.csv"), previous_data_);
    EXPECT_EQ(slurp(dir_ / "o" / "truth.json"), previous_truth_);
    EXPECT_EQ(slurp(dir_ / "o" / "notes.txt"), "the user's own file");
    EXPECT_FALSE(has_temporary(dir_ / "o"));
  }

  fs::path dir_;
  std::string previous_data_, previous_truth_;
};

/// The sub-command outputs one rule applies to: `{}` stands for the output path.
struct OutputOption {
  const char* name;
  std::string args;  // after the record
  const char* ext;
};
const std::vector<OutputOption> kOutputs{
    {"allan --out", "--out {}", ".txt"},
    {"allan --plot", "--plot {}", ".png"},
    {"fit --out", "--out {}", ".txt"},
    {"fit --kalibr", "--terms N,K --kalibr-allow-unresolved --kalibr {}", ".yaml"},  // K unresolved here
    {"fit --plot", "--plot {}", ".svg"},
};

std::string command_for(const OutputOption& o, const std::string& record, const fs::path& target) {
  std::string args = o.args;
  args.replace(args.find("{}"), 2, shell_quote(target.string()));
  return std::string(o.name).substr(0, std::string(o.name).find(' ')) + " " + record + " " + args;
}

TEST_F(OutputSafetyCli, FifoIsWrittenAsAStreamAndStaysAFifo) {
  const std::string rec = record();
  for (const auto& o : kOutputs) {
    SCOPED_TRACE(o.name);
    const fs::path fifo = dir_ / (std::string("pipe") + o.ext), got = dir_ / "got";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const CliRun r = gyronoise::test::run_shell(
        "cat " + shell_quote(fifo.string()) + " > " + shell_quote(got.string()) + " & " +
            shell_quote(GYRONOISE_CLI) + " " + command_for(o, rec, fifo) + "; s=$?; wait; exit $s",
        dir_);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_fifo(fifo));
    EXPECT_GT(fs::file_size(got), 20u);
    EXPECT_FALSE(has_temporary(dir_));
    fs::remove(fifo);
    fs::remove(got);
  }
}

TEST_F(OutputSafetyCli, DevNullStaysACharacterDevice) {
  const std::string rec = record();
  for (const auto& o : kOutputs) {
    SCOPED_TRACE(o.name);
    if (std::string(o.ext) != ".txt" && std::string(o.ext) != ".yaml") continue;  // /dev/null has no .png
    const CliRun r = run(command_for(o, rec, "/dev/null"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_character_file("/dev/null"));
  }
  // The same through a link named like a picture.
  fs::create_symlink("/dev/null", dir_ / "null.png");
  EXPECT_EQ(run("allan " + rec + " --plot " + shell_quote((dir_ / "null.png").string())).exit_code, 0);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "null.png"));
}

TEST_F(OutputSafetyCli, SymlinkStaysALinkAndItsTargetIsWritten) {
  const std::string rec = record();
  for (const auto& o : kOutputs) {
    SCOPED_TRACE(o.name);
    const fs::path target = dir_ / (std::string("real") + o.ext), link = dir_ / (std::string("link") + o.ext);
    std::ofstream(target) << "old";
    fs::create_symlink(target.filename(), link);
    const CliRun r = run(command_for(o, rec, link));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_NE(slurp(target), "old");
    EXPECT_GT(fs::file_size(target), 20u);
    EXPECT_FALSE(has_temporary(dir_));
    fs::remove(link);
    fs::remove(target);
  }
}

TEST_F(OutputSafetyCli, DirectoryAndSocketAreRefusedAndLeftAlone) {
  const std::string rec = record();
  for (const auto& o : kOutputs) {
    SCOPED_TRACE(o.name);
    const fs::path d = dir_ / (std::string("folder") + o.ext), sock = dir_ / (std::string("s") + o.ext);
    fs::create_directory(d);
    std::ofstream(d / "keep") << "mine";
    make_socket(sock);
    for (const auto& [path, what] : {std::pair{d, "is a directory"}, std::pair{sock, "is a socket"}}) {
      const CliRun r = run(command_for(o, rec, path));
      EXPECT_EQ(r.exit_code, 1) << r.err;
      EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(path.string()), std::string::npos) << r.err;
      EXPECT_TRUE(r.out.empty()) << "refused before the work: " << r.out;
    }
    EXPECT_EQ(slurp(d / "keep"), "mine");
    EXPECT_EQ(entries(d), (std::vector<std::string>{"keep"}));
    fs::remove_all(d);
    fs::remove(sock);
  }
}

TEST_F(OutputSafetyCli, SimulateChecksItsOutputsBeforeTheWork) {
  std::ofstream(dir_ / "file") << "mine";
  fs::create_directories(dir_ / "pic.png");
  fs::create_directories(dir_ / "run" / "truth.json");
  const std::string s = "simulate " + shell_quote(kStatic.string()) + " --duration 5 ";
  struct Case {
    std::string args;
    std::string what;
  };
  const std::vector<Case> cases{
      {"--out " + shell_quote((dir_ / "file").string()), "not a directory"},
      {"--out " + shell_quote((dir_ / "o").string()) + " --plot " + shell_quote((dir_ / "pic.png").string()),
       "is a directory"},
      {"--out " + shell_quote((dir_ / "run").string()), "is a directory"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const CliRun r = run(s + c.args);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(c.what), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_EQ(slurp(dir_ / "file"), "mine");
  EXPECT_FALSE(fs::exists(dir_ / "o" / "data.csv"));
  EXPECT_EQ(entries(dir_ / "run"), (std::vector<std::string>{"truth.json"})) << "no data without its truth";
}

TEST_F(OutputSafetyCli, FullStandardOutputOrFileIsAnErrorNamingIt) {
  const std::string rec = record();
  struct Case {
    std::string args;
    std::string message;
  };
  const std::string full = std::string(": ") + std::strerror(ENOSPC);
  const std::vector<Case> cases{
      {"allan " + rec + " > /dev/full", "gyronoise: error: standard output" + full},
      {"allan " + rec + " --output csv > /dev/full", "gyronoise: error: standard output" + full},
      {"fit " + rec + " --output json > /dev/full", "gyronoise: error: standard output" + full},
      {"fit " + rec + " > /dev/full", "gyronoise: error: standard output" + full},
      {"allan " + rec + " --out - > /dev/full", "gyronoise: error: standard output" + full},
      {"simulate " + shell_quote(kStatic.string()) + " --duration 2 --out " + shell_quote((dir_ / "s").string()) +
           " > /dev/full",
       "gyronoise: error: standard output" + full},
      {"allan --help > /dev/full", "gyronoise: error: standard output" + full},
      {"--version > /dev/full", "gyronoise: error: standard output" + full},
      {"allan " + rec + " >&-", std::string("gyronoise: error: standard output: ") + std::strerror(EBADF)},
      {"allan " + rec + " --out /dev/full", "gyronoise: error: /dev/full" + full},
      {"fit " + rec + " --terms N,K --kalibr-allow-unresolved --kalibr /dev/full", "gyronoise: error: /dev/full" + full},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    // In a subshell: run_shell's own redirection of stdout would otherwise win.
    const CliRun r = gyronoise::test::run_shell("(" + shell_quote(GYRONOISE_CLI) + " " + c.args + ")", dir_);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one message: " << r.err;
  }
}

TEST_F(OutputSafetyCli, BrokenPipeIsAQuietStop) {
  const std::string rec = record();
  const std::string data = (dir_ / "rec" / "data.csv").string();
  const std::vector<std::vector<std::string>> commands{
      {"allan", data},
      {"allan", data, "--output", "csv", "--taus", "all"},
      {"fit", data, "--output", "json"},
      {"fit", data, "--terms", "N,K", "--kalibr-allow-unresolved", "--kalibr", (dir_ / "k.yaml").string()},
  };
  for (auto sigpipe : {SIG_DFL, SIG_IGN}) {
    for (const auto& args : commands) {
      SCOPED_TRACE(args[0] + " " + args.back() + (sigpipe == SIG_IGN ? " (SIGPIPE ignored)" : ""));
      int fds[2];
      ASSERT_EQ(::pipe(fds), 0);
      ::close(fds[0]);  // the reader went away before the first byte
      const fs::path err = dir_ / "err.txt";
      const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      const int status = wait_for(spawn(args, fds[1], err_fd, sigpipe));
      ::close(fds[1]);
      ::close(err_fd);
      ASSERT_TRUE(WIFSIGNALED(status)) << "status " << status << ": " << slurp(err);
      EXPECT_EQ(WTERMSIG(status), SIGPIPE);
      EXPECT_EQ(slurp(err), "") << "no message";
      EXPECT_FALSE(has_temporary(dir_));
    }
  }
}

TEST_F(OutputSafetyCli, TwoOutputsNamingOneFileAreRefusedBeforeAnyWork) {
  // The record does not exist: only a check made before reading it can answer 2.
  const std::string missing = shell_quote((dir_ / "missing.csv").string());
  const std::string x = shell_quote((dir_ / "X").string());
  fs::create_symlink(dir_ / "X", dir_ / "link");
  std::ofstream(dir_ / "pic.png") << "old picture";
  fs::create_hard_link(dir_ / "pic.png", dir_ / "hard.png");
  const std::string cd = "cd " + shell_quote(dir_.string()) + " && " + shell_quote(GYRONOISE_CLI) + " ";
  const std::vector<std::string> commands{
      "fit " + missing + " --out " + x + " --kalibr " + x,
      "fit " + missing + " --out X --kalibr ./X",
      "fit " + missing + " --out link --kalibr X",
      "fit " + missing + " --out pic.png --plot hard.png",
      "fit " + missing + " --kalibr sub/../X --out X",
      "allan " + missing + " --out pic.png --plot ./pic.png",
  };
  fs::create_directory(dir_ / "sub");
  for (const auto& c : commands) {
    SCOPED_TRACE(c);
    const CliRun r = gyronoise::test::run_shell(cd + c, dir_);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("name the same file"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "X"));
    EXPECT_EQ(slurp(dir_ / "pic.png"), "old picture");
  }
}

TEST_F(OutputSafetyCli, ValidateOutIntoAFileIsRefusedBeforeTheFirstTrial) {
  std::ofstream(dir_ / "file") << "mine";
  fs::create_directories(dir_ / "d" / "results.json");
  struct Case {
    fs::path out;
    std::string what;
  };
  for (const auto& c : {Case{dir_ / "file", "not a directory"}, Case{dir_ / "d", "is a directory"}}) {
    SCOPED_TRACE(c.out.string());
    // Refused before the first of 10^5 trials (else ctest's TIMEOUT, tests/CMakeLists.txt).
    const CliRun r = run("validate " + shell_quote(kStatic.string()) + " --trials 100000 --no-progress --out " +
                         shell_quote(c.out.string()));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(c.what), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_EQ(slurp(dir_ / "file"), "mine");
}

TEST_F(OutputSafetyCli, SimulateOfUnrepresentableValuesKeepsThePreviousRun) {
  make_previous_run();
  const fs::path yaml = dir_ / "huge.yaml";
  std::ofstream(yaml) << "name: huge\nsample_rate_hz: 100\nduration_s: 5\nseed: 1\naxes:\n"
                         "  - name: x\n    noise:\n      B: 1e300 deg/h\n";
  for (const char* extra : {"", " --units deg/h", " --format f64"}) {
    SCOPED_TRACE(extra);
    const CliRun r = run("simulate " + shell_quote(yaml.string()) + " --out " + shell_quote((dir_ / "o").string()) + extra);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    expect_previous_run_intact();
  }
  EXPECT_NO_THROW(gyronoise::io::check_run_directory(dir_ / "o"));
}

// A record long enough that a signal lands while it is being written: 2e6 samples
// (about 60 MB of CSV): long enough for that, and short enough for a test.
const std::vector<std::string> kBigRun(const fs::path& out) {
  return {"simulate", kStatic.string(), "--duration", "20000", "--out", out.string()};
}

TEST_F(OutputSafetyCli, SignalDuringSimulateRemovesTheTemporariesAndKeepsThePreviousRun) {
  make_previous_run();
  // Unnamed (O_TMPFILE) temporaries, and the named ones of the fallback, which the
  // signal handler must remove.
  for (const bool named : {false, true}) {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      SCOPED_TRACE(std::string(strsignal(sig)) + (named ? ", named temporaries" : ""));
      const pid_t child = spawn(kBigRun(dir_ / "o"), -1, -1, SIG_DFL, named);
      if (named) ASSERT_TRUE(wait_until([&] { return has_temporary(dir_ / "o"); }));
      ASSERT_TRUE(wait_until([&] { return temporary_size(child, dir_ / "o") > 0; })) << "no temporary was written";
      ::kill(child, sig);
      const int status = wait_for(child);
      ASSERT_TRUE(WIFSIGNALED(status)) << status;
      EXPECT_EQ(WTERMSIG(status), sig);
      expect_previous_run_intact();
    }
  }
}

TEST_F(OutputSafetyCli, SigkillAtAnyPointNeverPairsNewDataWithOldTruth) {
  make_previous_run();
  const fs::path o = dir_ / "o";
  pid_t child = -1;
  // Kill points: at fixed times (while generating), as soon as the temporary exists,
  // part-way through it, and when the old truth.json has gone (between the renames).
  const auto after = [](std::chrono::milliseconds delay) {
    return [end = std::chrono::steady_clock::now() + delay] { return std::chrono::steady_clock::now() >= end; };
  };
  const std::vector<std::pair<std::string, std::function<std::function<bool()>()>>> points{
      {"after 0.3 s", [&] { return after(300ms); }},
      {"temporary created", [&] { return [&] { return temporary_size(child, o) >= 0; }; }},
      {"10 MB written", [&] { return [&] { return temporary_size(child, o) > 10'000'000; }; }},
  };
  // Inside the renames, where polling cannot catch the microseconds: the run stops
  // itself there (GYRONOISE_STOP_AT, io/src/output_run.cpp) and is killed stopped.
  const std::vector<std::string> steps{"old-truth-removed", "data-renamed"};
  int saw_incomplete = 0;
  for (const bool named : {false, true}) {
    for (const auto& [name, make_condition] : points) {
      SCOPED_TRACE(name + (named ? ", named temporaries" : ""));
      // A complete pair before each kill; its run also removes the stale temporary
      // the previous kill left.
      make_previous_run();
      EXPECT_FALSE(has_temporary(o)) << "the stale temporary of the last kill was removed";
      const auto condition = make_condition();
      child = spawn(kBigRun(o), -1, -1, SIG_DFL, named);
      EXPECT_TRUE(wait_until(condition)) << "the kill point never came";
      ::kill(child, SIGKILL);
      wait_for(child);
      if (fs::exists(o / "truth.json")) {
        EXPECT_NO_THROW(gyronoise::io::check_run_directory(o)) << "a truth.json always matches its data";
      } else {
        ++saw_incomplete;
        EXPECT_THROW(gyronoise::io::check_run_directory(o), gyronoise::InputError);
      }
      if (name == "10 MB written") {
        EXPECT_EQ(has_temporary(o), named) << "only a named temporary survives SIGKILL";
      }
      EXPECT_EQ(slurp(o / "notes.txt"), "the user's own file");
    }
    for (const std::string& step : steps) {
      SCOPED_TRACE(step + (named ? ", named temporaries" : ""));
      make_previous_run();
      child = spawn(kBigRun(o), -1, -1, SIG_DFL, named, step.c_str());
      int status = 0;
      ASSERT_EQ(::waitpid(child, &status, WUNTRACED), child);
      ASSERT_TRUE(WIFSTOPPED(status)) << "the run did not reach " << step;
      ::kill(child, SIGKILL);
      wait_for(child);
      ++saw_incomplete;
      EXPECT_FALSE(fs::exists(o / "truth.json")) << "between the renames there is no truth.json";
      EXPECT_THROW(gyronoise::io::check_run_directory(o), gyronoise::InputError);
      EXPECT_EQ(slurp(o / "notes.txt"), "the user's own file");
    }
  }
  // The next run finds any stale temporary of the killed ones (a named one: without
  // O_TMPFILE, or killed inside a commit) and removes it.
  const CliRun r = run("simulate " + shell_quote(kStatic.string()) + " --duration 5 --out " + shell_quote(o.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(has_temporary(o)) << ::testing::PrintToString(entries(o));
  EXPECT_EQ(entries(o), (std::vector<std::string>{"data.csv", "notes.txt", "truth.json"}));
  EXPECT_NO_THROW(gyronoise::io::check_run_directory(o));
  RecordProperty("kills_between_renames", saw_incomplete);
}

}  // namespace
