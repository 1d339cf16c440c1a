// The kernel advice on large buffers (core/system_memory.hpp): what reaches the kernel is
// read back from /proc/self/smaps, whose VmFlags list "hg" for MADV_HUGEPAGE and "sr"
// for MADV_SEQUENTIAL on each mapping. Skipped where the kernel has no transparent huge
// pages or no smaps (the advice is then a no-op by design).
#include <gtest/gtest.h>

#include <sys/mman.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gyronoise/core/system_memory.hpp"

namespace sys = gyronoise::system;

namespace {

struct Mapping {
  std::uintptr_t begin = 0, end = 0;
  std::string flags;  ///< the VmFlags line, e.g. "rd wr mr mw me ac hg"
};

/// The mappings of this process that overlap [begin, end), with their flags.
std::vector<Mapping> mappings_within(std::uintptr_t begin, std::uintptr_t end) {
  std::ifstream smaps("/proc/self/smaps");
  std::vector<Mapping> out;
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = lo < end && hi > begin;
      if (inside) out.push_back({lo, hi, ""});
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      out.back().flags = line.substr(8) + " ";
    }
  }
  return out;
}

bool has_flag(const Mapping& m, const std::string& flag) {
  return m.flags.find(" " + flag + " ") != std::string::npos;
}

/// An anonymous private mapping of `bytes` whose start is a huge-page boundary.
class AlignedMapping {
 public:
  explicit AlignedMapping(std::size_t bytes) : size_(bytes + sys::kHugePageBytes) {
    raw_ = ::mmap(nullptr, size_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw_ == MAP_FAILED) raw_ = nullptr;
    const auto p = reinterpret_cast<std::uintptr_t>(raw_);
    begin_ = (p + sys::kHugePageBytes - 1) / sys::kHugePageBytes * sys::kHugePageBytes;
  }
  ~AlignedMapping() {
    if (raw_) ::munmap(raw_, size_);
  }
  AlignedMapping(const AlignedMapping&) = delete;
  AlignedMapping& operator=(const AlignedMapping&) = delete;
  bool ok() const { return raw_ != nullptr; }
  std::uintptr_t begin() const { return begin_; }
  void* at(std::size_t offset) const { return reinterpret_cast<void*>(begin_ + offset); }

 private:
  std::size_t size_;
  void* raw_ = nullptr;
  std::uintptr_t begin_ = 0;
};

bool kernel_has_thp() {
  return std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled") &&
         std::filesystem::exists("/proc/self/smaps");
}

constexpr std::size_t kHuge = sys::kHugePageBytes;

}  // namespace

// The advised range is rounded inwards: a buffer from 1 byte past a boundary to 1 byte
// before the fourth covers two whole huge pages, [begin + 1 H, begin + 3 H), and only
// they are marked.
TEST(MemoryAdvice, HugePagesAreAdvisedOnTheWholePagesInsideTheRange) {
  if (!kernel_has_thp()) GTEST_SKIP() << "no transparent huge pages or no /proc/self/smaps";
  const AlignedMapping map(4 * kHuge);
  ASSERT_TRUE(map.ok());
  sys::advise_huge_pages(map.at(1), 4 * kHuge - 2);
  const std::uintptr_t b = map.begin();
  std::uintptr_t marked_begin = 0, marked_end = 0;
  for (const Mapping& m : mappings_within(b, b + 4 * kHuge))
    if (has_flag(m, "hg")) {
      if (marked_begin == 0) marked_begin = m.begin;
      marked_end = m.end;
    }
  EXPECT_EQ(marked_begin, b + kHuge);
  EXPECT_EQ(marked_end, b + 3 * kHuge);
}

// Less than one whole huge page inside the range: nothing is advised (and a null or
// empty range is harmless).
TEST(MemoryAdvice, RangesWithoutAWholeHugePageAreLeftAlone) {
  if (!kernel_has_thp()) GTEST_SKIP() << "no transparent huge pages or no /proc/self/smaps";
  const AlignedMapping map(2 * kHuge);
  ASSERT_TRUE(map.ok());
  sys::advise_huge_pages(map.at(1), kHuge);  // [b + 1, b + H + 1): no whole page
  sys::advise_huge_pages(nullptr, 0);
  sys::advise_huge_pages(map.at(0), 0);
  for (const Mapping& m : mappings_within(map.begin(), map.begin() + 2 * kHuge))
    EXPECT_FALSE(has_flag(m, "hg")) << m.flags;
}

TEST(MemoryAdvice, SequentialAdviceMarksTheMapping) {
  if (!std::filesystem::exists("/proc/self/smaps")) GTEST_SKIP() << "no /proc/self/smaps";
  const AlignedMapping map(kHuge);
  ASSERT_TRUE(map.ok());
  sys::advise_sequential(map.at(0), kHuge);
  const auto found = mappings_within(map.begin(), map.begin() + kHuge);
  ASSERT_FALSE(found.empty());
  for (const Mapping& m : found) EXPECT_TRUE(has_flag(m, "sr")) << m.flags;
}
