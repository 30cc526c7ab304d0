// ThreadPool: a fixed set of worker threads shared by every call of its owner
// (the Pipeline; the server owns one Pipeline), so a request borrows threads
// instead of starting its own.
//
// Thread safety: Submit may be called from any thread, workers included.
// The destructor runs the tasks already submitted, then joins the workers.
#ifndef RELAYPLAN_CORE_COMMON_THREAD_POOL_H_
#define RELAYPLAN_CORE_COMMON_THREAD_POOL_H_

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace relayplan {

class ThreadPool {
 public:
  // `workers` >= 0 threads (0: Submit runs nothing until destruction; callers
  // of ParallelFor then do all the work themselves).
  explicit ThreadPool(int workers);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  [[nodiscard]] int workers() const { return static_cast<int>(threads_.size()); }
  // Runs `task` on a worker, in submission order.
  void Submit(std::function<void()> task);

 private:
  void Work();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace relayplan

#endif  // RELAYPLAN_CORE_COMMON_THREAD_POOL_H_
