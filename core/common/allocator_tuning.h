// Process-wide allocator settings for the planning binaries (server,
// relayctl, benchmarks). KeepFreedMemoryForReuse is not for libraries: only a
// program's main calls it; the server calls ReturnFreedMemoryAbove after
// each planning call.
//
// Planning allocates and frees field buffers of 0.3–16 MB per request. With
// glibc's defaults, freeing them returns the pages to the kernel (heap-top
// trimming, and munmap above the mmap threshold), so the next request faults
// every page in again: on these virtual machines that was ~30 % of a cold
// relay tree on the default map. Keeping freed memory for reuse removes it.
//
// Limits: the main thread's arena benefits fully; a thread arena still
// unmaps a sub-heap that empties completely, so worker threads (gRPC
// handlers, ParallelFor) re-fault part of their large buffers. Each arena
// may keep up to the trim threshold of freed memory, so the resident set can
// exceed one request's peak. When the operator set GLIBC_TUNABLES or a
// MALLOC_*_ variable, nothing is changed.
//
// Thread safety: call once at start-up, before other threads run.
#ifndef RELAYPLAN_CORE_COMMON_ALLOCATOR_TUNING_H_
#define RELAYPLAN_CORE_COMMON_ALLOCATOR_TUNING_H_

#include <cstdint>

namespace relayplan {

// The environment variables by which an operator tunes glibc's allocator;
// when any is set, KeepFreedMemoryForReuse changes nothing.
inline constexpr const char* kAllocatorEnvironmentVariables[] = {
    "GLIBC_TUNABLES", "MALLOC_TRIM_THRESHOLD_", "MALLOC_MMAP_THRESHOLD_", "MALLOC_TOP_PAD_", "MALLOC_ARENA_MAX"};

// Sets glibc's trim threshold to 256 MiB and its mmap threshold to 32 MiB
// (glibc's own ceiling for the dynamic threshold), so buffers up to 32 MiB
// come from, and go back to, the heap. Returns false when it changed nothing:
// the operator's allocator settings are present, or the allocator refused
// (a sanitizer's allocator does); the program works either way.
bool KeepFreedMemoryForReuse();

// Gives freed heap memory back to the operating system (malloc_trim) when
// the heap holds more than `keep_bytes` of it and the resident set grew by
// more than `keep_bytes` since the last trim, so that one large request does
// not leave the process at its peak for good (issue 15, fault 2); below that
// the memory stays for reuse as KeepFreedMemoryForReuse intends. Returns true
// when it trimmed. Cost: a walk of the heap's free lists (microseconds to a
// few milliseconds). Thread-safe.
bool ReturnFreedMemoryAbove(int64_t keep_bytes);

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMMON_ALLOCATOR_TUNING_H_
