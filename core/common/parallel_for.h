// ParallelFor: runs independent work items on a few threads.
//
// Thread safety: `work` is called concurrently from up to `threads` threads
// (the caller's included) and must be safe for that; each index is run once.
#ifndef RELAYPLAN_CORE_COMMON_PARALLEL_FOR_H_
#define RELAYPLAN_CORE_COMMON_PARALLEL_FOR_H_

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "absl/status/status.h"

namespace relayplan {

// Runs `work(i)` (returning absl::Status) for i in [0, count) on up to
// `threads` threads, the calling one included. After the first error no new
// index starts; returns that error, or OK.
template <typename Work>
absl::Status ParallelFor(int count, int threads, Work work) {
  threads = std::max(1, std::min(threads, count));
  std::atomic<int> next{0};
  std::mutex mutex;
  absl::Status first = absl::OkStatus();
  auto run = [&] {
    for (int i = next++; i < count; i = next++) {
      absl::Status status = work(i);
      if (!status.ok()) {
        std::lock_guard<std::mutex> lock(mutex);
        if (first.ok()) first = std::move(status);
        next = count;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(run);
  run();
  for (std::thread& thread : pool) thread.join();
  return first;
}

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMMON_PARALLEL_FOR_H_
