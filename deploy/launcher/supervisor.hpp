// The launcher's supervisor: a small foreground systemd for one LaunchPlan. Starts each unit
// when the units it is After= are ready (Type=notify: READY=1 on the notify socket; exec and
// simple: once exec succeeded), restarts on failure (Restart=, RestartSec=,
// RestartPreventExitStatus=, StartLimitBurst=), kills on watchdog timeout (SIGABRT, as
// systemd), relays output (UnitOutput), keeps LOG_DIR/launch.json, runs an optional JOB once
// everything is up, and stops in reverse dependency order (SIGTERM to the process group,
// SIGKILL after TimeoutStopSec). Single-threaded: signals arrive through a signalfd.
//
// Exit status of run(): 0 every child stopped cleanly; 1 a start-up failure, a unit that gave
// up, an unclean stop; 2 a unit exited with status 2 (bad configuration); with a JOB, the
// JOB's status (1 if the stack failed while it ran).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "deploy/launcher/launch_plan.hpp"

namespace egomi::launch {

struct SupervisorOptions {
  std::vector<std::string> env;          // children's environment, without NOTIFY_SOCKET/WATCHDOG_*
  std::string log_dir;                   // <unit>.log and launch.json
  std::string working_dir;               // children's working directory
  bool quiet = false;                    // no child output on the terminal
  std::optional<double> ready_timeout_s; // replaces every TimeoutStartSec=
  std::vector<std::string> job;          // run once up; empty: until SIGINT/SIGTERM
  std::string domain_text;               // for the "up" line
};

// One line of the launcher's own on stderr: "[egomi] text", the tag bold on a terminal.
// One write() per line, so it does not interleave with the children's output mid-line.
void say(const std::string& text);

// Runs the plan to the end. Must be called with SIGINT, SIGTERM and SIGCHLD blocked in every
// thread (main() does that first).
int run_supervisor(const LaunchPlan& plan, const SupervisorOptions& options);

}  // namespace egomi::launch
