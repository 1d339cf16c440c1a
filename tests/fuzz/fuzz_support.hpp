#pragma once
// What the fuzz targets count as a defect, in one place (tests/fuzz/README.md):
//  * a reader refusing its input with gyronoise::InputError is correct (the CLI: exit 1),
//    and so is a UsageError for an option value (--rate, --duration) out of its range (exit 2);
//  * any other exception escapes LLVMFuzzerTestOneInput; std::terminate then aborts and
//    libFuzzer saves the input as a crash (the CLI would exit 3, "internal error");
//  * sanitizer reports (memory errors, leaks, undefined behaviour) and allocations beyond
//    -rss_limit_mb / -malloc_limit_mb are crashes too (libFuzzer, ASan, UBSan);
//  * an accepted input whose result breaks what the reader's header promises (e.g. "the
//    result never holds a NaN") aborts through require().
// With GYRONOISE_FUZZ_MAX_MESSAGE=<n> in the environment, an InputError message longer
// than n characters is a defect as well (the project's rule: a quoted value is cut to a
// readable length, never a whole file). Off by default; tests/fuzz/messages/ is replayed
// with it set (see the README).
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "gyronoise/core/error.hpp"
#include "gyronoise/io/record_reader.hpp"

namespace gyronoise::fuzz {

/// Aborts, naming the promise an accepted input broke; libFuzzer saves the input.
inline void require(bool ok, const char* promise) {
  if (ok) return;
  std::fprintf(stderr, "fuzz: the reader accepted the input but broke its promise: %s\n", promise);
  std::abort();
}

/// What every record reader promises of a record it accepts (record_reader.hpp).
inline void check_record(const io::Record& record) {
  const auto& s = record.series;
  require(std::isfinite(s.sample_interval_s) && s.sample_interval_s > 0.0, "sample interval finite and > 0");
  for (const double v : s.values) require(std::isfinite(v), "the result never holds a NaN or an infinity");
}

inline std::size_t max_message_length() {
  static const std::size_t limit = [] {
    const char* text = std::getenv("GYRONOISE_FUZZ_MAX_MESSAGE");
    return text ? std::strtoull(text, nullptr, 10) : std::size_t{0};
  }();
  return limit;
}

/// Aborts when a refusal's message is longer than GYRONOISE_FUZZ_MAX_MESSAGE.
inline void check_message_length(const std::exception& e) {
  const std::size_t limit = max_message_length();
  if (limit != 0 && std::string_view(e.what()).size() > limit) {
    std::fprintf(stderr, "fuzz: message of %zu characters (limit %zu): %.300s...\n",
                 std::string_view(e.what()).size(), limit, e.what());
    std::abort();
  }
}

/// Runs one reader call; an InputError (exit 1) or, for an option value the fuzzer
/// chose that breaks its option's rule, a UsageError (exit 2) is its correct refusal;
/// anything else escapes.
template <class Read>
void read_or_refuse(Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    check_message_length(e);
  } catch (const UsageError& e) {
    check_message_length(e);
  }
}

/// The fuzzer's bytes split into the option byte (the first) and the content (the rest).
struct Input {
  std::uint8_t options = 0;
  std::string_view content;
};
inline bool split_input(const std::uint8_t* data, std::size_t size, Input& input) {
  if (size == 0) return false;
  input.options = data[0];
  input.content = std::string_view(reinterpret_cast<const char*>(data + 1), size - 1);
  return true;
}

/// A directory of this process for readers reached through a file, removed at exit.
class ScratchDir {
 public:
  ScratchDir()
      : path_(std::filesystem::temp_directory_path() /
              ("gyronoise-fuzz-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }

  /// Writes `bytes` to the file `name` in the directory and returns its path.
  std::filesystem::path write(const std::string& name, std::string_view bytes) const {
    const auto file = path_ / name;
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    require(static_cast<bool>(out), "fuzz harness: cannot write its scratch file");
    return file;
  }

 private:
  std::filesystem::path path_;
};

inline const ScratchDir& scratch_dir() {
  static const ScratchDir dir;
  return dir;
}

}  // namespace gyronoise::fuzz
