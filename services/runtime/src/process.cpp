#include "dsaa/runtime/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sched.h>
#include <sys/resource.h>

#include <stdexcept>
#include <thread>

namespace dsaa::runtime {

ChildProcess ChildProcess::spawn(const std::vector<std::string>& argv, const std::string& log_path,
                                 const std::vector<std::string>& extra_env, int nice, int realtime_priority,
                                 const std::vector<int>& cpus) {
  if (argv.empty()) throw std::runtime_error("spawn: empty argv");
  if (nice < -20 || nice > 19) throw std::runtime_error("spawn: nice " + std::to_string(nice) + " outside [-20, 19]");
  if (realtime_priority < 0 || realtime_priority > 99)
    throw std::runtime_error("spawn: realtime_priority " + std::to_string(realtime_priority) + " outside [0, 99]");
  cpu_set_t cpu_set;
  CPU_ZERO(&cpu_set);
  for (int c : cpus) {
    if (c < 0 || c >= CPU_SETSIZE) throw std::runtime_error("spawn: cpu " + std::to_string(c) + " outside [0, " + std::to_string(CPU_SETSIZE) + ")");
    CPU_SET(c, &cpu_set);
  }
  if (access(argv[0].c_str(), X_OK) != 0)
    throw std::runtime_error("spawn: '" + argv[0] + "' is not executable: " + std::strerror(errno));
  int log_fd = -1;
  if (!log_path.empty()) {
    log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0) throw std::runtime_error("spawn: cannot open log '" + log_path + "': " + std::strerror(errno));
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("spawn: fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);
    if (log_fd >= 0) {
      dup2(log_fd, STDOUT_FILENO);
      dup2(log_fd, STDERR_FILENO);
    }
    int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    for (const auto& e : extra_env) putenv(const_cast<char*>(e.c_str()));
    // Best effort: raising priority needs CAP_SYS_NICE; the child then runs at the default.
    if (nice != 0) setpriority(PRIO_PROCESS, 0, nice);
    if (realtime_priority > 0) {
      sched_param sp{};
      sp.sched_priority = realtime_priority;
      sched_setscheduler(0, SCHED_FIFO, &sp);
    }
    if (!cpus.empty()) sched_setaffinity(0, sizeof cpu_set, &cpu_set);
    execv(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);
  if (log_fd >= 0) ::close(log_fd);
  ChildProcess c;
  c.pid_ = pid;
  return c;
}

ChildProcess::ChildProcess(ChildProcess&& o) noexcept : pid_(o.pid_), exit_code_(o.exit_code_) { o.pid_ = -1; }

ChildProcess& ChildProcess::operator=(ChildProcess&& o) noexcept {
  if (this != &o) {
    if (started() && !exit_code_) stop();
    pid_ = o.pid_;
    exit_code_ = o.exit_code_;
    o.pid_ = -1;
  }
  return *this;
}

ChildProcess::~ChildProcess() {
  if (started() && !exit_code_) stop();
}

void ChildProcess::reap(int status) {
  if (WIFEXITED(status)) exit_code_ = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) exit_code_ = 128 + WTERMSIG(status);
  else exit_code_ = -1;
}

bool ChildProcess::running() {
  if (!started() || exit_code_) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    reap(status);
    return false;
  }
  return r == 0;
}

std::optional<int> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return exit_code_;
}

void ChildProcess::signal(int sig) {
  if (started() && !exit_code_) ::kill(-pid_, sig);
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  if (!started()) return -1;
  if (exit_code_) return *exit_code_;
  signal(SIGTERM);
  if (auto c = wait_for(grace)) return *c;
  signal(SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  reap(status);
  return *exit_code_;
}

}  // namespace dsaa::runtime
