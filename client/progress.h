// A progress line on stderr for long calls: after `delay` it shows the
// label, the current stage and the elapsed time, refreshed every 0.5 s on a
// terminal (a spinner rewriting one line) and every 2 s otherwise (one line
// each, so logs stay short). Calls that finish before `delay` print nothing,
// so quick commands keep stderr clean for scripts. Stop() (or the
// destructor) clears the terminal line.
//
// Thread safety: SetStage may be called from any thread.
#ifndef RELAYPLAN_CLIENT_PROGRESS_H_
#define RELAYPLAN_CLIENT_PROGRESS_H_

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace relayplan::client {

class Progress {
 public:
  // Does nothing at all when !enabled.
  Progress(std::string label, bool enabled,
           std::chrono::milliseconds delay = std::chrono::milliseconds(500));
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void SetStage(std::string stage);
  void Stop();

 private:
  void Run();

  std::string label_;
  std::string stage_;
  std::chrono::milliseconds delay_;
  bool terminal_ = false;
  bool stopped_ = false;
  bool printed_ = false;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::thread thread_;
};

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_PROGRESS_H_
