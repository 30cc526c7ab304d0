#include "core/common/allocator_tuning.h"

#include <cstdlib>

#include "gtest/gtest.h"

namespace relayplan {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizerAllocator = true;  // its mallopt refuses every setting
#else
constexpr bool kSanitizerAllocator = false;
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

}  // namespace
}  // namespace relayplan
