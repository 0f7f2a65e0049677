// egomi_topic: inspect the stack's topics from a terminal, like `ros2 topic`.
//   egomi_topic list                      the topic graph with types and QoS
//   egomi_topic echo TOPIC... [--count N] [--duration-s S]   print samples as they arrive
// Images and keyframe sets print their headers only.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <vector>

#include "services/core/clock.hpp"
#include "services/dds/lifecycle_name.hpp"
#include "services/dds/service_main.hpp"
#include "services/dds/topics.hpp"
#include "services/math/ee_vector.hpp"
#include "services/math/se3.hpp"

namespace {

using egomi::dds::lifecycle_name;

namespace msg = egomi::msg;
namespace topics = egomi::dds::topics;
using egomi::dds::QosProfile;

double age_ms(int64_t stamp_ns) { return static_cast<double>(egomi::realtime_ns() - stamp_ns) * 1e-6; }

std::string describe(const msg::EeState& m) {
  egomi::math::EeVector v;
  for (int i = 0; i < egomi::math::kEeDim; ++i) v[i] = m.ee()[static_cast<std::size_t>(i)];
  const auto layout = m.layout() == msg::ROT6D_ROWS ? egomi::math::Rot6dLayout::kRows
                                                    : egomi::math::Rot6dLayout::kColumns;
  const auto s = egomi::math::unpack_ee(v, layout);
  auto p = [](const Eigen::Isometry3d& X) {
    const Eigen::Vector3d t = X.translation();
    return fmt::format("({:+.3f},{:+.3f},{:+.3f})", t.x(), t.y(), t.z());
  };
  const Eigen::Vector3d x_head = s.X_WH.linear().col(0);
  return fmt::format("seq={} age={:.2f}ms L{} g={:.2f} R{} g={:.2f} H{} yaw={:+.1f}deg", m.seq(),
                     age_ms(m.stamp_ns()), p(s.X_WL), s.grip_left, p(s.X_WR), s.grip_right,
                     p(s.X_WH), std::atan2(x_head.y(), x_head.x()) * 180.0 / M_PI);
}

std::string describe(const msg::Health& m) {
  std::string out = fmt::format("{}@{} pid={} {} up={:.1f}s", m.service().to_string(), m.host().to_string(), m.pid(),
                                lifecycle_name(m.state()), m.uptime_s());
  for (const auto& l : m.loops()) {
    out += fmt::format(" | {}: {:.1f}/{:.0f} Hz p50={:.3f}ms p99={:.3f}ms overruns={}", l.name().to_string(),
                       l.rate_hz(), l.target_rate_hz(), l.latency_p50_ms(), l.latency_p99_ms(),
                       l.overruns());
  }
  for (const auto& e : m.errors()) out += fmt::format(" | {}={}", e.reason().to_string(), e.count());
  if (m.message().size() > 0) out += " | " + m.message().to_string();
  return out;
}

std::string describe(const msg::Prompt& m) { return "\"" + m.text().to_string() + "\""; }

std::string describe(const msg::RecorderCommand& m) {
  return fmt::format("{} by {}{}", m.command().to_string(), m.source().to_string(),
                     m.prompt().size() > 0 ? ": \"" + m.prompt().to_string() + "\"" : "");
}

std::string describe(const msg::DriverReset& m) {
  return fmt::format("reset {} by {}: {}", m.target().to_string(), m.source().to_string(),
                     m.reason().to_string());
}

std::string describe(const msg::EStop& m) {
  return fmt::format("{} by {}: {}", m.engaged() ? "ENGAGED" : "released", m.source().to_string(),
                     m.reason().to_string());
}

template <class T>
std::string describe(const T& m) {
  if constexpr (requires { m.width_px(); }) {
    return fmt::format("seq={} age={:.2f}ms {}x{}", m.seq(), age_ms(m.stamp_ns()), m.width_px(),
                       m.height_px());
  } else {
    return fmt::format("seq={} age={:.2f}ms", m.seq(), age_ms(m.stamp_ns()));
  }
}

struct TopicEntry {
  std::string name;
  std::string type;
  QosProfile qos;
};

std::vector<TopicEntry> topic_graph() {
  std::vector<TopicEntry> g = {
      {std::string(topics::kCameraHead), "ImageHd", QosProfile::kImage},
      {std::string(topics::kCameraWristLeft), "ImageVga", QosProfile::kImage},
      {std::string(topics::kCameraWristRight), "ImageVga", QosProfile::kImage},
      {std::string(topics::kVrFrame), "VrFrame", QosProfile::kSensor},
      {std::string(topics::kStateEe), "EeState", QosProfile::kSensor},
      {std::string(topics::kTargetEe), "EeTarget", QosProfile::kCommand},
      {std::string(topics::kSparksKeyframes), "KeyframeSet", QosProfile::kImage},
      {std::string(topics::kHealth), "Health", QosProfile::kSensor},
      {std::string(topics::kEStop), "EStop", QosProfile::kLatched},
      {std::string(topics::kPrompt), "Prompt", QosProfile::kLatched},
      {std::string(topics::kReset), "DriverReset", QosProfile::kCommand},
      {std::string(topics::kRecorderControl), "RecorderCommand", QosProfile::kCommand}};
  for (auto group : topics::kJointGroups) {
    g.push_back({topics::joint_state(group), "JointState", QosProfile::kSensor});
    g.push_back({topics::joint_command(group), "JointCommand", QosProfile::kCommand});
  }
  for (auto side : topics::kSides) {
    g.push_back({topics::gripper_command(side), "GripperCommand", QosProfile::kCommand});
    g.push_back({topics::gripper_state(side), "GripperState", QosProfile::kSensor});
  }
  return g;
}

class TopicTool final : public egomi::dds::Service {
 public:
  void add_options(CLI::App& app) override {
    app.require_subcommand(1);
    app.add_subcommand("list", "print the topic graph");
    auto* echo = app.add_subcommand("echo", "print samples of topics as they arrive");
    echo->add_option("topics", topics_, "relative topic names")->required();
    echo->add_option("--count", count_, "stop after this many samples in total (0: no limit)");
    echo->add_option("--duration-s", duration_s_, "stop after this long (0: until Ctrl-C)");
    app_ = &app;
  }
  void configure(const egomi::config::Section&) override {}

