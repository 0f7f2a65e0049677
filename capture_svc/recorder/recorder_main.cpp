// egomi_recorder_svc: the raw episode recorder on DDS. Subscribes camera/head (ImageHd),
// camera/wrist_left|right (ImageVga), vr/frame, gripper/{left,right}/state, state/ee and
// policy/prompt, and records them through EpisodeRecorder into
// <output_dir>/episode_<UTC>_<seq>/ (docs/raw_episode.md). Episodes start and stop from a
// controller button (an edge in vr/frame), a RecorderCommand on recorder/control, or
// `egomi_record` over a Unix socket.
// Health: the lifecycle (ERROR after an episode failed on a write, until the next start),
// a message with the running episode's counters, and counters frames_dropped_<camera>,
// frames_rejected_<camera>, episode_failed, episode_completed.
// Wiring only: configuration, node, readers, loop.
#include <spdlog/spdlog.h>

#include <array>
#include <atomic>
#include <map>
#include <mutex>

#include "capture_svc/recorder/button_edge.hpp"
#include "capture_svc/recorder/control_socket.hpp"
#include "capture_svc/recorder/episode_recorder.hpp"
#include "capture_svc/recorder/recording_control.hpp"
#include "egomi_msgs/EndEffector.h"
#include "egomi_msgs/Gripper.h"
#include "egomi_msgs/Image.h"
#include "egomi_msgs/Prompt.h"
#include "egomi_msgs/Recorder.h"
#include "egomi_msgs/Vr.h"
#include "services/core/clock.hpp"
#include "services/dds/service_main.hpp"
#include "services/dds/topics.hpp"

namespace {

namespace rec = egomi::recorder;
using egomi::config::Range;
using egomi::config::Section;

rec::PoseSample pose_of(const egomi::msg::Pose& p) {
  rec::PoseSample s;
  s.position_m = {p.position_m().x(), p.position_m().y(), p.position_m().z()};
  s.orientation_xyzw = {p.orientation().x(), p.orientation().y(), p.orientation().z(), p.orientation().w()};
  return s;
}

rec::VrControllerSample controller_of(const egomi::msg::VrController& c) {
  rec::VrControllerSample s;
  s.X_VG = pose_of(c.X_VG());
  s.trigger = c.trigger();
  s.squeeze = c.squeeze();
  s.buttons = c.buttons();
  s.thumbstick = c.thumbstick();
  s.tracked = c.tracked();
  return s;
}

rec::PoseSample read_pose(const Section& s, const std::string& key) {
  rec::PoseSample p;
  const Section c = s.optional_child(key);
  p.position_m = c.get<std::array<double, 3>>("position_m", p.position_m);
  p.orientation_xyzw = c.get<std::array<double, 4>>("orientation_xyzw", p.orientation_xyzw);
  return p;
}

class RecorderService final : public egomi::dds::Service {
 public:
  void configure(const Section& s) override {
    options_.output_dir = s.get<std::string>("output_dir", "/var/lib/egomi/episodes");
    socket_path_ = s.get<std::string>("control_socket", "/tmp/egomi_recorder.sock");
    default_prompt_ = s.get<std::string>("default_prompt", "");
    options_.queue_frames = s.get<uint32_t>("queue_frames", 8, Range{1, 256});
    options_.flush_period_s = s.get<double>("flush_period_s", 0.2, Range{0.01, 5.0});
    const Section enc = s.optional_child("encoder");
    options_.encoder.preset = enc.one_of("preset", {"ultrafast", "superfast", "veryfast", "faster", "fast",
                                                    "medium", "slow"}, "veryfast");
    options_.encoder.crf = enc.get<int>("crf", 23, Range{0, 51});
    options_.encoder.threads = enc.get<int>("threads", 1, Range{0, 16});
    options_.encoder.gop_frames = enc.get<int>("gop_frames", 0, Range{0, 600});
    const Section cams = s.optional_child("cameras");
    for (const char* name : {"head", "wrist_left", "wrist_right"}) {
      const Section c = cams.optional_child(name);
      const bool enabled = c.get<bool>("enabled", true);
      const double fps = c.get<double>("fps", 30.0, Range::positive());
      if (enabled) options_.cameras.push_back({name, fps, 0, 0});
    }
    const Section button = s.optional_child("button");
    button_enabled_ = button.get<bool>("enabled", true);
    button_hand_ = button.one_of("hand", {"left", "right"}, "right");
    button_index_ = button.get<int>("index", 4, Range{0, 31});
    button_debounce_s_ = button.get<double>("debounce_s", 0.5, Range::non_negative());
    const Section cal = s.optional_child("calibration");
    rig_.source = cal.get<std::string>("source", cal.keys().empty() ? "identity" : "config");
    rig_.X_GF_left = read_pose(cal, "X_GF_left");
    rig_.X_GF_right = read_pose(cal, "X_GF_right");
    rig_.X_FT_left = read_pose(cal, "X_FT_left");
    rig_.X_FT_right = read_pose(cal, "X_FT_right");
    rig_.X_HC = read_pose(cal, "X_HC");
  }

