// Starting and cleaning up the launcher's children. spawn_child() forks one process in its own
// process group, stdout+stderr into a pipe, stdin from /dev/null or a FIFO (or inherited, for a JOB),
// signals reset, WATCHDOG_PID set to its own pid, and reports an exec failure with its errno
// (close-on-exec pipe). kill_descendants() SIGKILLs what is left under the launcher (it is a
// child subreaper, so orphaned grandchildren are its children) and reaps them.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace egomi::launch {

struct SpawnRequest {
  std::vector<std::string> argv;       // argv[0]: a path, or a name looked up in PATH
  std::vector<std::string> env;        // KEY=VALUE, complete (WATCHDOG_PID is added here)
  std::string working_dir;             // "" : the launcher's
  bool own_process_group = true;       // false: stay in the launcher's (a foreground JOB)
  bool capture_output = true;          // false: inherit stdin/stdout/stderr (a JOB)
  bool set_watchdog_pid = false;
  // "": stdin is /dev/null. Else a FIFO the child opens read-write as its stdin, so that it
  // never sees end-of-file and anyone can type commands into it (`echo ... > FIFO`).
  std::string stdin_fifo;
};

struct SpawnResult {
  pid_t pid = -1;          // -1 when fork or exec failed
  int output_fd = -1;      // read end of stdout+stderr (non-blocking), -1 unless captured
  std::string error;       // why it failed ("cannot execute X: No such file or directory")
};

SpawnResult spawn_child(const SpawnRequest& request);

// Every process whose parent is this one, by /proc.
std::vector<pid_t> child_pids();

// SIGKILL to every remaining child, round after round (the launcher is a subreaper, so a
// killed child's own children become its children), reaping them, for up to timeout_s.
// Returns how many processes it had to kill. By process, not by process group: the group id
// of a unit that exited long ago may belong to an unrelated process by now.
int kill_descendants(double timeout_s);

// "exit 0", "exit 2", "signal 9 (Killed)" for a wait status.
std::string describe_wait_status(int status);

}  // namespace egomi::launch
