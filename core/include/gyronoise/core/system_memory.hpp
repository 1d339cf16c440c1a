#pragma once
// The memory this process may still allocate, read from the system (not a data file):
// used before allocating a size that the input decides (a record, a scenario's run).
#include <cstdint>
#include <string>

namespace gyronoise::system {

struct AvailableMemory {
  std::uint64_t bytes = UINT64_MAX;
  std::string limited_by;  ///< e.g. "MemAvailable in /proc/meminfo", "RLIMIT_AS (ulimit -v)"
};

/// What this process may still allocate: the smallest of MemAvailable (/proc/meminfo),
/// the room left under RLIMIT_AS and RLIMIT_DATA (the limit minus the current VmSize /
/// VmData), and under the memory.max of the process's cgroup and its ancestors
/// (cgroup v2; memory.limit_in_bytes on cgroup v1). Whatever cannot be read is skipped.
AvailableMemory available_memory();

}  // namespace gyronoise::system
