#include "core/common/allocator_tuning.h"

#include <malloc.h>

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>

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

namespace {

// The resident set, bytes (-1 when /proc is not readable).
int64_t ResidentBytes() {
  long pages = 0;
  long resident = 0;
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  if (statm == nullptr) return -1;
  const int read = std::fscanf(statm, "%ld %ld", &pages, &resident);
  std::fclose(statm);
  return read == 2 ? int64_t{resident} * sysconf(_SC_PAGESIZE) : -1;
}

std::atomic<int64_t> resident_after_trim{0};
std::mutex trim_mutex;

}  // namespace

bool ReturnFreedMemoryAbove(int64_t keep_bytes) {
  std::lock_guard<std::mutex> lock(trim_mutex);
  const int64_t resident = ResidentBytes();
  // Trimmed chunks stay in the free lists, so the free bytes alone would ask
  // again at every call: only when the process grew since the last trim.
  if (resident >= 0 && resident <= resident_after_trim.load() + keep_bytes) return false;
  const struct mallinfo2 info = mallinfo2();
  if (static_cast<int64_t>(info.fordblks) <= keep_bytes) return false;
  malloc_trim(0);
  resident_after_trim.store(ResidentBytes());
  return true;
}

}  // namespace relayplan