  int run(egomi::dds::Node& node, egomi::ShutdownSignal& shutdown) override {
    namespace topics = egomi::dds::topics;
    using egomi::dds::QosProfile;
    auto& health = node.health();
    auto& errors = health.errors();
    auto& failed_count = errors.counter("episode_failed");
    auto& completed_count = errors.counter("episode_completed");
    std::map<std::string, egomi::ErrorCounters::Counter*> dropped_counters;
    std::map<std::string, egomi::ErrorCounters::Counter*> rejected_counters;
    for (const auto& c : options_.cameras) {
      dropped_counters[c.name] = &errors.counter("frames_dropped_" + c.name);
      rejected_counters[c.name] = &errors.counter("frames_rejected_" + c.name);
    }
    std::mutex seen_mutex;
    std::map<std::string, std::pair<uint64_t, uint64_t>> seen;  // dropped, rejected already counted
    const auto count_deltas = [&](const rec::RecorderStatus& st) {
      std::lock_guard lock(seen_mutex);
      for (const auto& [name, k] : st.cameras) {
        auto& [d, r] = seen[name];
        if (k.dropped > d) dropped_counters[name]->increment(k.dropped - d);
        if (k.rejected > r) rejected_counters[name]->increment(k.rejected - r);
        d = k.dropped;
        r = k.rejected;
      }
    };

    rec::EpisodeRecorder recorder(options_);
    rec::RecordingControl control(recorder, rig_, default_prompt_, [&](const rec::StopResult& r) {
      count_deltas(r.last);
      {
        std::lock_guard lock(seen_mutex);
        seen.clear();
      }
      if (r.complete) {
        completed_count.increment();
        health.set_message("idle; last episode complete: " + r.path);
      } else {
        failed_count.increment();
        health.set_state(egomi::msg::LIFECYCLE_ERROR);
        health.set_message("error: episode " + r.episode + " incomplete (" + r.path + "): " + r.error);
      }
    });
    rec::ControlSocket socket(socket_path_, [&](const std::string& line) {
      const std::string reply = control.handle_request(line, "cli");
      if (recorder.recording() && recorder.status().state == rec::RecorderState::kRecording) {
        health.set_state(egomi::msg::LIFECYCLE_ACTIVE);
      }
      return reply;
    });

    // recorder/control: the same commands as egomi_record, from any DDS participant.
    auto& bad_command = health.errors().counter("control_bad_command");
    auto control_reader = node.reader<egomi::msg::RecorderCommand>(
        std::string(egomi::dds::topics::kRecorderControl), egomi::dds::QosProfile::kCommand,
        [&](const egomi::msg::RecorderCommand& c, const egomi::dds::SampleMeta&) {
          const std::string command = c.command().to_string();
          const std::string source = c.source().size() > 0 ? c.source().to_string() : "topic";
          nlohmann::json reply;
          if (command == "start") {
            reply = control.start(source, c.prompt().size() > 0 ? std::optional<std::string>(c.prompt().to_string())
                                                                : std::nullopt);
          } else if (command == "stop") {
            reply = control.stop(source);
          } else if (command == "toggle") {
            reply = control.toggle(source);
          } else {
            bad_command.increment();
            spdlog::warn("recorder: unknown command '{}' on {} from {}", command, egomi::dds::topics::kRecorderControl,
                         source);
            return;
          }
          if (reply.value("ok", false) && reply.value("state", "") == "recording") {
            health.set_state(egomi::msg::LIFECYCLE_ACTIVE);
          }
          spdlog::info("recorder: {} from {} ({}): {}", command, source, egomi::dds::topics::kRecorderControl,
                       reply.dump());
        });

    std::atomic<int> toggles{0};
    rec::ButtonEdge edge(button_index_, button_debounce_s_);
    const bool right_hand = button_hand_ == "right";

    auto head = node.reader<egomi::msg::ImageHd>(
        std::string(topics::kCameraHead), QosProfile::kImage,
        [&](const egomi::msg::ImageHd& m, const egomi::dds::SampleMeta&) { add_image(recorder, "head", m); });
    auto wrist_left = node.reader<egomi::msg::ImageVga>(
        std::string(topics::kCameraWristLeft), QosProfile::kImage,
        [&](const egomi::msg::ImageVga& m, const egomi::dds::SampleMeta&) { add_image(recorder, "wrist_left", m); });
    auto wrist_right = node.reader<egomi::msg::ImageVga>(
        std::string(topics::kCameraWristRight), QosProfile::kImage,
        [&](const egomi::msg::ImageVga& m, const egomi::dds::SampleMeta&) { add_image(recorder, "wrist_right", m); });
    auto vr = node.reader<egomi::msg::VrFrame>(
        std::string(topics::kVrFrame), QosProfile::kSensor,
        [&](const egomi::msg::VrFrame& m, const egomi::dds::SampleMeta&) {
          const uint32_t buttons = right_hand ? m.right().buttons() : m.left().buttons();
          if (button_enabled_ && edge.update(buttons, egomi::monotonic_ns())) toggles.fetch_add(1);
          rec::VrSample s;
          s.stamp_ns = m.stamp_ns();
          s.display_time_ns = m.display_time_ns();
          s.seq = m.seq();
          s.X_VH = pose_of(m.X_VH());
          s.head_tracked = m.head_tracked();
          s.left = controller_of(m.left());
          s.right = controller_of(m.right());
          recorder.add_vr(s);
        });
    std::vector<std::unique_ptr<egomi::dds::Reader<egomi::msg::GripperState>>> grippers;
    for (const auto side : {rec::Side::kLeft, rec::Side::kRight}) {
      grippers.push_back(node.reader<egomi::msg::GripperState>(
          topics::gripper_state(side == rec::Side::kLeft ? "left" : "right"), QosProfile::kSensor,
          [&recorder, side](const egomi::msg::GripperState& m, const egomi::dds::SampleMeta&) {
            rec::GripperSample s;
            s.stamp_ns = m.stamp_ns();
            s.seq = m.seq();
            s.closure = m.closure();
            s.current_A = m.current_A();
            s.object = static_cast<uint8_t>(m.object());
            s.fault_code = m.fault_code();
            s.activated = m.activated();
            recorder.add_gripper(side, s);
          }));
    }
    auto ee = node.reader<egomi::msg::EeState>(
        std::string(topics::kStateEe), QosProfile::kSensor,
        [&](const egomi::msg::EeState& m, const egomi::dds::SampleMeta&) {
          rec::EeSample s;
          s.stamp_ns = m.stamp_ns();
          s.seq = m.seq();
          s.rot6d_layout = static_cast<uint8_t>(m.layout());
          s.ee = m.ee();
          recorder.add_ee(s);
        });
    auto prompt = node.reader<egomi::msg::Prompt>(
        std::string(topics::kPrompt), QosProfile::kLatched,
        [&](const egomi::msg::Prompt& m, const egomi::dds::SampleMeta&) { control.set_prompt(m.text().to_string()); });

    auto& loop = health.add_loop("control", 20.0, 5.0);
    node.ready();
    health.set_message("idle");
    spdlog::info("recorder: output {}, control socket {}, button {} {} index {}", options_.output_dir, socket_path_,
                 button_enabled_ ? "on" : "off", button_hand_, button_index_);
    while (!shutdown.wait_for(0.05)) {
      const int64_t t0 = egomi::monotonic_ns();
      for (int n = toggles.exchange(0); n > 0; --n) {
        const auto reply = control.toggle("button");
        if (reply.value("ok", false) && reply.value("state", "") == "recording") {
          health.set_state(egomi::msg::LIFECYCLE_ACTIVE);
        }
      }
      control.stop_if_failed();
      const rec::RecorderStatus st = recorder.status();
      if (st.state == rec::RecorderState::kRecording) {
        count_deltas(st);
        std::string msg = "recording " + st.episode + ":";
        for (const auto& [name, k] : st.cameras) {
          msg += " " + name + " " + std::to_string(k.encoded) + " frames " + std::to_string(k.dropped) + " dropped;";
        }
        msg += " vr " + std::to_string(st.streams.vr_rows) + " rows";
        health.set_message(msg);
      }
      loop.record(egomi::ns_to_s(egomi::monotonic_ns() - t0));
    }
    control.stop("shutdown");
    health.set_state(egomi::msg::LIFECYCLE_FINALIZED);
    return 0;
  }

 private:
  template <class Image>
  static void add_image(rec::EpisodeRecorder& recorder, const char* camera, const Image& m) {
    rec::FrameView f;
    f.data = m.data().data();
    f.width_px = m.width_px();
    f.height_px = m.height_px();
    f.step_bytes = m.step_bytes();
    f.format = static_cast<rec::PixelFormat>(m.encoding());
    f.stamp_ns = m.stamp_ns();
    if (m.encoding() > 2 || static_cast<std::size_t>(m.height_px()) * m.step_bytes() > m.data().size()) {
      f.data = nullptr;  // rejected and counted by the recorder
    }
    recorder.add_frame(camera, f);
  }

  rec::RecorderOptions options_;
  std::string socket_path_;
  std::string default_prompt_;
  bool button_enabled_ = true;
  std::string button_hand_ = "right";
  int button_index_ = 4;
  double button_debounce_s_ = 0.5;
  rec::RigCalibration rig_;
};

}  // namespace

int main(int argc, char** argv) {
  RecorderService service;
  return egomi::dds::service_main(argc, argv, "recorder", "Raw episode recorder (cameras, poses, grippers)",
                                  service);
}
