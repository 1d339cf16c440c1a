// End-to-end: `gyronoise simulate` of records generated in blocks and written to disk
// as they are generated (cli/cmd_simulate.cpp, io::write_run over io::RecordBlocks):
// the same bytes as a record held whole, a record several times larger than the
// address space the process may use, the exact flicker's refusal, a signal part-way,
// --plot refused, and the disk space checked before the work.
// GYRONOISE_SIMULATE_BLOCK_SAMPLES=N forces the block path (tests only).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/cli_support.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/io/output_run.hpp"
#include "file_support.hpp"

namespace {

using gyronoise::test::entries;

namespace fs = std::filesystem;
using gyronoise::test::CliRun;
using gyronoise::test::shell_quote;
using gyronoise::test::slurp;

const fs::path kScenarios = fs::path(GYRONOISE_SOURCE_DIR) / "scenarios";

/// A one-axis scenario: `rate` Hz for `duration` s, white rate noise and flicker.
std::string scenario_text(const std::string& rate, const std::string& duration, const std::string& flicker) {
  return "name: big\nsample_rate_hz: " + rate + "\nduration_s: " + duration + "\nseed: 7\nflicker: " + flicker +
         "\naxes:\n  - name: x\n    noise: {N: 1 deg/sqrt(h), B: 10 deg/h}\n";
}

class SimulateStreamingCli : public gyronoise::test::ScratchDirTest {
 protected:
  /// Runs the executable from the scratch directory; `env` is put before it (VAR=value),
  /// `limit_kib` > 0 runs it under ulimit -v.
  CliRun run(const std::string& args, const std::string& env = "", long limit_kib = 0) {
    const std::string limit = limit_kib > 0 ? gyronoise::test::address_space_limit(limit_kib) : "";
    return gyronoise::test::run_shell(
        "cd " + shell_quote(dir_.string()) + " && " + limit + env + " " + shell_quote(GYRONOISE_CLI) + " " + args, dir_);
  }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  /// Every file of two run directories, byte for byte.
  void expect_same_run(const fs::path& a, const fs::path& b) {
    ASSERT_EQ(entries(a), entries(b));
    for (const auto& name : entries(a)) EXPECT_TRUE(slurp(a / name) == slurp(b / name)) << name << " differs";
  }
};

struct StreamCase {
  const char* scenario;  ///< in scenarios/
  const char* extra;     ///< more options
  const char* block;     ///< GYRONOISE_SIMULATE_BLOCK_SAMPLES
};

class SimulateStreamingSameBytes : public SimulateStreamingCli, public ::testing::WithParamInterface<StreamCase> {};

TEST_P(SimulateStreamingSameBytes, AsTheWholeRecord) {
  const StreamCase& c = GetParam();
  const std::string scenario = shell_quote((kScenarios / c.scenario).string());
  const CliRun whole = run("simulate " + scenario + " --out whole " + c.extra);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_EQ(whole.out.find("in blocks"), std::string::npos) << whole.out;
  const CliRun blocks = run("simulate " + scenario + " --out blocks " + c.extra,
                            std::string("GYRONOISE_SIMULATE_BLOCK_SAMPLES=") + c.block);
  ASSERT_EQ(blocks.exit_code, 0) << blocks.err;
  EXPECT_NE(blocks.out.find(std::string("in blocks of ") + c.block + " samples"), std::string::npos) << blocks.out;
  expect_same_run(dir_ / "whole", dir_ / "blocks");
  EXPECT_NO_THROW(gyronoise::io::check_run_directory(dir_ / "blocks"));
}

// Bursts, steps, several and correlated axes, quantizer, ramp, exact and streaming
// flicker; block sizes that do not divide the record, of 1 sample, and larger than it.
INSTANTIATE_TEST_SUITE_P(
    Scenarios, SimulateStreamingSameBytes,
    ::testing::Values(StreamCase{"pid_davar_paper_static.yaml", "--duration 30", "777"},
                      StreamCase{"pid_davar_paper_static.yaml", "--duration 3 --format f64", "1"},
                      StreamCase{"pid_davar_paper_static.yaml", "--duration 30 --units deg/h", "100000"},
                      StreamCase{"pid_davar_paper_vibration.yaml", "--format f64", "4099"},
                      StreamCase{"three_axis.yaml", "", "4099"},
                      StreamCase{"three_axis.yaml", "--format f64 --threads 2", "1000"},
                      StreamCase{"consumer_mems.yaml", "--duration 60 --threads 2", "333"},
                      StreamCase{"quantization_dominated.yaml", "--duration 60", "4096"},
                      StreamCase{"rate_ramp.yaml", "--duration 60 --format f64", "999"},
                      StreamCase{"tactical_grade.yaml", "--duration 60", "5000"}));

// 2e7 samples of f64 (160 MB) with streaming flicker under an address-space limit of
// 100 MB. Measured: the executable starts in 40 MB (ulimit -v 40000 runs a 1000-sample
// scenario, 20000 does not load libc); this run peaks at 11 MB resident, 1.7 s.
TEST_F(SimulateStreamingCli, ARecordLargerThanTheAddressSpaceLimitIsWrittenInBlocks) {
  GYRONOISE_SKIP_WITHOUT_ADDRESS_SPACE_LIMIT();
  write("big.yaml", scenario_text("1000", "20000", "streaming"));
  const CliRun r = run("simulate big.yaml --format f64 --out o", "", 100000);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("the whole record does not fit in memory"), std::string::npos) << r.out;
  EXPECT_EQ(fs::file_size(dir_ / "o" / "data.f64"), 160'000'000u);
  EXPECT_NO_THROW(gyronoise::io::check_run_directory(dir_ / "o"));  // size and CRC-32 as truth.json records
  EXPECT_EQ(entries(dir_ / "o"), (std::vector<std::string>{"data.f64", "truth.json"}));
  // The same bytes as the record held whole (no limit).
  const CliRun whole = run("simulate big.yaml --format f64 --out w");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_EQ(whole.out.find("in blocks"), std::string::npos) << whole.out;
  expect_same_run(dir_ / "o", dir_ / "w");
}

