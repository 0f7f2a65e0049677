// egomi_demo_source: a stand-in for the robot's proprioception until the simulated robot
// exists. Publishes state/ee at rate_hz: both hands trace circles in front of the torso,
// grippers open and close, and the head camera pans left and right.
#include <spdlog/spdlog.h>

#include <cmath>

#include "services/core/clock.hpp"
#include "services/dds/service_main.hpp"
#include "services/dds/topics.hpp"
#include "services/math/ee_vector.hpp"
#include "services/math/se3.hpp"

namespace {

using egomi::math::EeSample;

class DemoSource final : public egomi::dds::Service {
 public:
  void configure(const egomi::config::Section& s) override {
    using egomi::config::Range;
    rate_hz_ = s.get<double>("rate_hz", 25.0, Range{1.0, 1000.0});
    period_s_ = s.get<double>("period_s", 4.0, Range::positive());
    radius_m_ = s.get<double>("hand_radius_m", 0.08, Range{0.0, 0.5});
    pan_rad_ = s.get<double>("head_pan_amplitude_rad", 0.5, Range{0.0, 1.5});
    layout_ = egomi::math::parse_rot6d_layout(s.one_of("rot6d_layout", {"columns", "rows"}, "columns"));
  }

  int run(egomi::dds::Node& node, egomi::ShutdownSignal& shutdown) override {
    auto writer = node.writer<egomi::msg::EeState>(std::string(egomi::dds::topics::kStateEe),
                                                   egomi::dds::QosProfile::kSensor);
    auto& loop = node.health().add_loop("publish", rate_hz_, 1.0);
    node.ready();
    spdlog::info("publishing {} at {} Hz", writer->topic_name(), rate_hz_);
    const int64_t period_ns = egomi::s_to_ns(1.0 / rate_hz_);
    int64_t next_ns = egomi::monotonic_ns();
    const int64_t start_ns = next_ns;
    uint32_t seq = 0;
    while (!shutdown.requested()) {
      const int64_t t0 = egomi::monotonic_ns();
      egomi::msg::EeState msg;
      msg.stamp_ns(egomi::realtime_ns());
      msg.seq(seq++);
      msg.layout(layout_ == egomi::math::Rot6dLayout::kColumns ? egomi::msg::ROT6D_COLUMNS
                                                               : egomi::msg::ROT6D_ROWS);
      const egomi::math::EeVector v = egomi::math::pack_ee(sample_at(egomi::ns_to_s(t0 - start_ns)), layout_);
      for (int i = 0; i < egomi::math::kEeDim; ++i) msg.ee()[static_cast<std::size_t>(i)] = v[i];
      if (!writer->write(msg)) node.health().errors().count("write_failed");
      loop.record(egomi::ns_to_s(egomi::monotonic_ns() - t0));
      next_ns += period_ns;
      shutdown.wait_for(egomi::ns_to_s(next_ns - egomi::monotonic_ns()));
    }
    return 0;
  }

 private:
  EeSample sample_at(double t_s) const {
    const double phase = 2.0 * M_PI * t_s / period_s_;
    EeSample s;
    s.X_WL = Eigen::Isometry3d::Identity();
    s.X_WR = Eigen::Isometry3d::Identity();
    s.X_WH = Eigen::Isometry3d::Identity();
    s.X_WL.translation() = Eigen::Vector3d(0.45, 0.25 + radius_m_ * std::cos(phase),
                                           0.9 + radius_m_ * std::sin(phase));
    s.X_WR.translation() = Eigen::Vector3d(0.45, -0.25 + radius_m_ * std::cos(phase),
                                           0.9 - radius_m_ * std::sin(phase));
    s.X_WL.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    s.X_WR.linear() = s.X_WL.linear();
    s.X_WH.translation() = Eigen::Vector3d(0.1, 0.0, 1.45);
    s.X_WH.linear() = egomi::math::yaw_rotation(pan_rad_ * std::sin(phase));
    s.grip_left = 0.5 + 0.5 * std::sin(phase);
    s.grip_right = 0.5 - 0.5 * std::sin(phase);
    return s;
  }

  double rate_hz_ = 25.0;
  double period_s_ = 4.0;
  double radius_m_ = 0.08;
  double pan_rad_ = 0.5;
  egomi::math::Rot6dLayout layout_ = egomi::math::Rot6dLayout::kColumns;
};

}  // namespace

int main(int argc, char** argv) {
  DemoSource source;
  return egomi::dds::service_main(argc, argv, "demo_source",
                                  "EgoMI demo: synthetic end-effector state publisher", source);
}
