// egomi_status (`./egomi status`): a live table of every service seen on the `health` topic,
// redrawn once per second (clear + home on a terminal, one table after another otherwise);
// a service whose latest health is older than --stale-s shows LOST and stays listed.
// --once collects for --wait-s (a little longer while a matched health writer has not sent its
// first sample yet), prints one table and exits 0.
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <map>
#include <mutex>

#include "deploy/launcher/status_table.hpp"
#include "services/core/clock.hpp"
#include "services/dds/lifecycle_name.hpp"
#include "services/dds/service_main.hpp"
#include "services/dds/topics.hpp"

namespace {

using egomi::dds::lifecycle_name;

namespace msg = egomi::msg;
using egomi::launch::HealthRecord;

HealthRecord to_record(const msg::Health& h) {
  HealthRecord r;
  r.service = h.service().to_string();
  r.host = h.host().to_string();
  r.pid = h.pid();
  r.state = lifecycle_name(h.state());
  r.uptime_s = h.uptime_s();
  for (const auto& l : h.loops()) {
    r.loops.push_back({l.name().to_string(), l.rate_hz(), l.target_rate_hz(), l.latency_p99_ms()});
  }
  for (const auto& e : h.errors()) {
    r.error_total += e.count();
    if (e.count() > r.top_error_count) {
      r.top_error_count = e.count();
      r.top_error = e.reason().to_string();
    }
  }
  r.message = h.message().to_string();
  r.received_ns = egomi::monotonic_ns();
  return r;
}

class StatusTool final : public egomi::dds::Service {
 public:
  void add_options(CLI::App& app) override {
    app.add_flag("--once", once_, "collect for --wait-s, print one table, exit");
    app.add_option("--wait-s", wait_s_, "how long --once listens")->capture_default_str()->check(CLI::PositiveNumber);
    app.add_option("--stale-s", stale_s_, "a service silent this long shows LOST")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
  }
  void configure(const egomi::config::Section&) override {}

  int run(egomi::dds::Node& node, egomi::ShutdownSignal& shutdown) override {
    const int64_t self = ::getpid();
    egomi::dds::ReaderCallbacks callbacks;
    callbacks.on_matched = [this](int count) { matched_writers_ = count; };
    auto reader = node.reader<msg::Health>(
        std::string(egomi::dds::topics::kHealth), egomi::dds::QosProfile::kSensor,
        [&](const msg::Health& h, const egomi::dds::SampleMeta&) {
          std::lock_guard lock(mutex_);
          if (h.pid() == self) {  // our own node's health: counted, not shown
            own_seen_ = true;
            return;
          }
          auto r = to_record(h);
          records_[r.service + "@" + r.host] = std::move(r);
        },
        {}, callbacks);
    node.ready();
    if (once_) {
      // --wait-s, then up to kMatchedGraceS more while a matched health writer (a service
      // whose discovery completed late) has not delivered its first sample yet.
      constexpr double kMatchedGraceS = 2.0;
      bool stop = shutdown.wait_for(wait_s_);
      for (int i = 0; !stop && i < static_cast<int>(kMatchedGraceS / 0.1) && missing_first_samples(); ++i) {
        stop = shutdown.wait_for(0.1);
      }
      std::fputs(table().c_str(), stdout);
      return 0;
    }
    const bool tty = ::isatty(STDOUT_FILENO) == 1;
    do {
      const std::string t = table();
      if (tty) std::fputs("\033[H\033[2J", stdout);
      std::fputs(t.c_str(), stdout);
      if (!tty) std::fputs("\n", stdout);
      std::fflush(stdout);
    } while (!shutdown.wait_for(1.0));
    return 0;
  }

 private:
  std::string table() {
    std::vector<HealthRecord> copy;
    {
      std::lock_guard lock(mutex_);
      for (const auto& [key, r] : records_) copy.push_back(r);
    }
    return egomi::launch::format_status_table(copy, egomi::monotonic_ns(), stale_s_);
  }

  bool missing_first_samples() {
    std::lock_guard lock(mutex_);
    return static_cast<int>(records_.size()) + (own_seen_ ? 1 : 0) < matched_writers_.load();
  }

  bool once_ = false;
  std::atomic<int> matched_writers_{0};
  bool own_seen_ = false;
  double wait_s_ = 2.5;
  double stale_s_ = 3.0;
  std::mutex mutex_;
  std::map<std::string, HealthRecord> records_;
};

}  // namespace

int main(int argc, char** argv) {
  StatusTool tool;
  return egomi::dds::service_main(argc, argv, "status", "EgoMI status: a live table of the health topic", tool);
}
