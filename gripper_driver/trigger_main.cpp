// egomi_gripper_trigger: the drive-by-wire stand-in until capture_svc publishes from the VR
// triggers. Publishes GripperCommand on gripper/{side}/command at rate_hz, closure from a
// trigger value (0 released .. 1 pulled) through a dead band: closure = (t - d) / (1 - d),
// clamped (math::closure_from_trigger, the mapping capture_svc uses). The trigger follows
// a waveform (sine or square of period_s) for tests and demos.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "egomi_msgs/Gripper.h"
#include "services/core/clock.hpp"
#include "services/dds/service_main.hpp"
#include "services/dds/topics.hpp"
#include "services/math/trigger_mapping.hpp"

namespace {

class GripperTriggerService final : public egomi::dds::Service {
 public:
  void add_options(CLI::App& app) override {
    app.add_option("--side", side_, "left or right")->check(CLI::IsMember({"left", "right"}));
    app.add_option("--duration-s", duration_s_, "stop after this long (0: run until stopped)");
    app.add_option("--wait-readers", wait_readers_, "start once this many readers listen (up to 5 s)");
  }
  void configure(const egomi::config::Section& s) override {
    using egomi::config::Range;
    rate_hz_ = s.get<double>("rate_hz", 60.0, Range{1.0, 1000.0});
    period_s_ = s.get<double>("period_s", 2.0, Range::positive());
    waveform_ = s.one_of("waveform", {"sine", "square"}, "sine");
    dead_band_ = s.get<double>("dead_band", 0.05, Range{0.0, 0.5});
    speed_ = s.get<float>("speed", 1.0F, Range{0.0, 1.0});
    force_ = s.get<float>("force", 0.5F, Range{0.0, 1.0});
  }

  int run(egomi::dds::Node& node, egomi::ShutdownSignal& shutdown) override {
    auto writer = node.writer<egomi::msg::GripperCommand>(egomi::dds::topics::gripper_command(side_),
                                                          egomi::dds::QosProfile::kCommand);
    auto& loop = node.health().add_loop("publish", rate_hz_, 1.0);
    node.ready();
    // Start once the driver (and any tap) listens, so that a short run is not lost to discovery.
    if (!writer->wait_for_readers(wait_readers_, 5.0)) {
      spdlog::warn("only {} of {} readers after 5 s; publishing anyway", writer->matched_readers(), wait_readers_);
    }
    const int64_t period_ns = egomi::s_to_ns(1.0 / rate_hz_);
    const int64_t start_ns = egomi::monotonic_ns();
    int64_t next_ns = start_ns;
    uint32_t seq = 0;
    while (!shutdown.requested()) {
      const double t_s = egomi::ns_to_s(egomi::monotonic_ns() - start_ns);
      if (duration_s_ > 0 && t_s > duration_s_) break;
      const double phase = 2.0 * M_PI * t_s / period_s_;
      const double trigger = waveform_ == "sine" ? 0.5 - 0.5 * std::cos(phase) : (std::sin(phase) >= 0 ? 1.0 : 0.0);
      egomi::msg::GripperCommand c;
      c.stamp_ns(egomi::realtime_ns());
      c.seq(seq++);
      c.closure(static_cast<float>(egomi::math::closure_from_trigger(trigger, dead_band_)));
      c.speed(speed_);
      c.force(force_);
      if (!writer->write(c)) node.health().errors().count("write_failed");
      loop.record(0.0);
      next_ns += period_ns;
      shutdown.wait_for(egomi::ns_to_s(next_ns - egomi::monotonic_ns()));
    }
    return 0;
  }

 private:
  std::string side_ = "left";
  double duration_s_ = 0.0;
  int wait_readers_ = 1;
  double rate_hz_ = 60.0;
  double period_s_ = 2.0;
  std::string waveform_ = "sine";
  double dead_band_ = egomi::math::kDefaultTriggerDeadBand;
  float speed_ = 1.0F;
  float force_ = 0.5F;
};

}  // namespace

int main(int argc, char** argv) {
  GripperTriggerService service;
  return egomi::dds::service_main(argc, argv, "gripper_trigger",
                                  "Drive-by-wire stand-in: trigger waveform to gripper commands", service);
}
