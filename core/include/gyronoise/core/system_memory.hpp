#pragma once
// The memory this process may still allocate, read from the system (not a data file):
// used before allocating a size that the input decides (a record, a scenario's run);
// and the advice given to the kernel about large buffers (the one home of madvise).
#include <cstddef>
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

/// The size of a transparent huge page on x86-64 and most arm64 kernels.
inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;

/// Asks the kernel to back the whole huge pages inside [data, data + bytes) (the range
/// rounded inwards to kHugePageBytes boundaries; nothing if none fits) with transparent
/// huge pages (Linux MADV_HUGEPAGE, for THP in "madvise" mode, the Debian default).
/// Call it before the pages are first touched. Why: a record-sized buffer touched in
/// 4 KiB pages takes a page fault per page, and on virtual machines one fault can cost
/// 10-15 us: ~0.2-0.35 s for the 80 MB of 10^7 samples, more than analysing them,
/// where 2 MiB pages take ~0.02 s (measured on the reference machine). Advice only:
/// a refusal, or a system without it, costs speed, never correctness, so it is ignored.
void advise_huge_pages(const void* data, std::size_t bytes) noexcept;

/// Tells the kernel that the mapped range [data, data + bytes) will be read once from
/// front to back (MADV_SEQUENTIAL: read ahead further, drop pages behind). data must
/// be page-aligned, as mmap returns it. Advice only, like advise_huge_pages.
void advise_sequential(const void* data, std::size_t bytes) noexcept;

}  // namespace gyronoise::system
