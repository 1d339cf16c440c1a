#pragma once
// Shared by the end-to-end tests of the gyronoise executable: running it through the
// shell and reading back what it wrote.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "file_support.hpp"

namespace gyronoise::test {

/// What one run of the executable produced.
struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// True in a build with AddressSanitizer, whose shadow memory reserves terabytes of
/// address space: `ulimit -v` cannot apply to the executable there.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif

/// "ulimit -v KIB && " for a shell command line, or nothing under AddressSanitizer (where
/// the limit serves only as a safety net, the memory checks by MemAvailable still hold).
inline std::string address_space_limit(long kib) {
  return kAddressSanitizer ? std::string() : "ulimit -v " + std::to_string(kib) + " && ";
}

/// Skips a test whose subject is the behaviour under an address-space limit.
#define GYRONOISE_SKIP_WITHOUT_ADDRESS_SPACE_LIMIT()                                      \
  do {                                                                                 \
    if (::gyronoise::test::kAddressSanitizer)                                          \
      GTEST_SKIP() << "ulimit -v cannot apply under AddressSanitizer (shadow memory)"; \
  } while (false)

/// Single-quotes a word for /bin/sh.
inline std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// Runs `command` (shell words, quoted where needed; it may start with a pipe or set
/// variables) through /bin/sh, its stdout and stderr captured through two files in
/// `dir`, which are removed again.
inline CliRun run_shell(const std::string& command, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = command + " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

/// A fresh, empty directory <tmp>/gyronoise_<suite>_<name>_<pid> for one test's files.
inline std::filesystem::path fresh_scratch(const std::string& suite, const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("gyronoise_" + suite + "_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A fixture with a fresh scratch directory per test (dir_), removed afterwards.
class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() / ("gyronoise_" + std::string(info->test_suite_name()) + "_" +
                                                     std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path dir_;
};

}  // namespace gyronoise::test
