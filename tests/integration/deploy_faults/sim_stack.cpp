// SimStack: see sim_stack.hpp.
#include "tests/integration/deploy_faults/sim_stack.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace egomi::testing {

namespace {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Waits for the host-wide lock of the simulated robot (tests/integration/deploy_launch too).
int lock_sim_robot() {
  const int fd = ::open("/tmp/egomi-sim-robot.lock", O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd >= 0) ::flock(fd, LOCK_EX);
  return fd;
}

}  // namespace

std::string SimStack::sim_config() { return std::string(EGOMI_SOURCE_DIR) + "/deploy/config/sim.yaml"; }

SimStack::SimStack(double up_timeout_s, const std::string& slow_restart_unit, double restart_s)
    : sim_lock_fd_(lock_sim_robot()), domain_(), dir_("egomi_faults") {
  std::string share = std::string(EGOMI_SOURCE_DIR) + "/deploy";
  if (!slow_restart_unit.empty()) {
    const auto copy = std::filesystem::path(dir_.path()) / "share";
    std::filesystem::create_directories(copy);
    for (const char* sub : {"roles", "systemd", "config"}) {
      std::filesystem::copy(share + "/" + sub, copy / sub, std::filesystem::copy_options::recursive);
    }
    const auto unit = copy / "systemd" / slow_restart_unit;
    std::string text = read_file(unit);
    const auto at = text.find("RestartSec=");
    if (at == std::string::npos) throw std::runtime_error(slow_restart_unit + " has no RestartSec=");
    text.replace(at, text.find('\n', at) - at, "RestartSec=" + std::to_string(restart_s) + "s");
    std::ofstream(unit) << text;
    share = copy.string();
  }
  launcher_ = std::make_unique<Process>(
      project_binary("egomi_launch"),
      std::vector<std::string>{"--sim", "--share", share, "--config", sim_config(),
                               "--quiet", "--log-dir", (std::filesystem::path(dir_.path()) / "logs").string(), "--domain", domain_.str()});
  const bool up = wait_until(
      [&] {
        const auto state = read_file(std::filesystem::path(dir_.path()) / "logs" / "launch.json");
        return state.find("\"phase\": \"up\"") != std::string::npos || !launcher_->running();
      },
      up_timeout_s, 0.1);
  if (!up || !launcher_->running()) {
    throw std::runtime_error("the simulated stack did not come up:\n" + launcher_output());
  }
  participant_ = dds::Participant::create(localhost_options(domain_.id(), "fault_test"));
}

SimStack::~SimStack() {
  participant_.reset();
  if (launcher_ && launcher_->running()) launcher_->terminate(60.0);
  launcher_.reset();
  if (sim_lock_fd_ >= 0) ::close(sim_lock_fd_);
}

pid_t SimStack::pid_of(const std::string& unit) const {
  const std::string text = read_file(std::filesystem::path(dir_.path()) / "logs" / "launch.json");
  if (text.empty()) return -1;
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) return -1;  // caught between writes: the caller polls
  for (const auto& u : j["units"]) {
    if (u["unit"] == unit) return u["pid"].get<pid_t>();
  }
  return -1;
}

pid_t SimStack::wait_for_new_pid(const std::string& unit, pid_t old_pid, double timeout_s) const {
  pid_t found = -1;
  wait_until([&] {
    const pid_t p = pid_of(unit);
    if (p > 0 && p != old_pid) found = p;
    return found > 0;
  }, timeout_s, 0.05);
  return found;
}

std::optional<int> SimStack::stop(double timeout_s) {
  participant_.reset();
  return launcher_->terminate(timeout_s);
}

bool SimStack::send_to_unit(const std::string& name, const std::string& line) const {
  const std::string fifo = (std::filesystem::path(dir_.path()) / "logs" / (name + ".stdin")).string();
  const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
  if (fd < 0) return false;
  const std::string text = line + "\n";
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::close(fd);
  return ok;
}

std::string SimStack::launcher_output() const { return launcher_->stdout_text() + launcher_->stderr_text(); }

std::string SimStack::unit_log(const std::string& unit) const {
  std::string name = unit.substr(0, unit.rfind('.'));
  return read_file(std::filesystem::path(dir_.path()) / "logs" / (name + ".log"));
}

}  // namespace egomi::testing
