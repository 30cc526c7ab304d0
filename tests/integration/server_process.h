// Starts the real relayplan-server binary on 127.0.0.1 with a free port
// (--listen 127.0.0.1:0 --port_file …), waits until it has written its ports,
// and stops exactly the process it started (SIGKILL in the destructor if it is
// still running). Every wait is bounded.
#ifndef RELAYPLAN_TESTS_INTEGRATION_SERVER_PROCESS_H_
#define RELAYPLAN_TESTS_INTEGRATION_SERVER_PROCESS_H_

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace relayplan::testing {

class ServerProcess {
 public:
  // Starts the server with `extra_flags` added; check ok() afterwards.
  explicit ServerProcess(std::vector<std::string> extra_flags, bool metrics = true) {
    char pattern[] = "/tmp/relayplan-it-XXXXXX";
    const char* dir = mkdtemp(pattern);
    if (dir == nullptr) return;
    dir_ = dir;
    const std::string port_file = dir_ + "/port";
    const std::string metrics_port_file = dir_ + "/metrics_port";
    std::vector<std::string> args = {RELAYPLAN_SERVER_BINARY, "--listen=127.0.0.1:0", "--port_file=" + port_file,
                                     "--log_json"};
    if (metrics) {
      args.push_back("--metrics_listen=127.0.0.1:0");
      args.push_back("--metrics_port_file=" + metrics_port_file);
    }
    for (auto& flag : extra_flags) args.push_back(std::move(flag));
    log_path_ = dir_ + "/server.log";
    pid_ = fork();
    if (pid_ == 0) {
      const std::string log = log_path_;
      FILE* out = std::freopen(log.c_str(), "w", stderr);
      (void)out;
      std::vector<char*> argv;
      for (auto& arg : args) argv.push_back(arg.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      if (!running()) return;
      port_ = ReadPort(port_file);
      if (port_ > 0 && (!metrics || (metrics_port_ = ReadPort(metrics_port_file)) > 0)) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  ~ServerProcess() {
    if (pid_ > 0 && !exit_code_.has_value()) {
      kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
    if (!dir_.empty()) {
      std::error_code ignored;
      std::filesystem::remove_all(dir_, ignored);
    }
  }

  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  bool ok() const { return pid_ > 0 && port_ > 0; }
  int port() const { return port_; }
  int metrics_port() const { return metrics_port_; }
  pid_t pid() const { return pid_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  const std::string& dir() const { return dir_; }

  std::string log() const {
    std::ifstream in(log_path_);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }

  bool running() {
    if (exit_code_.has_value()) return false;
    int status = 0;
    const pid_t done = waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return false;
    }
    return true;
  }

  void Signal(int signal_number) { kill(pid_, signal_number); }

  // The exit code once the process ends within `timeout`, else nullopt.
  std::optional<int> WaitForExit(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (running() && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return exit_code_;
  }

 private:
  static int ReadPort(const std::string& path) {
    std::ifstream in(path);
    int port = 0;
    if (in >> port) return port;
    return 0;
  }

  std::string dir_;
  std::string log_path_;
  pid_t pid_ = -1;
  int port_ = 0;
  int metrics_port_ = 0;
  std::optional<int> exit_code_;
};

}  // namespace relayplan::testing

#endif  // RELAYPLAN_TESTS_INTEGRATION_SERVER_PROCESS_H_
