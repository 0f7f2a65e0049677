// Start/stop control: the debounced button edge, request handling with its JSON replies,
// and the Unix control socket round trip (stale socket removed, a live one refused).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "capture_svc/recorder/button_edge.hpp"
#include "capture_svc/recorder/control_socket.hpp"
#include "capture_svc/recorder/recorder_error.hpp"
#include "capture_svc/recorder/recording_control.hpp"
#include "tests/unit/capture_recorder/test_util.hpp"

namespace egomi::recorder {
namespace {

using nlohmann::json;

TEST(ButtonEdge, RisingEdgesDebouncedAndHeld) {
  ButtonEdge e(4, 0.5);
  const uint32_t b = 1U << 4;
  EXPECT_FALSE(e.update(0, 0));
  EXPECT_TRUE(e.update(b, 1'000'000));        // press
  EXPECT_FALSE(e.update(b, 2'000'000));       // held
  EXPECT_FALSE(e.update(0, 3'000'000));       // release
  EXPECT_FALSE(e.update(b, 100'000'000));     // bounce within 0.5 s
  EXPECT_FALSE(e.update(0, 200'000'000));
  EXPECT_TRUE(e.update(b, 700'000'000));      // a real second press
  EXPECT_FALSE(e.update(1U << 5, 2'000'000'000));  // another button: release of ours, no press
}

TEST(RecordingControl, RequestsAndReplies) {
  test::TempDir dir;
  RecorderOptions o;
  o.output_dir = dir.path();
  EpisodeRecorder rec(o);
  int stops = 0;
  RecordingControl control(rec, RigCalibration{}, "default task", [&](const StopResult&) { ++stops; });
  json r = json::parse(control.handle_request("status", "test"));
  EXPECT_EQ(r["state"], "idle");
  r = json::parse(control.handle_request("stop", "test"));
  EXPECT_EQ(r["ok"], false);
  control.set_prompt("from topic");
  r = json::parse(control.handle_request("start", "test"));
  EXPECT_EQ(r["ok"], true) << r.dump();
  EXPECT_EQ(r["state"], "recording");
  r = json::parse(control.handle_request("start", "test"));
  EXPECT_EQ(r["ok"], false);
  r = json::parse(control.handle_request("stop", "test"));
  EXPECT_EQ(r["ok"], true) << r.dump();
  EXPECT_EQ(r["complete"], true);
  const std::string path = r["path"];
  EXPECT_EQ(json::parse(test::read_file(path + "/meta.json"))["task_prompt"], "from topic");
  r = json::parse(control.handle_request("start stack the cups\r", "test"));
  EXPECT_EQ(r["ok"], true);
  r = json::parse(control.handle_request("toggle", "test"));
  EXPECT_EQ(r["complete"], true);
  EXPECT_EQ(json::parse(test::read_file(r["path"].get<std::string>() + "/meta.json"))["task_prompt"],
            "stack the cups");
  EXPECT_EQ(stops, 2);
  r = json::parse(control.handle_request("launch", "test"));
  EXPECT_EQ(r["ok"], false);
}

TEST(ControlSocket, RoundTripStaleAndBusy) {
  test::TempDir dir;
  const std::string path = dir.path() + "/rec.sock";
  {
    // A stale socket file (bound, never served, closed): removed at start.
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path.c_str());
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ::close(fd);
  }
  ControlSocket socket(path, [](const std::string& line) { return json{{"ok", true}, {"echo", line}}.dump(); });
  EXPECT_EQ(json::parse(control_request(path, "status", 2.0))["echo"], "status");
  EXPECT_EQ(json::parse(control_request(path, "start hello world", 2.0))["echo"], "start hello world");
  EXPECT_THROW(ControlSocket(path, [](const std::string&) { return std::string(); }), RecorderError);
  EXPECT_THROW(control_request(dir.path() + "/none.sock", "status", 1.0), RecorderError);
}

TEST(ControlSocket, HandlerThatThrowsIsAnswered) {
  test::TempDir dir;
  const std::string path = dir.path() + "/t.sock";
  ControlSocket socket(path, [](const std::string&) -> std::string { throw std::runtime_error("boom"); });
  const json r = json::parse(control_request(path, "status", 2.0));
  EXPECT_EQ(r["ok"], false);
  EXPECT_EQ(r["error"], "boom");
}

}  // namespace
}  // namespace egomi::recorder
