// The whole simulated robot for end-to-end tests: `egomi_launch --sim` with the shipped
// deploy/config/sim.yaml on a domain of its own, logs in a fresh folder, plus the test's own
// DDS participant and the pids of the units (the launcher's launch.json).
#pragma once

#include <sys/types.h>

#include <memory>
#include <string>

#include "services/dds/participant.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"
#include "tests/support/temp_dir.hpp"

namespace egomi::testing {

class SimStack {
 public:
  // Starts the launcher and waits until every unit is ready (throws with the launcher's
  // output when it is not within up_timeout_s). `slow_restart_unit`: that unit's
  // RestartSec= becomes `restart_s` in a copy of deploy/ (to watch a dead service stay dead).
  explicit SimStack(double up_timeout_s = 120.0, const std::string& slow_restart_unit = "", double restart_s = 30.0);
  ~SimStack();

  const DomainLease& domain() const { return domain_; }
  std::filesystem::path dir() const { return dir_.path(); }
  const std::shared_ptr<dds::Participant>& participant() const { return participant_; }
  // The running pid of a unit ("egomi_policy_gateway.service"), -1 if it is not running.
  pid_t pid_of(const std::string& unit) const;
  // Waits until the unit runs with a pid other than `old_pid`; returns it (or -1).
  pid_t wait_for_new_pid(const std::string& unit, pid_t old_pid, double timeout_s) const;
  // SIGTERM to the launcher; its exit status (0: every unit stopped cleanly).
  std::optional<int> stop(double timeout_s = 60.0);
  // Writes one line to a unit's stdin (the launcher's LOG_DIR/<name>.stdin FIFO), e.g. a
  // fault-injection command to a simulator; false if it could not.
  bool send_to_unit(const std::string& name, const std::string& line) const;
  std::string launcher_output() const;
  std::string unit_log(const std::string& unit) const;
  static std::string sim_config();

 private:
  int sim_lock_fd_ = -1;  // /tmp/egomi-sim-robot.lock: one simulated robot per host
  DomainLease domain_;
  TempDir dir_;
  std::unique_ptr<Process> launcher_;
  std::shared_ptr<dds::Participant> participant_;
};

}  // namespace egomi::testing