  int run(egomi::dds::Node& node, egomi::ShutdownSignal& shutdown) override {
    if (app_->got_subcommand("list")) {
      for (const auto& t : topic_graph()) {
        std::printf("%-28s %-15s %s\n", node.participant()->full_topic_name(t.name).c_str(),
                    t.type.c_str(), std::string(egomi::dds::profile_name(t.qos)).c_str());
      }
      return 0;
    }
    const auto graph = topic_graph();
    for (const auto& name : topics_) {
      const auto it = std::find_if(graph.begin(), graph.end(), [&](auto& e) { return e.name == name; });
      if (it == graph.end()) {
        spdlog::error("unknown topic '{}' (egomi_topic list shows them)", name);
        return 2;
      }
      subscribe(node, *it, shutdown);
    }
    node.ready();
    const int64_t end_ns = duration_s_ > 0 ? egomi::monotonic_ns() + egomi::s_to_ns(duration_s_) : 0;
    while (!shutdown.wait_for(0.05)) {
      if (end_ns != 0 && egomi::monotonic_ns() > end_ns) break;
    }
    readers_.clear();  // their callbacks reference `shutdown`, which dies with this call
    return 0;
  }

 private:
  template <class T>
  void add_reader(egomi::dds::Node& node, const TopicEntry& e, egomi::ShutdownSignal& shutdown) {
    readers_.push_back(node.reader<T>(e.name, e.qos, [this, name = e.name, &shutdown](
                                                         const T& m, const egomi::dds::SampleMeta&) {
      std::lock_guard lock(print_mutex_);
      std::printf("[%s] %s\n", name.c_str(), describe(m).c_str());
      std::fflush(stdout);
      if (count_ > 0 && ++printed_ >= count_) shutdown.request();
    }));
  }

  void subscribe(egomi::dds::Node& node, const TopicEntry& e, egomi::ShutdownSignal& shutdown) {
    if (e.type == "EeState") add_reader<msg::EeState>(node, e, shutdown);
    else if (e.type == "EeTarget") add_reader<msg::EeTarget>(node, e, shutdown);
    else if (e.type == "Health") add_reader<msg::Health>(node, e, shutdown);
    else if (e.type == "EStop") add_reader<msg::EStop>(node, e, shutdown);
    else if (e.type == "Prompt") add_reader<msg::Prompt>(node, e, shutdown);
    else if (e.type == "DriverReset") add_reader<msg::DriverReset>(node, e, shutdown);
    else if (e.type == "RecorderCommand") add_reader<msg::RecorderCommand>(node, e, shutdown);
    else if (e.type == "JointState") add_reader<msg::JointState>(node, e, shutdown);
    else if (e.type == "JointCommand") add_reader<msg::JointCommand>(node, e, shutdown);
    else if (e.type == "GripperCommand") add_reader<msg::GripperCommand>(node, e, shutdown);
    else if (e.type == "GripperState") add_reader<msg::GripperState>(node, e, shutdown);
    else if (e.type == "VrFrame") add_reader<msg::VrFrame>(node, e, shutdown);
    else if (e.type == "ImageHd") add_reader<msg::ImageHd>(node, e, shutdown);
    else if (e.type == "ImageVga") add_reader<msg::ImageVga>(node, e, shutdown);
    else if (e.type == "KeyframeSet") add_reader<msg::KeyframeSet>(node, e, shutdown);
  }

  CLI::App* app_ = nullptr;
  std::vector<std::string> topics_;
  uint64_t count_ = 0;
  double duration_s_ = 0.0;
  std::mutex print_mutex_;
  uint64_t printed_ = 0;
  std::vector<std::shared_ptr<void>> readers_;
};

}  // namespace

int main(int argc, char** argv) {
  TopicTool tool;
  return egomi::dds::service_main(argc, argv, "topic_echo", "EgoMI topic inspection", tool);
}
