// Implementation of the DDS loopback harness.
#include "tests/support/dds_harness.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace egomi::testing {

namespace {

bool is_fastdds_file(const std::string& name) {
  return name.rfind("fastrtps_", 0) == 0 || name.rfind("fast_datasharing", 0) == 0 ||
         name.rfind("sem.fastrtps_", 0) == 0;
}

std::set<std::string> fastdds_files() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string name = e.path().filename().string();
    if (is_fastdds_file(name)) out.insert(name);
  }
  return out;
}

}  // namespace

DomainLease::DomainLease(uint32_t first, uint32_t last) {
  for (uint32_t id = first; id <= last; ++id) {
    const std::string path = "/tmp/egomi-dds-domain-" + std::to_string(id) + ".lock";
    const int fd = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      fd_ = fd;
      return;
    }
    close(fd);
  }
  throw std::runtime_error("no free DDS domain id in the test range");
}

DomainLease::~DomainLease() {
  if (fd_ >= 0) close(fd_);
}

ShmLock::ShmLock() {
  fd_ = open("/tmp/egomi-dev-shm.lock", O_CREAT | O_RDWR | O_CLOEXEC, 0666);
  if (fd_ < 0 || flock(fd_, LOCK_EX) != 0) {
    throw std::runtime_error(std::string("/tmp/egomi-dev-shm.lock: ") + std::strerror(errno));
  }
}

ShmLock::~ShmLock() {
  if (fd_ >= 0) close(fd_);
}

ShmSnapshot::ShmSnapshot() : before_(fastdds_files()) {}

std::vector<std::string> ShmSnapshot::added() const {
  std::vector<std::string> out;
  for (const auto& f : fastdds_files()) {
    if (before_.count(f) == 0) out.push_back(f);
  }
  return out;
}

std::vector<std::string> ShmSnapshot::remove_added() const {
  auto files = added();
  for (const auto& f : files) {
    std::error_code ec;
    std::filesystem::remove("/dev/shm/" + f, ec);
  }
  return files;
}

bool wait_until(const std::function<bool()>& condition, double timeout_s, double poll_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return condition();
    std::this_thread::sleep_for(std::chrono::duration<double>(poll_s));
  }
  return true;
}

dds::ParticipantOptions localhost_options(uint32_t domain_id, const std::string& name) {
  dds::ParticipantOptions o;
  o.name = name;
  o.domain_id = domain_id;
  o.profiles_file = dds::default_profiles_file();
  o.participant_profile = "egomi.localhost";
  return o;
}

}  // namespace egomi::testing
