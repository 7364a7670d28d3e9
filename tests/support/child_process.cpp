#include "tests/support/child_process.hpp"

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

namespace fuzzynav::testing {

ChildProcess::ChildProcess(const std::vector<std::string>& argv, ChildLogs logs,
                           const std::vector<std::string>& env)
    : logs_(std::move(logs)) {
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) {
    args.push_back(const_cast<char*>(a.c_str()));  // posix_spawn does not modify them
  }
  args.push_back(nullptr);
  std::vector<char*> envp;
  for (char** e = environ; *e != nullptr; ++e) {
    envp.push_back(*e);
  }
  for (const auto& e : env) {
    envp.push_back(const_cast<char*>(e.c_str()));
  }
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, logs_.out.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (logs_.err.empty()) {
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  } else {
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, logs_.err.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  // Its own process group: signals meant for the test's group (a terminal's ^C, a runner
  // stopping a neighbour) do not stop the child behind the test's back. A clean signal mask:
  // the test may block signals.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK);
  posix_spawnattr_setpgroup(&attr, 0);
  const int rc = posix_spawnp(&pid_, args[0], &actions, &attr, args.data(), envp.data());
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start " + argv[0]);
  }
}

ChildProcess::~ChildProcess() {
  kill_group();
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

void ChildProcess::signal(int sig) {
  if (running()) {
    ::kill(pid_, sig);
  }
}

std::optional<int> ChildProcess::wait_exit(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (running() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  (void)running();
  return status_;
}

std::optional<int> ChildProcess::stop(int sig, std::chrono::milliseconds timeout) {
  return signal_and_wait(pid_, sig, timeout);
}

std::optional<int> ChildProcess::stop_group(int sig, std::chrono::milliseconds timeout) {
  return signal_and_wait(-pid_, sig, timeout);  // group id = pid (POSIX_SPAWN_SETPGROUP, 0)
}

void ChildProcess::kill_group() {
  if (running()) {
    (void)stop_group(SIGTERM, std::chrono::seconds(5));
  }
}

std::optional<int> ChildProcess::signal_and_wait(pid_t target, int sig,
                                                 std::chrono::milliseconds timeout) {
  if (running()) {
    ::kill(target, sig);
  }
  if (auto s = wait_exit(timeout)) {
    return s;
  }
  ::kill(target, SIGKILL);
  (void)wait_exit(std::chrono::seconds(5));
  return std::nullopt;
}

std::string ChildProcess::out() const {
  return read_file(logs_.out);
}

std::string ChildProcess::err() const {
  return logs_.err.empty() ? std::string() : read_file(logs_.err);
}

std::string read_file(const std::string& path) {
  std::ostringstream out;
  out << std::ifstream(path).rdbuf();
  return out.str();
}

CommandResult run_command(const std::vector<std::string>& argv, std::chrono::milliseconds timeout,
                          const std::string& stdout_path, const std::string& stderr_path) {
  ChildProcess child(argv, {stdout_path, stderr_path});
  CommandResult r;
  r.status = child.wait_exit(timeout).value_or(-1);
  if (r.status == -1) {
    (void)child.stop(SIGKILL, std::chrono::seconds(5));
  }
  r.output = child.out();
  return r;
}

}  // namespace fuzzynav::testing
