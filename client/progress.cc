#include "client/progress.h"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace relayplan::client {

Progress::Progress(std::string label, bool enabled, std::chrono::milliseconds delay)
    : label_(std::move(label)), delay_(delay), start_(std::chrono::steady_clock::now()) {
  if (!enabled) {
    stopped_ = true;
    return;
  }
  terminal_ = isatty(STDERR_FILENO) != 0;
  thread_ = std::thread([this] { Run(); });
}

Progress::~Progress() { Stop(); }

void Progress::SetStage(std::string stage) {
  std::lock_guard<std::mutex> lock(mutex_);
  stage_ = std::move(stage);
}

void Progress::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_ && !thread_.joinable()) return;
    stopped_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (terminal_ && printed_) {
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  }
}

void Progress::Run() {
  static constexpr const char kSpinner[] = "|/-\\";
  const auto period = terminal_ ? std::chrono::milliseconds(500) : std::chrono::milliseconds(2000);
  std::unique_lock<std::mutex> lock(mutex_);
  if (wake_.wait_for(lock, delay_, [this] { return stopped_; })) return;
  for (int tick = 0;; ++tick) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::string stage = stage_.empty() ? "" : ": " + stage_;
    if (terminal_) {
      std::fprintf(stderr, "\r\033[K%c relayctl: %s%s (%.1f s)", kSpinner[tick % 4], label_.c_str(), stage.c_str(),
                   elapsed);
    } else {
      std::fprintf(stderr, "relayctl: %s%s (%.1f s)\n", label_.c_str(), stage.c_str(), elapsed);
    }
    std::fflush(stderr);
    printed_ = true;
    if (wake_.wait_for(lock, period, [this] { return stopped_; })) return;
  }
}

}  // namespace relayplan::client
