#include "gyronoise/core/system_memory.hpp"

#include <sys/mman.h>
#include <sys/resource.h>

#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>

#include "gyronoise/core/text.hpp"

namespace gyronoise::system {
namespace {

/// The first number after `key` in a "Key:   123 kB" file, in bytes; nullopt if absent.
std::optional<std::uint64_t> kib_field(const char* path, std::string_view key) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.compare(0, key.size(), key) != 0 || line.size() <= key.size() || line[key.size()] != ':') continue;
    std::istringstream value(line.substr(key.size() + 1));
    std::uint64_t kib = 0;
    if (value >> kib) return kib * 1024;
  }
  return std::nullopt;
}


/// A file holding one number ("max" or unreadable: nullopt).
std::optional<std::uint64_t> number_file(const std::string& path) {
  std::ifstream in(path);
  std::uint64_t v = 0;
  if (in >> v) return v;
  return std::nullopt;
}


void take(AvailableMemory& out, std::uint64_t bytes, std::string what) {
  if (bytes < out.bytes) out = {bytes, std::move(what)};
}


void rlimit_room(AvailableMemory& out, int resource, std::string_view status_key, const char* name) {
  rlimit limit{};
  if (::getrlimit(resource, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return;
  const std::uint64_t used = kib_field("/proc/self/status", status_key).value_or(0);
  const std::uint64_t max = limit.rlim_cur;
  take(out, max > used ? max - used : 0, std::string(name) + " (" + text::bytes(max) + ", of which " + text::bytes(used) +
                                             " in use)");
}


/// The room under the memory limits of the process's cgroup and of its ancestors.
void cgroup_room(AvailableMemory& out) {
  std::ifstream in("/proc/self/cgroup");
  for (std::string line; std::getline(in, line);) {
    const auto first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    std::string path = line.substr(second + 1);
    const bool v2 = line.compare(0, first, "0") == 0 && controllers.empty();
    const bool v1 = controllers.find("memory") != std::string::npos;
    if (!v2 && !v1) continue;
    const std::string root = v2 ? "/sys/fs/cgroup" : "/sys/fs/cgroup/memory";
    const char* max_file = v2 ? "/memory.max" : "/memory.limit_in_bytes";
    const char* current_file = v2 ? "/memory.current" : "/memory.usage_in_bytes";
    for (;;) {  // the cgroup, then each ancestor: any of them may hold the limit
      const std::string dir = root + (path == "/" ? "" : path);
      const auto max = number_file(dir + max_file);
      if (max && *max < (std::uint64_t{1} << 62)) {
        const std::uint64_t current = number_file(dir + current_file).value_or(0);
        take(out, *max > current ? *max - current : 0,
             "the cgroup's memory limit (" + dir + max_file + " = " + text::bytes(*max) + ")");
      }
      if (path.empty() || path == "/") break;
      const auto slash = path.rfind('/');
      path = slash == 0 || slash == std::string::npos ? "/" : path.substr(0, slash);
    }
  }
}

}  // namespace

AvailableMemory available_memory() {
  AvailableMemory out;
  if (const auto bytes = kib_field("/proc/meminfo", "MemAvailable")) take(out, *bytes, "MemAvailable in /proc/meminfo");
  rlimit_room(out, RLIMIT_AS, "VmSize", "RLIMIT_AS (ulimit -v)");
  rlimit_room(out, RLIMIT_DATA, "VmData", "RLIMIT_DATA (ulimit -d)");
  cgroup_room(out);
  return out;
}

void advise_huge_pages(const void* data, std::size_t bytes) noexcept {
#if defined(MADV_HUGEPAGE)
  const auto begin = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t first = (begin + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
  const std::uintptr_t last = (begin + bytes) / kHugePageBytes * kHugePageBytes;
  if (last > first) ::madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
  (void)data, (void)bytes;
#endif
}

void advise_sequential(const void* data, std::size_t bytes) noexcept {
  if (bytes > 0) ::madvise(const_cast<void*>(data), bytes, MADV_SEQUENTIAL);
}

}  // namespace gyronoise::system
