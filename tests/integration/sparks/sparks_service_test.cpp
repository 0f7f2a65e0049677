// egomi_sparks_svc end to end, as a real process over loopback DDS: the test publishes
// state/ee and 1280x720 camera/head frames of a head looking left, back and around (with NaN
// head poses mixed in), one frame at a time, and every sparks/keyframes set must hold
// exactly the keyframes index_episode() computes offline for the same stream, with their
// downscaled 320x180 images, poses and stamps; the NaN poses are counted on health.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <map>
#include <mutex>

#include "egomi_msgs/EndEffector.h"
#include "egomi_msgs/Health.h"
#include "egomi_msgs/Image.h"
#include "egomi_msgs/Sparks.h"
#include "services/dds/reader.hpp"
#include "services/dds/topics.hpp"
#include "services/dds/writer.hpp"
#include "services/math/ee_vector.hpp"
#include "sparks_svc/head_view.hpp"
#include "sparks_svc/index_episode.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"
#include "tests/support/temp_dir.hpp"

namespace egomi::sparks {
namespace {

using testing::DomainLease;
using testing::Process;
using testing::ShmSnapshot;
using testing::wait_until;

constexpr int kFrames = 240;
constexpr int kL = 30, kK = 4;
constexpr int64_t kDtNs = 33'333'333;

struct ReceivedSet {
  std::vector<int64_t> seqs;
  std::vector<int> first_bytes;
  std::vector<std::pair<int, int>> sizes;
  std::vector<double> forward_y;  // from the published X_WC
};

math::EeVector ee_at(int i) {
  // Left (1.6 rad) and back in 3 s, a hold, then sweeps; NaN head every 29th frame.
  const double s = i / 30.0;
  const double yaw = s < 1.5 ? 1.6 * std::sin(M_PI * s / 3.0) : (s < 3.0 ? 1.6 * std::sin(M_PI * s / 3.0) : 0.6 * std::sin(2.0 * s));
  math::EeSample sample;
  sample.X_WH.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY())).toRotationMatrix();
  sample.X_WH.translation() = Eigen::Vector3d(0.1, 0.0, 1.45);
  math::EeVector v = math::pack_ee(sample, math::Rot6dLayout::kColumns);
  if (i % 29 == 28) v[math::kHeadRot6d] = std::numeric_limits<double>::quiet_NaN();
  return v;
}

