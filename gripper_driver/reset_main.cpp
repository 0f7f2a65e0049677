// egomi_gripper_reset (`./egomi gripper-reset [--side left|right]`): the explicit
// re-activation after a major gripper fault. Publishes one GripperCommand with reactivate
// set on gripper/{side}/command once the driver is matched (repeated until the driver shows
// the activation under way), then waits until the
// driver's state has gone through activation (INACTIVE) back to ACTIVE and activated.
// Exit 0 when it has, 1 on timeout. Re-activation sweeps the fingers: a held object drops.
#include <spdlog/spdlog.h>

#include <atomic>

#include "egomi_msgs/Gripper.h"
#include "services/core/clock.hpp"
#include "services/dds/service_main.hpp"
#include "services/dds/topics.hpp"

namespace {

constexpr double kResendS = 0.5;

class GripperResetService final : public egomi::dds::Service {
 public:
  void add_options(CLI::App& app) override {
    app.add_option("--side", side_, "left or right")->check(CLI::IsMember({"left", "right"}));
    app.add_option("--timeout-s", timeout_s_, "how long to wait for the driver");
  }
  void configure(const egomi::config::Section& s) override {
    timeout_s_ = s.get<double>("timeout_s", timeout_s_, egomi::config::Range::positive());
  }

  int run(egomi::dds::Node& node, egomi::ShutdownSignal& shutdown) override {
    using egomi::msg::GripperState;
    std::atomic<bool> sent{false}, saw_inactive{false}, done{false};
    auto reader = node.reader<GripperState>(
        egomi::dds::topics::gripper_state(side_), egomi::dds::QosProfile::kSensor,
        [&](const GripperState& s, const egomi::dds::SampleMeta&) {
          if (!sent) return;
          // Activating: INACTIVE without the "not_activated" of a driver still waiting.
          if (s.driver_state() == egomi::msg::LIFECYCLE_INACTIVE && s.fault_name().size() == 0) saw_inactive = true;
          if (saw_inactive && s.driver_state() == egomi::msg::LIFECYCLE_ACTIVE && s.activated()) done = true;
        });
    auto writer = node.writer<egomi::msg::GripperCommand>(egomi::dds::topics::gripper_command(side_),
                                                          egomi::dds::QosProfile::kCommand);
    node.ready();
    if (!writer->wait_for_readers(1, timeout_s_)) {
      spdlog::error("no gripper driver subscribed to {} within {} s", writer->topic_name(), timeout_s_);
      return 1;
    }
    reader->wait_for_writers(1, timeout_s_);
    // A volatile reader that has not matched the writer yet drops the sample, so the request
    // is repeated every resend_s until the driver shows the activation under way (the driver
    // ignores a request while it is already activating, so a repeat does no harm).
    egomi::msg::GripperCommand c;
    c.reactivate(true);
    sent = true;
    const int64_t end_ns = egomi::monotonic_ns() + egomi::s_to_ns(timeout_s_);
    int64_t next_send_ns = 0;
    uint32_t seq = 0;
    while (!done && !shutdown.requested() && egomi::monotonic_ns() < end_ns) {
      if (!saw_inactive && egomi::monotonic_ns() >= next_send_ns) {
        c.stamp_ns(egomi::realtime_ns());
        c.seq(seq++);
        writer->write(c);
        spdlog::info("re-activation requested on {}", writer->topic_name());
        next_send_ns = egomi::monotonic_ns() + egomi::s_to_ns(kResendS);
      }
      shutdown.wait_for(0.01);
    }
    if (!done) {
      spdlog::error("gripper {} did not come back ACTIVE within {} s", side_, timeout_s_);
      return 1;
    }
    spdlog::info("gripper {} re-activated", side_);
    return 0;
  }

 private:
  std::string side_ = "left";
  double timeout_s_ = 10.0;
};

}  // namespace

int main(int argc, char** argv) {
  GripperResetService service;
  return egomi::dds::service_main(argc, argv, "gripper_reset",
                                  "Re-activate a Robotiq gripper after a major fault", service);
}