// CSV of three axes, 2e6 samples each (48 MB as doubles, ~150 MB of text), under 60 MB.
TEST_F(SimulateStreamingCli, ACsvRecordLargerThanTheLimitIsWrittenInBlocks) {
  GYRONOISE_SKIP_WITHOUT_ADDRESS_SPACE_LIMIT();
  const std::string args = "simulate " + shell_quote((kScenarios / "three_axis.yaml").string()) + " --duration 20000";
  const CliRun r = run(args + " --out o", "", 60000);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("the whole record does not fit in memory"), std::string::npos) << r.out;
  const CliRun whole = run(args + " --out w");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  expect_same_run(dir_ / "o", dir_ / "w");
}

// Exact flicker needs each axis's whole 1/f sequence: refused, the generator and the
// key that would allow it named, nothing written.
TEST_F(SimulateStreamingCli, ExactFlickerTooLargeIsRefusedNamingTheGenerator) {
  GYRONOISE_SKIP_WITHOUT_ADDRESS_SPACE_LIMIT();
  write("big.yaml", scenario_text("1000", "20000", "exact"));
  const CliRun r = run("simulate big.yaml --format f64 --out o", "", 100000);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  for (const char* part : {"big.yaml:3", "'duration_s'", "20000000 samples", "bytes", "available", "RLIMIT_AS",
                           "flicker: exact", "flicker: streaming", "in blocks"})
    EXPECT_NE(r.err.find(part), std::string::npos) << part << " in: " << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(SimulateStreamingCli, PlotOfARecordInBlocksIsRefusedBeforeTheWork) {
  GYRONOISE_SKIP_WITHOUT_ADDRESS_SPACE_LIMIT();
  write("big.yaml", scenario_text("1000", "20000", "streaming"));
  for (const std::string& env : {std::string(), std::string("GYRONOISE_SIMULATE_BLOCK_SAMPLES=100")}) {
    SCOPED_TRACE(env);
    const CliRun r = run("simulate big.yaml --format f64 --out o --plot p.png", env, 100000);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("--plot"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "o"));
    EXPECT_FALSE(fs::exists(dir_ / "p.png"));
  }
}

TEST_F(SimulateStreamingCli, ABadBlockSizeInTheEnvironmentIsNamed) {
  write("s.yaml", scenario_text("100", "10", "streaming"));
  for (const char* value : {"0", "-5", "12x", "99999999999999"}) {
    const CliRun r = run("simulate s.yaml --out o", std::string("GYRONOISE_SIMULATE_BLOCK_SAMPLES=") + value);
    EXPECT_EQ(r.exit_code, 1) << value << ": " << r.err;
    EXPECT_NE(r.err.find("GYRONOISE_SIMULATE_BLOCK_SAMPLES"), std::string::npos) << r.err;
  }
}

