#pragma once
// A child process for the interop tests (tshark, fuzzynavd, fuzzynav-sim): spawned with its
// output in a log file, stopped by signal, every wait bounded.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace fuzzynav::interop {

class ChildProcess {
 public:
  // Starts argv[0] (searched on PATH unless it has a '/'); stdout goes to `log_path`, stderr
  // too unless `stderr_path` names another file.
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_path,
               const std::string& stderr_path = "");
  ~ChildProcess();  // SIGKILL if still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  [[nodiscard]] bool running();
  // Exit status once it ended within `timeout` (128 + signal when killed), else nullopt.
  std::optional<int> wait_for_exit(std::chrono::milliseconds timeout);
  // Sends `signal`, then waits up to `timeout`; SIGKILL after that.
  std::optional<int> stop(int signal, std::chrono::milliseconds timeout);
  // The same for the child's whole process group (tshark and the dumpcap it runs).
  std::optional<int> stop_group(int signal, std::chrono::milliseconds timeout);
  [[nodiscard]] std::string log() const;
  [[nodiscard]] const std::string& log_path() const { return log_path_; }

 private:
  // `target`: the pid, or minus the process group id.
  std::optional<int> signal_and_wait(pid_t target, int signal, std::chrono::milliseconds timeout);

  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string log_path_;
};

// Runs a command to completion (bounded): exit status (-1: timed out, killed) and stdout;
// stderr goes to `stderr_path`.
struct CommandResult {
  int status = -1;
  std::string output;
};
CommandResult run_command(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
                          const std::string& stdout_path, const std::string& stderr_path);

std::string read_file(const std::string& path);

}  // namespace fuzzynav::interop
