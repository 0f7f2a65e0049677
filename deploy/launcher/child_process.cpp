// spawn_child, child_pids, kill_descendants (child_process.hpp).
#include "deploy/launcher/child_process.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>

#include "services/core/clock.hpp"

namespace egomi::launch {

namespace {

// Async-signal-safe decimal of a positive number into out (no terminating NUL).
int format_pid(pid_t pid, char* out) {
  char digits[16];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + pid % 10);
    pid /= 10;
  } while (pid > 0 && n < 15);
  for (int i = 0; i < n; ++i) out[i] = digits[n - 1 - i];
  return n;
}

}  // namespace

SpawnResult spawn_child(const SpawnRequest& r) {
  SpawnResult result;
  int out_pipe[2] = {-1, -1};
  int exec_pipe[2] = {-1, -1};
  if (r.capture_output && ::pipe2(out_pipe, O_CLOEXEC) != 0) {
    result.error = std::string("pipe: ") + std::strerror(errno);
    return result;
  }
  if (::pipe2(exec_pipe, O_CLOEXEC) != 0) {
    result.error = std::string("pipe: ") + std::strerror(errno);
    if (r.capture_output) {
      ::close(out_pipe[0]);
      ::close(out_pipe[1]);
    }
    return result;
  }
  // Everything the child needs is allocated before fork.
  std::vector<char*> argv;
  for (const auto& a : r.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<std::string> env = r.env;
  if (r.set_watchdog_pid) env.push_back("WATCHDOG_PID=" + std::string(16, '\0'));
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  char* watchdog_pid_slot = r.set_watchdog_pid ? env.back().data() + 13 : nullptr;
  const char* dir = r.working_dir.empty() ? nullptr : r.working_dir.c_str();
  const char* stdin_path = r.stdin_fifo.empty() ? "/dev/null" : r.stdin_fifo.c_str();
  const int stdin_flags = r.stdin_fifo.empty() ? O_RDONLY : O_RDWR;

  const pid_t pid = ::fork();
  if (pid < 0) {
    result.error = std::string("fork: ") + std::strerror(errno);
    ::close(exec_pipe[0]);
    ::close(exec_pipe[1]);
    if (r.capture_output) {
      ::close(out_pipe[0]);
      ::close(out_pipe[1]);
    }
    return result;
  }
  if (pid == 0) {
    if (r.own_process_group) ::setpgid(0, 0);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    for (int s = 1; s < NSIG; ++s) ::signal(s, SIG_DFL);
    if (r.capture_output) {
      const int in_fd = ::open(stdin_path, stdin_flags);
      if (in_fd >= 0) ::dup2(in_fd, STDIN_FILENO);
      ::dup2(out_pipe[1], STDOUT_FILENO);
      ::dup2(out_pipe[1], STDERR_FILENO);
    }
    if (watchdog_pid_slot != nullptr) format_pid(::getpid(), watchdog_pid_slot);
    int err = 0;
    if (dir != nullptr && ::chdir(dir) != 0) {
      err = errno;
    } else {
      ::execvpe(argv[0], argv.data(), envp.data());
      err = errno;
    }
    (void)!::write(exec_pipe[1], &err, sizeof err);
    ::_exit(127);
  }
  if (r.own_process_group) ::setpgid(pid, pid);  // also here: no race with a kill(-pgid)
  ::close(exec_pipe[1]);
  if (r.capture_output) ::close(out_pipe[1]);
  int child_errno = 0;
  ssize_t got = 0;
  do {
    got = ::read(exec_pipe[0], &child_errno, sizeof child_errno);
  } while (got < 0 && errno == EINTR);
  ::close(exec_pipe[0]);
  if (got == static_cast<ssize_t>(sizeof child_errno)) {
    result.error = "cannot execute " + r.argv[0] + ": " + std::strerror(child_errno);
    ::waitpid(pid, nullptr, 0);
    if (r.capture_output) ::close(out_pipe[0]);
    return result;
  }
  result.pid = pid;
  if (r.capture_output) {
    ::fcntl(out_pipe[0], F_SETFL, ::fcntl(out_pipe[0], F_GETFL) | O_NONBLOCK);
    result.output_fd = out_pipe[0];
  }
  return result;
}

std::vector<pid_t> child_pids() {
  std::vector<pid_t> out;
  const pid_t self = ::getpid();
  DIR* d = ::opendir("/proc");
  if (d == nullptr) return out;
  while (dirent* e = ::readdir(d)) {
    char* end = nullptr;
    const long pid = std::strtol(e->d_name, &end, 10);
    if (*end != '\0' || pid <= 0) continue;
    std::ifstream stat("/proc/" + std::string(e->d_name) + "/stat");
    std::string text;
    std::getline(stat, text);
    const auto close_paren = text.rfind(')');
    if (close_paren == std::string::npos) continue;
    char state = 0;
    long ppid = 0;
    if (std::sscanf(text.c_str() + close_paren + 1, " %c %ld", &state, &ppid) == 2 && ppid == self) {
      out.push_back(static_cast<pid_t>(pid));
    }
  }
  ::closedir(d);
  return out;
}

int kill_descendants(double timeout_s) {
  int killed = 0;
  const int64_t start_ns = monotonic_ns();
  for (int round = 0; round < 1000; ++round) {
    while (::waitpid(-1, nullptr, WNOHANG) > 0) {
    }
    const auto left = child_pids();
    if (left.empty()) break;
    for (pid_t p : left) {
      if (::kill(p, SIGKILL) == 0) ++killed;
    }
    if (ns_to_s(monotonic_ns() - start_ns) > timeout_s) break;
    ::usleep(10'000);
  }
  return killed;
}

std::string describe_wait_status(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int s = WTERMSIG(status);
    const char* name = ::strsignal(s);
    return "signal " + std::to_string(s) + " (" + (name != nullptr ? name : "?") + ")";
  }
  return "status " + std::to_string(status);
}

}  // namespace egomi::launch
