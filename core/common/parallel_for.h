// ParallelFor: runs independent work items on the calling thread and up to
// `threads` - 1 helpers borrowed from a ThreadPool (thread_pool.h). No thread
// is started per call.
//
// The caller always works too, so a call never waits for a busy pool: helpers
// that start after every item was taken return at once, and the call returns
// once the items are done (the caller waits only for helpers running one).
// Which thread runs which index is unspecified; callers that write item i's
// result to slot i get the same results for any `threads` and pool size.
//
// Thread safety: `work` is called concurrently from up to `threads` threads
// (the caller's included) and must be safe for that; each index is run once.
#ifndef RELAYPLAN_CORE_COMMON_PARALLEL_FOR_H_
#define RELAYPLAN_CORE_COMMON_PARALLEL_FOR_H_

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <utility>

#include "absl/status/status.h"
#include "core/common/thread_pool.h"

namespace relayplan {

// Runs `work(i)` (returning absl::Status) for i in [0, count) on the calling
// thread and up to min(threads, pool workers + 1) - 1 helpers of `pool` (none
// when `pool` is null). After the first error no new index starts; returns
// that error, or OK.
template <typename Work>
absl::Status ParallelFor(ThreadPool* pool, int count, int threads, Work work) {
  struct Shared {
    std::atomic<int> next{0};
    int count = 0;
    std::mutex mutex;
    std::condition_variable idle;
    bool closed = false;  // the caller has returned or is returning: helpers must not start
    int running = 0;      // helpers inside `run`
    absl::Status first = absl::OkStatus();
    std::function<void()> run;
  };
  auto shared = std::make_shared<Shared>();
  shared->count = count;
  Shared* state = shared.get();
  shared->run = [state, &work] {
    for (int i = state->next++; i < state->count; i = state->next++) {
      absl::Status status = work(i);
      if (!status.ok()) {
        std::lock_guard<std::mutex> lock(state->mutex);
        if (state->first.ok()) state->first = std::move(status);
        state->next = state->count;
      }
    }
  };
  const int helpers = pool == nullptr ? 0 : std::max(0, std::min({threads, count, pool->workers() + 1}) - 1);
  for (int h = 0; h < helpers; ++h) {
    pool->Submit([shared] {
      {
        std::lock_guard<std::mutex> lock(shared->mutex);
        if (shared->closed) return;
        ++shared->running;
      }
      shared->run();
      std::lock_guard<std::mutex> lock(shared->mutex);
      if (--shared->running == 0) shared->idle.notify_all();
    });
  }
  shared->run();
  std::unique_lock<std::mutex> lock(shared->mutex);
  shared->closed = true;
  shared->idle.wait(lock, [state] { return state->running == 0; });
  return shared->first;
}

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMMON_PARALLEL_FOR_H_
