// RecordingControl: start/stop decisions of the recorder service, whatever asked for them
// (the controller button, `egomi_record` over the control socket, a failed episode): it
// holds the task prompt (latest policy/prompt, overridable per start) and the rig
// calibration that go into meta.json, and answers requests as JSON. No DDS.
//
// Requests (one line): "start", "start <prompt text>", "stop", "toggle", "status".
// Replies: {"ok", "state", "episode", "path", "error", "cameras": {name: {received,
// encoded, dropped, rejected}}, "streams": {vr, gripper_left, gripper_right, ee_state},
// "episodes_completed", "episodes_failed"}; "ok" false with "error" when refused (start
// while recording, stop while idle, unknown request) or failed.
//
// Threading: every method locks; any thread. start/stop block while an episode is
// created or finalised (up to the encoders' drain and the fsyncs), so call them from a
// thread that may block (the control socket's, the service's loop), never a DDS listener.
#pragma once

#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "capture_svc/recorder/episode_recorder.hpp"

namespace egomi::recorder {

class RecordingControl {
 public:
  using StopListener = std::function<void(const StopResult&)>;

  RecordingControl(EpisodeRecorder& recorder, RigCalibration rig, std::string default_prompt,
                   StopListener on_stop = {});

  nlohmann::json start(const std::string& source, const std::optional<std::string>& prompt = std::nullopt);
  nlohmann::json stop(const std::string& source);
  nlohmann::json toggle(const std::string& source);
  nlohmann::json status() const;
  // Parses and runs one request line; returns the JSON reply as text.
  std::string handle_request(const std::string& line, const std::string& source);
  // Stops a failed episode (keeping its `.partial` folder); true when it did.
  bool stop_if_failed();

  // The prompt of the next episode (policy/prompt).
  void set_prompt(const std::string& text);
  std::string prompt() const;

 private:
  nlohmann::json stop_locked(const std::string& source);
  nlohmann::json status_json(const RecorderStatus& s) const;

  EpisodeRecorder& recorder_;
  const RigCalibration rig_;
  StopListener on_stop_;
  mutable std::mutex mutex_;     // serialises start/stop decisions
  mutable std::mutex prompt_mutex_;
  std::string prompt_;
};

}  // namespace egomi::recorder