// A signal while blocks are being written: the temporaries go, the previous run stays
// (both kinds of temporary: O_TMPFILE, and the named fallback). SIGKILL cannot be
// caught: an O_TMPFILE leaves nothing, a named temporary stays until the next run into
// the same place removes it. Blocks of one sample make the run slow enough (minutes)
// that the signal lands while it writes.
TEST_F(SimulateStreamingCli, ASignalPartWayLeavesNoTemporaryAndThePreviousRun) {
  write("small.yaml", scenario_text("100", "10", "streaming"));
  write("big.yaml", scenario_text("1000", "100000", "streaming"));
  ASSERT_EQ(run("simulate small.yaml --format f64 --out o").exit_code, 0);
  const std::string data = slurp(dir_ / "o" / "data.f64"), truth = slurp(dir_ / "o" / "truth.json");
  const std::vector<std::string> pair{"data.f64", "truth.json"};
  struct Signal {
    const char* name;
    const char* status;  ///< as the shell reports it: 128 + the signal's number
  };
  for (const char* named : {"0", "1"}) {
    for (const Signal sig : {Signal{"TERM", "143"}, Signal{"HUP", "129"}, Signal{"KILL", "137"}}) {
      SCOPED_TRACE(std::string("SIG") + sig.name + ", GYRONOISE_NAMED_TEMPORARIES=" + named);
      // Waits until the process has a temporary open in o (named, or an O_TMPFILE shown
      // as "o/#<inode> (deleted)" in /proc), then signals it; prints its status.
      const std::string o = (dir_ / "o").string();
      const CliRun r = gyronoise::test::run_shell(
          "cd " + shell_quote(dir_.string()) + " && (GYRONOISE_NAMED_TEMPORARIES=" + named +
              " GYRONOISE_SIMULATE_BLOCK_SAMPLES=1 exec " + shell_quote(GYRONOISE_CLI) +
              " simulate big.yaml --format f64 --out o) & pid=$!; i=0; "
              "until ls -l /proc/$pid/fd 2>/dev/null | grep -qE " +
              shell_quote(o + "/(#|\\.data\\.f64\\.gyronoise-tmp)") +
              "; do i=$((i+1)); [ $i -gt 3000 ] && break; sleep 0.01; done; sleep 0.2; kill -" + sig.name +
              " $pid; wait $pid; echo status=$?",
          dir_);
      EXPECT_NE(r.out.find(std::string("status=") + sig.status), std::string::npos) << r.out << r.err;
      std::vector<std::string> left = entries(dir_ / "o");
      if (std::string(sig.name) == "KILL" && std::string(named) == "1") {
        ASSERT_EQ(left.size(), 3u) << "the named temporary a SIGKILL leaves";
        EXPECT_NE(left.front().find(".gyronoise-tmp."), std::string::npos) << left.front();
        ASSERT_EQ(run("simulate small.yaml --format f64 --out o").exit_code, 0);  // removes it
        left = entries(dir_ / "o");
      }
      EXPECT_EQ(left, pair);
      EXPECT_TRUE(slurp(dir_ / "o" / "data.f64") == data);
      EXPECT_EQ(slurp(dir_ / "o" / "truth.json"), truth);
    }
  }
  EXPECT_NO_THROW(gyronoise::io::check_run_directory(dir_ / "o"));
}

// The disk space is checked before the work: a record whose data would take twice
// the free space of the scratch directory's file system (measured now) is refused,
// naming the bytes needed and free, and nothing is written. (A small file system, a
// tmpfs, cannot be mounted here; the real free space of the one the tests use serves.)
TEST_F(SimulateStreamingCli, ARecordLargerThanTheFreeDiskSpaceIsRefusedUpFront) {
  const auto free_bytes = static_cast<double>(fs::space(dir_).available);
  const double duration = 2.0 * free_bytes / 8.0 / 1e6 + 1.0;  // f64 at 1 MHz: 8 bytes a sample
  ASSERT_LE(duration, 1e9) << "more free space than a scenario can fill";
  char text[64];
  std::snprintf(text, sizeof text, "%.0f", duration);
  write("big.yaml", scenario_text("1e6", text, "streaming"));
  for (const char* format : {"f64", "csv"}) {
    SCOPED_TRACE(format);
    const CliRun r = run(std::string("simulate big.yaml --out o --format ") + format, "", 4000000);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    for (const char* part : {"big.yaml:3", "'duration_s'", "samples per axis", "bytes free", "--out"})
      EXPECT_NE(r.err.find(part), std::string::npos) << part << " in: " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "o"));
  }
}

}  // namespace
