#include "core/common/allocator_tuning.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "gtest/gtest.h"

namespace relayplan {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizerAllocator = true;  // its mallopt refuses every setting
#else
constexpr bool kSanitizerAllocator = false;
#endif
// ThreadSanitizer's allocator replaces glibc's malloc, but mallopt, mallinfo2
// and malloc_trim still reach glibc: the settings are accepted and govern a
// heap nothing allocates from (a freed 1 MiB block goes straight back to the
// kernel, and glibc's heap has no free bytes to trim).
#if defined(__SANITIZE_THREAD__)
constexpr bool kGlibcHeapUnused = true;
#else
constexpr bool kGlibcHeapUnused = kSanitizerAllocator;
#endif

void ClearAllocatorEnvironment() {
  for (const char* name : kAllocatorEnvironmentVariables) unsetenv(name);
}

TEST(AllocatorTuningTest, AppliesGlibcSettings) {
  ClearAllocatorEnvironment();
  EXPECT_EQ(KeepFreedMemoryForReuse(), !kSanitizerAllocator);
}

TEST(AllocatorTuningTest, LeavesTheOperatorsSettingsAlone) {
  ClearAllocatorEnvironment();
  setenv("MALLOC_ARENA_MAX", "2", 1);
  EXPECT_FALSE(KeepFreedMemoryForReuse());
  ClearAllocatorEnvironment();
  setenv("GLIBC_TUNABLES", "glibc.malloc.trim_threshold=1048576", 1);
  EXPECT_FALSE(KeepFreedMemoryForReuse());
  ClearAllocatorEnvironment();
}

int64_t ResidentBytes() {
  long pages = 0;
  long resident = 0;
  FILE* statm = std::fopen("/proc/self/statm", "r");
  if (statm == nullptr) return -1;
  const int read = std::fscanf(statm, "%ld %ld", &pages, &resident);
  std::fclose(statm);
  return read == 2 ? int64_t{resident} * sysconf(_SC_PAGESIZE) : -1;
}

TEST(AllocatorTuningTest, ReturnsFreedMemoryAboveTheThresholdOnly) {
  if (kGlibcHeapUnused) GTEST_SKIP() << "the sanitizer's allocator keeps its own books";
  ClearAllocatorEnvironment();
  ASSERT_TRUE(KeepFreedMemoryForReuse());  // 1 MiB blocks stay on the heap when freed
  EXPECT_FALSE(ReturnFreedMemoryAbove(int64_t{1} << 40));
  std::vector<std::unique_ptr<char[]>> blocks;
  for (int i = 0; i < 96; ++i) {
    blocks.emplace_back(new char[1 << 20]);
    std::memset(blocks.back().get(), 1, 1 << 20);  // resident
  }
  const int64_t peak = ResidentBytes();
  blocks.clear();
  EXPECT_GT(ResidentBytes(), peak - (int64_t{32} << 20));  // kept for reuse
  EXPECT_TRUE(ReturnFreedMemoryAbove(int64_t{16} << 20));
  EXPECT_LT(ResidentBytes(), peak - (int64_t{64} << 20));  // given back
  EXPECT_FALSE(ReturnFreedMemoryAbove(int64_t{16} << 20));
}

}  // namespace
}  // namespace relayplan
