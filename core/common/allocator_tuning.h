// Process-wide allocator settings for the planning binaries (server,
// relayctl, benchmarks). Not for libraries: only a program's main calls this.
//
// Planning allocates and frees field buffers of 0.3–16 MB per request. With
// glibc's defaults, freeing them returns the pages to the kernel (heap-top
// trimming, and munmap above the mmap threshold), so the next request faults
// every page in again: on these virtual machines that was ~30 % of a cold
// relay tree on the default map. Keeping freed memory for reuse removes it;
// the resident set then stays at its high-water mark (which is what peak
// memory already measures).
//
// Thread safety: call once at start-up, before other threads run.
#ifndef RELAYPLAN_CORE_COMMON_ALLOCATOR_TUNING_H_
#define RELAYPLAN_CORE_COMMON_ALLOCATOR_TUNING_H_

namespace relayplan {

// Sets glibc's trim threshold to 256 MiB and its mmap threshold to 32 MiB (the
// largest it takes), so buffers up to 32 MiB come from, and go back to, the
// heap. Returns false when the allocator refused a setting (for example under
// a sanitizer's allocator, which ignores it); the program works either way.
bool KeepFreedMemoryForReuse();

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMMON_ALLOCATOR_TUNING_H_
