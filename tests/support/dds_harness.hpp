// DDS loopback harness for integration tests and benchmarks:
//  - DomainLease: a domain id no other test on this host holds (flock on a lock file), so
//    tests run in parallel without seeing each other;
//  - ShmSnapshot: what a test left in /dev/shm (Fast DDS segments, port and data-sharing
//    files) compared with before it started; it holds the host-wide /dev/shm lock while it
//    lives, so that two test runs on one machine do not count each other's files;
//  - wait_until: poll a condition with a timeout (no sleep-and-hope);
//  - localhost_options: participant options on the localhost-only profile.
#pragma once

#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "services/dds/participant.hpp"

namespace egomi::testing {

class DomainLease {
 public:
  // Takes the first free id in [first, last]; throws when all are held.
  explicit DomainLease(uint32_t first = 100, uint32_t last = 200);
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  uint32_t id() const { return id_; }
  std::string str() const { return std::to_string(id_); }

 private:
  uint32_t id_ = 0;
  int fd_ = -1;
};

// The host-wide lock of /dev/shm accounting (flock on /tmp/egomi-dev-shm.lock, blocking).
// Within one ctest run the RESOURCE_LOCK dev_shm already serialises; this also covers two
// runs at once and benchmarks started by hand. tests/integration/demo_test.sh takes the
// same lock with flock(1).
class ShmLock {
 public:
  ShmLock();
  ~ShmLock();
  ShmLock(const ShmLock&) = delete;
  ShmLock& operator=(const ShmLock&) = delete;

 private:
  int fd_ = -1;
};

class ShmSnapshot {
 public:
  ShmSnapshot();  // takes the lock, then records the Fast DDS files present in /dev/shm
  // Fast DDS files present now that were not at construction.
  std::vector<std::string> added() const;
  // Removes added() (after a SIGKILL a process cannot clean up; tests do). Returns them.
  std::vector<std::string> remove_added() const;

 private:
  ShmLock lock_;
  std::set<std::string> before_;
};

bool wait_until(const std::function<bool()>& condition, double timeout_s,
                double poll_s = 0.005);

dds::ParticipantOptions localhost_options(uint32_t domain_id, const std::string& name);

}  // namespace egomi::testing
