#include "core/common/allocator_tuning.h"

#include <malloc.h>

namespace relayplan {

bool KeepFreedMemoryForReuse() {
  constexpr int kTrimThreshold = 256 << 20;
  constexpr int kMmapThreshold = 32 << 20;
  const bool trim = mallopt(M_TRIM_THRESHOLD, kTrimThreshold) == 1;
  const bool mmap = mallopt(M_MMAP_THRESHOLD, kMmapThreshold) == 1;
  return trim && mmap;
}

}  // namespace relayplan
