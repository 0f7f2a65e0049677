// CameraService: see camera_service.hpp.
#include "capture_svc/camera/camera_service.hpp"

#include <spdlog/spdlog.h>

#include <memory>
#include <string>
#include <vector>

#include "capture_svc/camera/camera_factory.hpp"
#include "capture_svc/camera/camera_grabber.hpp"
#include "capture_svc/camera/ee_pose_cache.hpp"
#include "capture_svc/camera/image_message.hpp"
#include "egomi_msgs/Image.h"
#include "services/dds/topics.hpp"

namespace egomi::camera {

static_assert(msg::kImageHdMaxBytes == kImageHdBytes, "Image.idl's HD size class changed");
static_assert(msg::kImageVgaMaxBytes == kImageVgaBytes, "Image.idl's VGA size class changed");

namespace {

// `first` is the channel's own flag: the first frame logs which path the samples take.
template <class Image>
bool publish_image(dds::Writer<Image>& writer, const CameraFrame& frame, ErrorCounters::Counter& too_large,
                   ErrorCounters::Counter& publish_failed, bool& first) {
  auto loan = writer.loan();
  if (first) {
    first = false;
    spdlog::info("{}: {}", writer.topic_name(),
                 loan.is_loaned() ? "zero-copy loans (data-sharing)" : "heap samples (no loan: copy path)");
  }
  if (!fill_image(*loan, frame)) {
    too_large.increment();
    return false;
  }
  if (!writer.publish(std::move(loan))) {
    publish_failed.increment();
    return false;
  }
  return true;
}

// One camera's writer (of the topic's type) and grabber. The grabber goes first on
// destruction: its thread uses the writer.
struct Channel {
  std::unique_ptr<dds::Writer<msg::ImageHd>> hd;
  std::unique_ptr<dds::Writer<msg::ImageVga>> vga;
  std::unique_ptr<CameraGrabber> grabber;
  ~Channel() { grabber.reset(); }
};

double loop_rate_hz(const CameraConfig& c) {
  switch (c.kind) {
    case SourceKind::kV4l2:
    case SourceKind::kZed: return c.v4l2.fps;
    case SourceKind::kSim: return c.sim.fps;
    case SourceKind::kFile: return c.file.fps;  // 0 (the file's rate): event-driven
  }
  return 0.0;
}

}  // namespace

void CameraService::configure(const config::Section& section) {
  config_ = parse_camera_service_config(section);
}

int CameraService::run(dds::Node& node, ShutdownSignal& shutdown) {
  ErrorCounters& errors = node.health().errors();
  EePoseCache poses;
  std::unique_ptr<dds::Reader<msg::EeState>> state_reader;
  bool any_sim = false;
  for (const CameraConfig& c : config_.cameras) {
    any_sim = any_sim || (c.kind == SourceKind::kSim && c.sim_pose != PoseSource::kFixed);
  }
  if (any_sim) {
    ErrorCounters::Counter& rejected = errors.counter("state_ee_rejected");
    state_reader = node.reader<msg::EeState>(std::string(dds::topics::kStateEe), dds::QosProfile::kSensor,
                                             [&poses, &rejected](const msg::EeState& s, const dds::SampleMeta&) {
                                               if (!poses.update(s)) rejected.increment();
                                             });
  }

  std::vector<std::unique_ptr<Channel>> channels;
  for (const CameraConfig& c : config_.cameras) {
    auto ch = std::make_unique<Channel>();
    ErrorCounters::Counter& too_large = errors.counter(c.name + ".frame_too_large");
    ErrorCounters::Counter& publish_failed = errors.counter(c.name + ".publish_failed");
    CameraGrabber::FrameCallback publish;
    if (c.topic == dds::topics::kCameraHead) {
      ch->hd = node.writer<msg::ImageHd>(c.topic, dds::QosProfile::kImage);
      dds::Writer<msg::ImageHd>* w = ch->hd.get();
      publish = [w, &too_large, &publish_failed, first = true](const CameraFrame& f) mutable {
        return publish_image(*w, f, too_large, publish_failed, first);
      };
    } else {
      ch->vga = node.writer<msg::ImageVga>(c.topic, dds::QosProfile::kImage);
      dds::Writer<msg::ImageVga>* w = ch->vga.get();
      publish = [w, &too_large, &publish_failed, first = true](const CameraFrame& f) mutable {
        return publish_image(*w, f, too_large, publish_failed, first);
      };
    }
    PoseProvider pose;
    if (c.kind == SourceKind::kSim && c.sim_pose != PoseSource::kFixed) {
      const PoseSource which = c.sim_pose;
      pose = [&poses, which] { return poses.pose(which); };
    }
    const bool finite_file = c.kind == SourceKind::kFile && !c.file.loop;
    LoopMonitor& loop = node.health().add_loop("camera." + c.name, loop_rate_hz(c), finite_file ? 0.0 : c.stall_s);
    ch->grabber = std::make_unique<CameraGrabber>(make_camera_source(c, std::move(pose)), config_.grabber,
                                                  std::move(publish), errors, &loop);
    spdlog::info("camera '{}': {} source on {}", c.name, to_string(c.kind), c.topic);
    channels.push_back(std::move(ch));
  }

  node.ready();
  for (auto& ch : channels) ch->grabber->start();

  std::string last_message;
  while (!shutdown.wait_for(0.5)) {
    std::string message;
    for (const auto& ch : channels) {
      const CameraGrabber::State st = ch->grabber->state();
      if (st == CameraGrabber::State::kStreaming) continue;
      if (!message.empty()) message += "; ";
      message += ch->grabber->name() + ": " + CameraGrabber::state_name(st);
      const std::string error = ch->grabber->last_error();
      if (!error.empty()) message += " (" + error + ")";
    }
    if (message != last_message) {
      node.health().set_message(message);
      if (!message.empty()) spdlog::warn("cameras not streaming: {}", message);
      last_message = message;
    }
  }
  for (auto& ch : channels) ch->grabber->stop();
  channels.clear();
  state_reader.reset();
  node.health().set_state(msg::LIFECYCLE_FINALIZED);
  return 0;
}

}  // namespace egomi::camera
