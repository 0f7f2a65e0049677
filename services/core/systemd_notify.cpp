// Implementation of SystemdNotifier on libsystemd's sd_notify.
#include "services/core/systemd_notify.hpp"

#include <systemd/sd-daemon.h>

#include <cstdint>

namespace egomi {

SystemdNotifier::SystemdNotifier() {
  uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) {
    watchdog_period_s_ = static_cast<double>(usec) * 1e-6;
  }
}

void SystemdNotifier::ready() const { sd_notify(0, "READY=1"); }
void SystemdNotifier::stopping() const { sd_notify(0, "STOPPING=1"); }
void SystemdNotifier::status(const std::string& text) const {
  sd_notify(0, ("STATUS=" + text).c_str());
}
void SystemdNotifier::watchdog_ping() const { sd_notify(0, "WATCHDOG=1"); }

}  // namespace egomi
