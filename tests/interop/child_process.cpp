#include "tests/interop/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace fuzzynav::interop {

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& log_path,
                           const std::string& stderr_path)
    : log_path_(log_path) {
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) {
    args.push_back(const_cast<char*>(a.c_str()));  // posix_spawn does not modify them
  }
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (stderr_path.empty()) {
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  } else {
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  // Its own process group: signals meant for the test's group (a terminal's ^C, a runner
  // stopping a neighbour) do not stop the child behind the test's back.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  const int rc = posix_spawnp(&pid_, args[0], &actions, &attr, args.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start " + argv[0]);
  }
}

ChildProcess::~ChildProcess() {
  if (running()) {
    (void)stop(SIGKILL, std::chrono::seconds(5));
  }
}

bool ChildProcess::running() {
  if (pid_ < 0 || status_) {
    return false;
  }
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) {
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return false;
  }
  return true;
}

std::optional<int> ChildProcess::wait_for_exit(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (running() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  (void)running();
  return status_;
}

std::optional<int> ChildProcess::stop(int signal, std::chrono::milliseconds timeout) {
  return signal_and_wait(pid_, signal, timeout);
}

std::optional<int> ChildProcess::stop_group(int signal, std::chrono::milliseconds timeout) {
  return signal_and_wait(-pid_, signal, timeout);  // group id = pid (POSIX_SPAWN_SETPGROUP, 0)
}

std::optional<int> ChildProcess::signal_and_wait(pid_t target, int signal,
                                                 std::chrono::milliseconds timeout) {
  if (running()) {
    ::kill(target, signal);
  }
  if (auto s = wait_for_exit(timeout)) {
    return s;
  }
  ::kill(target, SIGKILL);
  (void)wait_for_exit(std::chrono::seconds(5));
  return std::nullopt;
}

std::string ChildProcess::log() const {
  return read_file(log_path_);
}

std::string read_file(const std::string& path) {
  std::ostringstream out;
  out << std::ifstream(path).rdbuf();
  return out.str();
}

CommandResult run_command(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
                          const std::string& stdout_path, const std::string& stderr_path) {
  ChildProcess child(argv, stdout_path, stderr_path);
  CommandResult r;
  r.status = child.wait_for_exit(timeout).value_or(-1);
  if (r.status == -1) {
    (void)child.stop(SIGKILL, std::chrono::seconds(5));
  }
  r.output = child.log();
  return r;
}

}  // namespace fuzzynav::interop
