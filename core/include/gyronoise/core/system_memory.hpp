#pragma once
// The memory this process may still allocate, read from the system (not a data file):
// used before allocating a size that the input decides (a record, a scenario's run);
// and the advice given to the kernel about large buffers (the one home of madvise).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <new>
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

/// An allocator for arrays of megabytes written once: an allocation of at least one huge
/// page is aligned to kHugePageBytes and rounded up to whole huge pages, so that
/// advise_huge_pages covers all of it (std::vector's own buffers are not aligned, and
/// their edges stay in 4 KiB pages); smaller ones come from operator new. Its elements
/// are default-initialised (resize() leaves a double unwritten, without the memset that
/// would touch every page twice): the owner writes each before it is read.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > std::numeric_limits<std::size_t>::max() / sizeof(T) - kHugePageBytes) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePageBytes) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
    void* p = std::aligned_alloc(kHugePageBytes, rounded);
    if (p == nullptr) throw std::bad_alloc();
    advise_huge_pages(p, rounded);
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugePageBytes)
      ::operator delete(p);
    else
      std::free(p);
  }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialised: see above
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(static_cast<Args&&>(args)...);
  }
  friend bool operator==(const HugePageAllocator&, const HugePageAllocator&) noexcept { return true; }
};

}  // namespace gyronoise::system
