// RecordingControl: start/stop requests, their JSON replies.
#include "capture_svc/recorder/recording_control.hpp"

#include <spdlog/spdlog.h>

#include "capture_svc/recorder/recorder_error.hpp"

namespace egomi::recorder {

RecordingControl::RecordingControl(EpisodeRecorder& recorder, RigCalibration rig, std::string default_prompt,
                                   StopListener on_stop)
    : recorder_(recorder), rig_(std::move(rig)), on_stop_(std::move(on_stop)), prompt_(std::move(default_prompt)) {}

void RecordingControl::set_prompt(const std::string& text) {
  std::lock_guard lock(prompt_mutex_);
  prompt_ = text;
}

std::string RecordingControl::prompt() const {
  std::lock_guard lock(prompt_mutex_);
  return prompt_;
}

nlohmann::json RecordingControl::status_json(const RecorderStatus& s) const {
  nlohmann::json cameras = nlohmann::json::object();
  for (const auto& [name, c] : s.cameras) {
    cameras[name] = {{"received", c.received}, {"encoded", c.encoded}, {"dropped", c.dropped},
                     {"rejected", c.rejected}, {"width_px", c.width_px}, {"height_px", c.height_px}};
  }
  return {{"ok", s.error.empty()},
          {"state", state_name(s.state)},
          {"episode", s.episode},
          {"path", s.path},
          {"error", s.error},
          {"bytes", s.bytes},
          {"cameras", cameras},
          {"streams",
           {{"vr", s.streams.vr_rows},
            {"gripper_left", s.streams.gripper_left_rows},
            {"gripper_right", s.streams.gripper_right_rows},
            {"ee_state", s.streams.ee_rows}}},
          {"episodes_completed", s.episodes_completed},
          {"episodes_failed", s.episodes_failed}};
}

nlohmann::json RecordingControl::status() const { return status_json(recorder_.status()); }

nlohmann::json RecordingControl::start(const std::string& source, const std::optional<std::string>& prompt) {
  std::lock_guard lock(mutex_);
  if (recorder_.recording()) {
    nlohmann::json r = status();
    r["ok"] = false;
    r["error"] = "already recording " + r["episode"].get<std::string>();
    return r;
  }
  EpisodeMeta meta;
  meta.task_prompt = prompt ? *prompt : this->prompt();
  meta.rig = rig_;
  meta.start_source = source;
  try {
    recorder_.start(meta);
  } catch (const std::exception& e) {
    spdlog::error("recorder: start ({}) failed: {}", source, e.what());
    nlohmann::json r = status();
    r["ok"] = false;
    r["error"] = e.what();
    return r;
  }
  spdlog::info("recorder: start by {} (prompt '{}')", source, meta.task_prompt);
  return status();
}

nlohmann::json RecordingControl::stop_locked(const std::string& source) {
  const StopResult r = recorder_.stop();
  if (!r.was_recording) {
    nlohmann::json j = status();
    j["ok"] = false;
    j["error"] = "not recording";
    return j;
  }
  spdlog::info("recorder: stop by {}: {} {}", source, r.complete ? "complete" : "incomplete", r.path);
  if (on_stop_) on_stop_(r);
  nlohmann::json j = status_json(r.last);
  j["state"] = state_name(RecorderState::kIdle);
  j["path"] = r.path;
  j["complete"] = r.complete;
  j["ok"] = r.complete;
  j["error"] = r.error;
  return j;
}

nlohmann::json RecordingControl::stop(const std::string& source) {
  std::lock_guard lock(mutex_);
  return stop_locked(source);
}

nlohmann::json RecordingControl::toggle(const std::string& source) {
  if (recorder_.recording()) return stop(source);
  return start(source);
}

bool RecordingControl::stop_if_failed() {
  std::lock_guard lock(mutex_);
  if (recorder_.status().state != RecorderState::kFailed) return false;
  stop_locked("failure");
  return true;
}

std::string RecordingControl::handle_request(const std::string& line, const std::string& source) {
  std::string text = line;
  while (!text.empty() && (text.back() == '\r' || text.back() == ' ')) text.pop_back();
  const auto space = text.find(' ');
  const std::string verb = text.substr(0, space);
  if (verb == "start") {
    std::optional<std::string> prompt;
    if (space != std::string::npos) prompt = text.substr(space + 1);
    return start(source, prompt).dump();
  }
  if (verb == "stop") return stop(source).dump();
  if (verb == "toggle") return toggle(source).dump();
  if (verb == "status") return status().dump();
  return nlohmann::json{{"ok", false}, {"error", "unknown request '" + verb + "' (start [prompt], stop, toggle, status)"}}
      .dump();
}

}  // namespace egomi::recorder