TEST(SparksServiceTest, EverySetOverDdsIsTheOfflineMemoryOfTheSameStream) {
  const ShmSnapshot shm;
  const DomainLease domain;
  const testing::TempDir dir("egomi-sparks-svc");
  const std::string config = dir.file("sparks.yaml");
  std::ofstream(config) << "common:\n  dds: {health_period_s: 0.2}\n"
                           "sparks_svc:\n  selection: {lookback_L: " << kL << ", keyframes_K: " << kK << "}\n";
  {
    Process svc(testing::project_binary("egomi_sparks_svc"),
                {"--config", config, "--domain", domain.str(), "--log-level", "warn"});
    auto participant = dds::Participant::create(testing::localhost_options(domain.id(), "rig"));
    dds::Writer<msg::EeState> state(participant, std::string(dds::topics::kStateEe), dds::QosProfile::kSensor);
    dds::Writer<msg::ImageHd> head(participant, std::string(dds::topics::kCameraHead), dds::QosProfile::kImage);
    std::mutex mutex;
    std::map<int64_t, ReceivedSet> sets;  // by stamp of the step
    std::map<std::string, uint64_t> counters;
    dds::Reader<msg::KeyframeSet> reader(
        participant, std::string(dds::topics::kSparksKeyframes), dds::QosProfile::kImage,
        [&](const msg::KeyframeSet& set, const dds::SampleMeta&) {
          ReceivedSet r;
          for (int k = 0; k < set.count(); ++k) {
            const msg::Keyframe& kf = set.frames()[static_cast<std::size_t>(k)];
            r.seqs.push_back(kf.source_seq());
            r.first_bytes.push_back(kf.data()[0]);
            r.sizes.emplace_back(kf.width_px(), kf.height_px());
            const auto& q = kf.X_WC().orientation();
            r.forward_y.push_back(Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix()(1, 0));
          }
          const std::lock_guard lock(mutex);
          sets[set.stamp_ns()] = std::move(r);
        });
    dds::Reader<msg::Health> health(participant, std::string(dds::topics::kHealth), dds::QosProfile::kSensor,
                                    [&](const msg::Health& h, const dds::SampleMeta&) {
                                      if (h.service() != "sparks_svc") return;
                                      const std::lock_guard lock(mutex);
                                      for (const auto& e : h.errors()) counters[e.reason().to_string()] = e.count();
                                    });
    ASSERT_TRUE(head.wait_for_readers(1, 20.0)) << svc.stderr_text();
    ASSERT_TRUE(state.wait_for_readers(1, 20.0)) << svc.stderr_text();
    ASSERT_TRUE(reader.wait_for_writers(1, 20.0)) << svc.stderr_text();

    auto image = std::make_unique<msg::ImageHd>();
    image->width_px(1280);
    image->height_px(720);
    image->step_bytes(1280 * 3);
    image->encoding(msg::kPixelRgb8);
    std::vector<HeadView> views;
    const int64_t base_ns = 1'700'000'000'000'000'000;
    for (int i = 0; i < kFrames; ++i) {
      const int64_t stamp = base_ns + i * kDtNs;
      const math::EeVector v = ee_at(i);
      views.push_back(head_view_from_ee(std::span<const double>(v.data(), 29), math::Rot6dLayout::kColumns));
      msg::EeState s;
      s.stamp_ns(stamp);
      s.seq(static_cast<uint32_t>(i));
      s.layout(msg::ROT6D_COLUMNS);
      for (int k = 0; k < math::kEeDim; ++k) s.ee()[static_cast<std::size_t>(k)] = v[k];
      image->stamp_ns(stamp);
      image->seq(static_cast<uint32_t>(i));
      std::fill(image->data().begin(), image->data().begin() + 1280 * 720 * 3, static_cast<uint8_t>(i % 251));
      ASSERT_TRUE(state.write(s));
      ASSERT_TRUE(head.write(*image));
      const auto have = [&] {
        const std::lock_guard lock(mutex);
        return sets.count(stamp) > 0;
      };
      // Best effort (and the first frames may go out before the service's reader has matched
      // the writer): a sample lost is sent again with the same stamp, which the service takes
      // once (a repeated stamp is a stale_frame, not a new step).
      bool got = false;
      for (int attempt = 0; attempt < 20 && !got; ++attempt) {
        got = wait_until(have, 0.5);
        if (!got) {
          state.write(s);
          head.write(*image);
        }
      }
      ASSERT_TRUE(got) << "no keyframe set for frame " << i << "\n" << svc.stderr_text();
    }
    const std::vector<int64_t> offline = index_episode(views, [] {
      SparksParams p;
      p.lookback_L = kL;
      p.keyframes_K = kK;
      return p;
    }());
    int filled = 0;
    {
      const std::lock_guard lock(mutex);
      for (int i = 0; i < kFrames; ++i) {
        const ReceivedSet& r = sets.at(base_ns + i * kDtNs);
        std::vector<int64_t> expected;
        for (int k = 0; k < kK; ++k) {
          if (offline[static_cast<std::size_t>(i * kK + k)] >= 0) expected.push_back(offline[static_cast<std::size_t>(i * kK + k)]);
        }
        ASSERT_EQ(r.seqs, expected) << "step " << i;
        for (std::size_t k = 0; k < r.seqs.size(); ++k) {
          EXPECT_EQ(r.first_bytes[k], r.seqs[k] % 251) << "step " << i << ": image of frame " << r.seqs[k];
          EXPECT_EQ(r.sizes[k], std::make_pair(320, 180));
          EXPECT_NEAR(r.forward_y[k], views[static_cast<std::size_t>(r.seqs[k])].forward_W.y(), 1e-9);
        }
        filled += static_cast<int>(r.seqs.size());
      }
    }
    EXPECT_GT(filled, kFrames) << "the memory fills once the head turned back";
    const uint64_t nan_frames = kFrames / 29;
    EXPECT_TRUE(wait_until([&] {
      const std::lock_guard lock(mutex);
      return counters["non_finite_pose"] == nan_frames;
    }, 10.0)) << "non_finite_pose on health";
    EXPECT_EQ(svc.terminate(10.0), 0) << svc.stderr_text();
  }
  EXPECT_TRUE(shm.added().empty());
}

}  // namespace
}  // namespace egomi::sparks
