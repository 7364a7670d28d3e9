#pragma once
// The one child-process helper of the tests (fuzzynavd, fuzzynav-sim, fuzzynav-ctl, tshark, a
// pong): spawned in its own process group with its output in files, every wait bounded; the
// destructor ends the whole group (SIGTERM, then SIGKILL), so nothing a test starts outlives it.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace fuzzynav::testing {

// Where a child's stdout and stderr go; `err` empty: into `out` as well.
struct ChildLogs {
  std::string out{};
  std::string err{};
};
// PREFIX.out and PREFIX.err.
inline ChildLogs logs_at(const std::string& prefix) {
  return {prefix + ".out", prefix + ".err"};
}

class ChildProcess {
 public:
  // Starts argv[0] (searched on PATH unless it has a '/'); `env` entries ("NAME=value") are
  // added to this process's environment.
  ChildProcess(const std::vector<std::string>& argv, ChildLogs logs,
               const std::vector<std::string>& env = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] bool running();
  void signal(int sig);
  // Exit status once it ended within `timeout` (128 + signal when killed), else nullopt.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);
  // Sends `sig`, then waits up to `timeout`; SIGKILL after that (nullopt then).
  std::optional<int> stop(int sig, std::chrono::milliseconds timeout);
  // The same for the child's whole process group (tshark and the dumpcap it runs).
  std::optional<int> stop_group(int sig, std::chrono::milliseconds timeout);
  // SIGTERM to the group, SIGKILL if it has not ended within 5 s.
  void kill_group();

  [[nodiscard]] std::string out() const;
  [[nodiscard]] std::string err() const;

 private:
  // `target`: the pid, or minus the process group id.
  std::optional<int> signal_and_wait(pid_t target, int sig, std::chrono::milliseconds timeout);

  pid_t pid_ = -1;
  std::optional<int> status_;
  ChildLogs logs_;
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

}  // namespace fuzzynav::testing
