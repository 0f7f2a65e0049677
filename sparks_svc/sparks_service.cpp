// The sparks_svc DDS wiring (sparks_service.hpp).
#include "sparks_svc/sparks_service.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>

#include "egomi_msgs/EndEffector.h"
#include "egomi_msgs/Image.h"
#include "egomi_msgs/Sparks.h"
#include "services/core/clock.hpp"
#include "services/dds/topics.hpp"
#include "sparks_svc/online_memory.hpp"

namespace egomi::sparks {
namespace {

msg::Rot6dLayout to_msg(math::Rot6dLayout layout) {
  return layout == math::Rot6dLayout::kColumns ? msg::ROT6D_COLUMNS : msg::ROT6D_ROWS;
}

void fill_pose(const HeadView& v, msg::Pose& pose) {
  pose.position_m().x(v.p_WH.x());
  pose.position_m().y(v.p_WH.y());
  pose.position_m().z(v.p_WH.z());
  Eigen::Quaterniond q = v.q_WH;
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  pose.orientation().x(q.x());
  pose.orientation().y(q.y());
  pose.orientation().z(q.z());
  pose.orientation().w(q.w());
}

}  // namespace

void SparksService::configure(const config::Section& section) {
  config_ = read_service_config(section);
}

int SparksService::run(dds::Node& node, ShutdownSignal& shutdown) {
  auto& health = node.health();
  auto& loop = health.add_loop("step", config_.rate_hz, 0.0);  // no frames is not a stall
  auto& no_pose = health.errors().counter("no_pose");
  auto& non_finite = health.errors().counter("non_finite_pose");
  auto& bad_image = health.errors().counter("bad_image");
  auto& stale_frame = health.errors().counter("stale_frame");
  auto& layout_mismatch = health.errors().counter("state_layout_mismatch");
  auto& inserted = health.errors().counter("keyframes_inserted");
  auto& write_failed = health.errors().counter("write_failed");

  auto writer = node.writer<msg::KeyframeSet>(std::string(dds::topics::kSparksKeyframes), dds::QosProfile::kImage);
  std::mutex mutex;
  uint32_t seq = 0;
  OnlineMemory::Counters seen;
  const auto publish = [&](const OnlineMemory& memory) {
    const int64_t t0 = monotonic_ns();
    auto loan = writer->loan();
    msg::KeyframeSet& set = *loan;
    set.stamp_ns(memory.current().stamp_ns);
    set.seq(seq++);
    set.count(static_cast<uint8_t>(memory.keyframe_count()));
    for (int i = 0; i < memory.keyframe_count(); ++i) {
      const StoredFrame& f = memory.keyframe(i);
      msg::Keyframe& kf = set.frames()[static_cast<std::size_t>(i)];
      kf.stamp_ns(f.stamp_ns);
      kf.source_seq(f.source_seq);
      fill_pose(f.view, kf.X_WC());
      kf.score(memory.keyframe_score(i));
      kf.width_px(f.width_px);
      kf.height_px(f.height_px);
      kf.step_bytes(f.step_bytes);
      kf.encoding(f.encoding);
      std::memcpy(kf.data().data(), f.pixels.data(), std::min(f.used_bytes(), kf.data().size()));
    }
    if (!writer->publish(std::move(loan))) write_failed.increment();
    if (seq == 1) spdlog::info("first sparks/keyframes set published");
    const OnlineMemory::Counters& c = memory.counters();
    no_pose.increment(c.no_pose - seen.no_pose);
    non_finite.increment(c.non_finite_pose - seen.non_finite_pose);
    inserted.increment(c.inserted - seen.inserted);
    seen = c;
    loop.record(ns_to_s(monotonic_ns() - t0));
  };
  OnlineMemory memory(config_, publish);
  spdlog::info("sparks: L {} K {} alpha {} fov {:.1f} deg delta {} m; {} MB of frame slots",
               config_.params.lookback_L, config_.params.keyframes_K, config_.params.alpha,
               config_.params.fov_rad * 180.0 / M_PI, config_.params.delta_m,
               static_cast<double>(memory.bytes_allocated()) / 1e6);

  const msg::Rot6dLayout layout = to_msg(config_.layout);
  bool first_pose = false, first_frame = false;  // guarded by mutex
  auto state_reader = node.reader<msg::EeState>(
      std::string(dds::topics::kStateEe), dds::QosProfile::kSensor,
      [&](const msg::EeState& s, const dds::SampleMeta&) {
        if (s.layout() != layout) {
          layout_mismatch.increment();
          return;
        }
        const HeadView view = head_view_from_ee(std::span<const double>(s.ee().data(), s.ee().size()), config_.layout);
        const std::lock_guard lock(mutex);
        if (!first_pose) spdlog::info("first state/ee sample (seq {})", s.seq());
        first_pose = true;
        memory.on_pose(s.stamp_ns(), view);
      });
  auto head_reader = node.reader<msg::ImageHd>(
      std::string(dds::topics::kCameraHead), dds::QosProfile::kImage,
      [&](const msg::ImageHd& img, const dds::SampleMeta&) {
        std::string error;
        const std::lock_guard lock(mutex);
        if (!first_frame) spdlog::info("first camera/head frame ({}x{}, seq {})", img.width_px(), img.height_px(), img.seq());
        first_frame = true;
        const uint64_t stale_before = memory.counters().stale_frame;
        if (!memory.on_frame(img.data().data(), img.data().size(), img.width_px(), img.height_px(),
                             img.step_bytes(), img.encoding(), img.stamp_ns(), img.seq(), &error)) {
          if (memory.counters().stale_frame != stale_before) {
            stale_frame.increment();
            spdlog::debug("camera/head seq {}: {}", img.seq(), error);
          } else {
            bad_image.increment();
            spdlog::warn("camera/head seq {}: {}", img.seq(), error);
          }
        }
      });
  node.ready();
  while (!shutdown.wait_for(1.0)) {
  }
  return 0;
}

}  // namespace egomi::sparks
