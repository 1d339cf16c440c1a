#pragma once
// An allocator for the large work buffers of the exact flicker path. A 10^7-sample
// record needs ~240 MB of FFT buffers; touched in 4 KiB pages that is ~60,000 page
// faults, which on the reference (virtualised) machine cost as much as the FFTs
// themselves. Buffers of 4 MiB or more are therefore aligned to 2 MiB and advised
// MADV_HUGEPAGE (Linux transparent huge pages in "madvise" mode, the Debian default):
// 512 times fewer faults. Smaller buffers, or systems without THP, behave as usual.
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#include "gyronoise/core/system_memory.hpp"

namespace gyronoise::simulator {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHugePage = system::kHugePageBytes;
  static constexpr std::size_t kThreshold = std::size_t{4} << 20;

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kThreshold) {
      void* p = ::operator new(bytes, std::align_val_t{alignof(T) > 16 ? alignof(T) : 16});
      return static_cast<T*>(p);
    }
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, rounded);
    if (!p) throw std::bad_alloc();
    system::advise_huge_pages(p, rounded);
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kThreshold)
      ::operator delete(p, std::align_val_t{alignof(T) > 16 ? alignof(T) : 16});
    else
      std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
};

/// A vector for record-sized buffers (huge-page backed when large).
template <class T>
using LargeBuffer = std::vector<T, HugePageAllocator<T>>;

}  // namespace gyronoise::simulator
