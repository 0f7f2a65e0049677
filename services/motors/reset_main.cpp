// egomi_motor_reset (`./egomi motor-reset [--group NAME|all]`): the explicit way out of a
// motor chain's error state (the drivers never re-enable on their own). Publishes a
// DriverReset on system/reset, repeated until the group's driver shows it has left the error
// state, then waits until joints/{group}/state reports ACTIVE again. Exit 0 when every
// watched group is active, 1 on timeout. After the reset a chain damps until its next command.
#include <spdlog/spdlog.h>

#include <atomic>
#include <deque>
#include <mutex>
#include <set>

#include "egomi_msgs/Joints.h"
#include "egomi_msgs/Reset.h"
#include "services/core/clock.hpp"
#include "services/dds/service_main.hpp"
#include "services/dds/topics.hpp"

namespace {

constexpr double kResendS = 0.5;

class MotorResetService final : public egomi::dds::Service {
 public:
  void add_options(CLI::App& app) override {
    app.add_option("--group", group_, "joint group to reset (neck, neck_gripper, torso, arm_left, arm_right) or all");
    app.add_option("--timeout-s", timeout_s_, "how long to wait for the drivers");
    app.add_option("--reason", reason_, "recorded in the drivers' logs");
  }
  void configure(const egomi::config::Section& s) override {
    timeout_s_ = s.get<double>("timeout_s", timeout_s_, egomi::config::Range::positive());
  }

  int run(egomi::dds::Node& node, egomi::ShutdownSignal& shutdown) override {
    using egomi::msg::JointState;
    std::vector<std::string> groups;
    if (group_ == "all") {
      for (auto g : egomi::dds::topics::kJointGroups) groups.emplace_back(g);
      groups.emplace_back("neck_gripper");
    } else {
      groups.push_back(group_);
    }
    std::mutex mutex;
    std::set<std::string> seen, in_error, active;
    std::atomic<bool> sent{false};
    std::deque<std::unique_ptr<egomi::dds::Reader<JointState>>> readers;
    for (const auto& g : groups) {
      readers.push_back(node.reader<JointState>(
          egomi::dds::topics::joint_state(g), egomi::dds::QosProfile::kSensor,
          [&, g](const JointState& s, const egomi::dds::SampleMeta&) {
            std::lock_guard lock(mutex);
            seen.insert(g);
            if (s.driver_state() == egomi::msg::LIFECYCLE_ERROR) {
              in_error.insert(g);
              active.erase(g);
            } else if (sent && s.driver_state() == egomi::msg::LIFECYCLE_ACTIVE) {
              in_error.erase(g);
              active.insert(g);
            }
          }));
    }
    auto writer = node.writer<egomi::msg::DriverReset>(std::string(egomi::dds::topics::kReset),
                                                       egomi::dds::QosProfile::kCommand);
    node.ready();
    if (!writer->wait_for_readers(1, timeout_s_)) {
      spdlog::error("no driver subscribed to {} within {} s", writer->topic_name(), timeout_s_);
      return 1;
    }
    const auto done = [&] {
      std::lock_guard lock(mutex);
      if (seen.empty()) return false;
      for (const auto& g : seen) {
        if (!active.count(g)) return false;
      }
      return true;
    };
    egomi::msg::DriverReset r;
    r.target(group_);
    r.source("egomi_motor_reset");
    r.reason(reason_);
    sent = true;
    const int64_t end_ns = egomi::monotonic_ns() + egomi::s_to_ns(timeout_s_);
    int64_t next_send_ns = 0;
    uint32_t seq = 0;
    while (!done() && !shutdown.requested() && egomi::monotonic_ns() < end_ns) {
      bool resend = false;
      {
        std::lock_guard lock(mutex);
        resend = seen.empty() || !in_error.empty();
      }
      // A volatile reader that matched late misses a sample: repeat while a group is still in
      // error (a driver ignores a reset outside the error state, so a repeat is harmless).
      if (resend && egomi::monotonic_ns() >= next_send_ns) {
        r.stamp_ns(egomi::realtime_ns());
        r.seq(seq++);
        writer->write(r);
        next_send_ns = egomi::monotonic_ns() + egomi::s_to_ns(kResendS);
      }
      shutdown.wait_for(0.02);
    }
    if (!done()) {
      std::lock_guard lock(mutex);
      spdlog::error("reset of '{}' not confirmed within {} s ({} group(s) heard, {} still in error)", group_,
                    timeout_s_, seen.size(), in_error.size());
      return 1;
    }
    spdlog::info("reset of '{}' done: every group heard is active (damping until its next command)", group_);
    return 0;
  }

 private:
  std::string group_ = "all";
  std::string reason_ = "operator reset";
  double timeout_s_ = 10.0;
};

}  // namespace

int main(int argc, char** argv) {
  MotorResetService service;
  return egomi::dds::service_main(argc, argv, "motor_reset",
                                  "Reset a motor chain out of its error state (explicit re-enable)", service);
}
