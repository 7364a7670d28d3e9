#include "tests/support/child_process.hpp"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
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
    args.push_back(const_cast<char*>(a.c_str()));  // exec does not modify them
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
  // fork + exec rather than posix_spawn, for what posix_spawn cannot set: the child dies with
  // the test (PR_SET_PDEATHSIG), so a test process that aborts (a sanitizer report, a ctest
  // timeout's SIGKILL) leaves no daemon behind on its DDS domain to answer the next test.
  // Everything the child needs is prepared here; between fork and exec it makes only
  // async-signal-safe calls. An exec failure comes back through a close-on-exec pipe.
  // (PR_SET_PDEATHSIG fires when the spawning thread ends: start children from the thread
  // that owns them, as the tests do.)
  const char* out_path = logs_.out.c_str();
  const char* err_path = logs_.err.empty() ? nullptr : logs_.err.c_str();
  sigset_t none;
  sigemptyset(&none);
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    throw std::runtime_error("cannot start " + argv[0] + ": no pipe");
  }
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ == 0) {
    ::close(report[0]);
    const auto fail = [&](int error) {
      (void)!::write(report[1], &error, sizeof error);
      ::_exit(127);
    };
    if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent) {
      ::_exit(127);  // the test is already gone
    }
    // Its own process group: signals meant for the test's group (a terminal's ^C, a runner
    // stopping a neighbour) do not stop the child behind the test's back. A clean signal mask:
    // the test may block signals.
    (void)::setpgid(0, 0);
    (void)::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int out_fd = ::open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out_fd < 0 || ::dup2(out_fd, STDOUT_FILENO) < 0) fail(errno);
    const int err_fd =
        err_path == nullptr ? STDOUT_FILENO : ::open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (err_fd < 0 || ::dup2(err_fd, STDERR_FILENO) < 0) fail(errno);
    if (out_fd > STDERR_FILENO) ::close(out_fd);
    if (err_fd > STDERR_FILENO) ::close(err_fd);
    ::execvpe(args[0], args.data(), envp.data());
    fail(errno);
  }
  ::close(report[1]);
  if (pid_ < 0) {
    ::close(report[0]);
    pid_ = -1;
    throw std::runtime_error("cannot start " + argv[0] + ": fork failed");
  }
  int error = 0;
  ssize_t got = 0;
  do {
    got = ::read(report[0], &error, sizeof error);
  } while (got < 0 && errno == EINTR);
  ::close(report[0]);
  if (got > 0) {  // exec failed: reap the child, as posix_spawn would have reported it
    int status = 0;
    (void)::waitpid(pid_, &status, 0);
    pid_ = -1;
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(error));
  }
  // The group is also set here: a signal to the group right after the constructor reaches it.
  (void)::setpgid(pid_, pid_);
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
