// egomi_recorder_svc over DDS with egomi_record: start and stop from the command line, the
// controller button and the recorder/control topic
// (prompt into meta.json), gripper states, VR frames and wrist images recorded from their
// topics, start and stop from a controller button edge in vr/frame, a clean SIGTERM.
#include <gtest/gtest.h>

#include <functional>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "capture_svc/recorder/episode_check.hpp"
#include "egomi_msgs/Gripper.h"
#include "egomi_msgs/Image.h"
#include "egomi_msgs/Recorder.h"
#include "egomi_msgs/Vr.h"
#include "services/core/clock.hpp"
#include "services/dds/topics.hpp"
#include "services/dds/writer.hpp"
#include "tests/support/dds_harness.hpp"
#include "tests/support/process.hpp"

namespace egomi::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class RecorderService : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("egomi-rec-svc-" + std::to_string(getpid()));
    fs::create_directories(dir_);
    socket_ = (dir_ / "rec.sock").string();
    config_ = (dir_ / "rec.yaml").string();
    std::ofstream(config_) << "recorder:\n  output_dir: " << (dir_ / "episodes").string()
                           << "\n  control_socket: " << socket_
                           << "\n  button:\n    hand: right\n    index: 4\n    debounce_s: 0.2\n";
    participant_ = dds::Participant::create(localhost_options(domain_.id(), "recorder_test"));
    vr_ = std::make_unique<dds::Writer<msg::VrFrame>>(participant_, std::string(dds::topics::kVrFrame),
                                                     dds::QosProfile::kSensor);
    gripper_ = std::make_unique<dds::Writer<msg::GripperState>>(participant_, dds::topics::gripper_state("left"),
                                                              dds::QosProfile::kSensor);
    image_ = std::make_unique<dds::Writer<msg::ImageVga>>(participant_, std::string(dds::topics::kCameraWristLeft),
                                                        dds::QosProfile::kImage);
    svc_ = std::make_unique<Process>(project_binary("egomi_recorder_svc"),
                                     std::vector<std::string>{"--domain", domain_.str(), "--config", config_});
  }
  void TearDown() override {
    if (svc_) {
      EXPECT_EQ(svc_->terminate(20.0), std::optional<int>(0)) << svc_->stderr_text();
    }
    svc_.reset();
    image_.reset();
    gripper_.reset();
    vr_.reset();
    participant_.reset();
    fs::remove_all(dir_);
    EXPECT_EQ(shm_.added(), std::vector<std::string>{});
  }
  // Runs egomi_record; returns (exit status, stdout).
  std::pair<std::optional<int>, std::string> record(const std::vector<std::string>& args) {
    std::vector<std::string> a{"--socket", socket_};
    a.insert(a.end(), args.begin(), args.end());
    Process p(project_binary("egomi_record"), a);
    const auto status = p.wait_exit(40.0);
    return {status, p.stdout_text() + p.stderr_text()};
  }
  void publish(int frames, uint32_t right_buttons) {
    for (int i = 0; i < frames; ++i) {
      msg::VrFrame v;
      v.stamp_ns(realtime_ns());
      v.seq(seq_++);
      v.right().buttons(right_buttons);
      v.right().trigger(0.25F);
      vr_->write(v);
      msg::GripperState g;
      g.stamp_ns(realtime_ns());
      g.seq(seq_);
      g.closure(0.5F);
      gripper_->write(g);
      if (i % 3 == 0) {
        auto loan = image_->loan();
        loan->stamp_ns(realtime_ns());
        loan->seq(seq_);
        loan->width_px(64);
        loan->height_px(48);
        loan->step_bytes(64 * 3);
        loan->encoding(msg::kPixelRgb8);
        for (std::size_t k = 0; k < 64 * 48 * 3; ++k) loan->data()[k] = static_cast<uint8_t>(k + seq_);
        image_->publish(std::move(loan));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(11));
    }
  }
  std::vector<fs::path> episodes(bool want_partial) {
    std::vector<fs::path> out;
    if (!fs::exists(dir_ / "episodes")) return out;
    for (const auto& e : fs::directory_iterator(dir_ / "episodes")) {
      if ((e.path().extension() == ".partial") == want_partial) out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  const ShmSnapshot shm_;
  const DomainLease domain_;
  fs::path dir_;
  std::string socket_;
  std::string config_;
  uint32_t seq_ = 0;
  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Writer<msg::VrFrame>> vr_;
  std::unique_ptr<dds::Writer<msg::GripperState>> gripper_;
  std::unique_ptr<dds::Writer<msg::ImageVga>> image_;
  std::unique_ptr<Process> svc_;
};

TEST_F(RecorderService, CliButtonAndTopicStartAndStopEpisodes) {
  ASSERT_TRUE(wait_until([&] { return record({"status"}).first == std::optional<int>(0); }, 20.0, 0.1))
      << svc_->stderr_text();
  ASSERT_TRUE(vr_->wait_for_readers(1, 10.0));
  ASSERT_TRUE(gripper_->wait_for_readers(1, 10.0));
  ASSERT_TRUE(image_->wait_for_readers(1, 10.0));

  auto [start_status, start_out] = record({"start", "--prompt", "stack the cups"});
  ASSERT_EQ(start_status, std::optional<int>(0)) << start_out;
  EXPECT_NE(start_out.find("\"recording\""), std::string::npos) << start_out;
  EXPECT_EQ(record({"start"}).first, std::optional<int>(1));  // already recording
  publish(60, 0);
  auto [stop_status, stop_out] = record({"stop"});
  ASSERT_EQ(stop_status, std::optional<int>(0)) << stop_out;
  const auto reply = json::parse(stop_out);
  EXPECT_EQ(reply["complete"], true);
  const fs::path first = reply["path"].get<std::string>();
  const recorder::EpisodeCheck check = recorder::check_episode(first.string());
  EXPECT_TRUE(check.intact) << (check.problems.empty() ? "" : check.problems.front());
  const auto meta = json::parse(read_all(first / "meta.json"));
  EXPECT_EQ(meta["task_prompt"], "stack the cups");
  EXPECT_EQ(meta["start_source"], "cli");
  EXPECT_GE(meta["streams"]["vr"]["rows"].get<int>(), 30);
  EXPECT_GE(meta["streams"]["gripper_left"]["rows"].get<int>(), 30);
  EXPECT_GE(meta["cameras"][1]["frames_encoded"].get<int>(), 1) << meta.dump();
  EXPECT_EQ(meta["cameras"][1]["width_px"], 64);

  // Button 4 of the right controller: a press starts, the next press stops.
  publish(3, 1U << 4);
  publish(3, 0);
  ASSERT_TRUE(wait_until([&] { return episodes(true).size() == 1; }, 10.0)) << svc_->stderr_text();
  publish(30, 0);
  publish(3, 1U << 4);
  publish(3, 0);
  ASSERT_TRUE(wait_until([&] { return episodes(true).empty() && episodes(false).size() == 2; }, 20.0))
      << svc_->stderr_text();
  const fs::path second = episodes(false).back();
  EXPECT_TRUE(recorder::check_episode(second.string()).intact);
  EXPECT_EQ(json::parse(read_all(second / "meta.json"))["start_source"], "button");
  EXPECT_EQ(record({"stop"}).first, std::optional<int>(1));  // idle

  // recorder/control: a start with its prompt, then a stop, from another DDS participant.
  dds::Writer<msg::RecorderCommand> control(participant_, std::string(dds::topics::kRecorderControl),
                                            dds::QosProfile::kCommand);
  ASSERT_TRUE(control.wait_for_readers(1, 10.0));
  const auto command = [&](const std::string& what, const std::string& prompt) {
    msg::RecorderCommand c;
    c.stamp_ns(realtime_ns());
    c.command(what);
    c.prompt(prompt);
    c.source("task_script");
    control.write(c);
  };
  // The writer can see the reader before the reader has matched the writer, and a volatile
  // sample sent in between is lost: repeat until it shows (a repeated start or stop is
  // refused by the recorder and does no harm).
  const auto until = [&](const std::string& what, const std::string& prompt, const std::function<bool()>& done) {
    return wait_until([&] {
      if (done()) return true;
      command(what, prompt);
      return wait_until(done, 0.5);
    }, 20.0);
  };
  ASSERT_TRUE(until("start", "sort the cans", [&] { return episodes(true).size() == 1; })) << svc_->stderr_text();
  publish(30, 0);
  ASSERT_TRUE(until("stop", "", [&] { return episodes(true).empty() && episodes(false).size() == 3; }))
      << svc_->stderr_text();
  const auto third = json::parse(read_all(episodes(false).back() / "meta.json"));
  EXPECT_EQ(third["task_prompt"], "sort the cans");
  EXPECT_EQ(third["start_source"], "task_script");
}

}  // namespace
}  // namespace egomi::testing
