// CameraService (egomi_camera_svc): every configured camera on its camera/* topic.
//
// Per camera: a CameraGrabber thread whose callback fills a loaned sample of the topic's type
// (ImageHd for camera/head, ImageVga for the wrists; zero-copy under data-sharing, see
// Writer<T>::loan) and publishes it on the egomi.image profile, a health loop
// "camera.<name>" (rate, capture-to-publish latency; stall_s without frames stops the
// watchdog pings) and error counters "<name>.<reason>" (open_failed, grab_failed, lost,
// dropped, exception, frame_too_large, publish_failed, stamp_not_monotonic).
//
// Simulated cameras follow state/ee (EePoseCache): camera/head the head camera pose, the
// wrists the TCPs; before the first state they render from their default pose; rejected
// states are counted as "state_ee_rejected". state/ee is subscribed only when a simulated
// camera needs it.
//
// The health message lists the cameras that are not streaming and why. A camera that does
// not open at start-up does not stop the service: it is retried with backoff.
//
// Threading: configure() and run() on the main thread; grab threads and the state/ee
// listener as described above; everything is joined before run() returns.
#pragma once

#include "capture_svc/camera/camera_config.hpp"
#include "services/dds/service_main.hpp"

namespace egomi::camera {

class CameraService final : public dds::Service {
 public:
  void configure(const config::Section& section) override;
  int run(dds::Node& node, ShutdownSignal& shutdown) override;

  const CameraServiceConfig& config() const { return config_; }

 private:
  CameraServiceConfig config_;
};

}  // namespace egomi::camera
