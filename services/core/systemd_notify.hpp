// sd_notify integration: READY=1 once a service is up, STATUS= lines, WATCHDOG=1 pings and
// STOPPING=1. Every call is a no-op when the process is not run by systemd (no
// NOTIFY_SOCKET), so services call them unconditionally.
#pragma once

#include <optional>
#include <string>

namespace egomi {

class SystemdNotifier {
 public:
  SystemdNotifier();

  void ready() const;
  void stopping() const;
  void status(const std::string& text) const;
  void watchdog_ping() const;

  // The unit's WatchdogSec as seconds, when the watchdog is enabled for this process.
  std::optional<double> watchdog_period_s() const { return watchdog_period_s_; }

 private:
  std::optional<double> watchdog_period_s_;
};

}  // namespace egomi
