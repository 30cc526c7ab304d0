#include "core/common/allocator_tuning.h"

#include <malloc.h>

#include <cstdlib>

namespace relayplan {

bool KeepFreedMemoryForReuse() {
  for (const char* name : kAllocatorEnvironmentVariables) {
    if (std::getenv(name) != nullptr) return false;
  }
  constexpr int kTrimThreshold = 256 << 20;
  constexpr int kMmapThreshold = 32 << 20;
  const bool trim = mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
  const bool mmap = mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1;
  return trim && mmap;
}

}  // namespace relayplan
