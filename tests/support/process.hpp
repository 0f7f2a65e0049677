// A child process for integration tests: started with posix_spawn, its stdout and stderr
// captured to files, stopped with SIGTERM (or killed) and always reaped. The destructor
// kills and reaps a child that is still running, so a failing test leaves no process.
#pragma once

#include <sys/types.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace egomi::testing {

class Process {
 public:
  // Starts `program` (a path) with `args`; `env` entries are added to the environment.
  // Throws std::runtime_error with errno text when the spawn fails.
  Process(const std::string& program, const std::vector<std::string>& args,
          const std::map<std::string, std::string>& env = {});
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  // Waits for exit up to timeout_s; the exit status (code, or 128+signal) when it exited.
  std::optional<int> wait_exit(double timeout_s);
  // SIGTERM, then wait up to timeout_s; SIGKILL if it is still alive. Returns the status.
  std::optional<int> terminate(double timeout_s);
  // SIGKILL and reap.
  void kill();

  // Peak resident memory of the exited child (KiB, from wait4's rusage); nullopt while it runs.
  std::optional<long> max_rss_kib() const { return status_ ? std::optional<long>(max_rss_kib_) : std::nullopt; }
  std::string stdout_text() const;
  std::string stderr_text() const;
  // Polls the captured stdout until it contains `text` or timeout_s passes.
  bool wait_for_output(const std::string& text, double timeout_s) const;

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  long max_rss_kib_ = 0;
  std::string stdout_path_;
  std::string stderr_path_;
};

// The path of an executable built by this project (build/bin/NAME), found relative to the
// running test binary (build/tests/).
std::string project_binary(const std::string& name);

}  // namespace egomi::testing
