// egomi_record: the operator's command line of the recorder service.
//   egomi_record start [--prompt TEXT]   start an episode (prompt: else the latest policy/prompt)
//   egomi_record stop                    finalise it
//   egomi_record status                  state and counters
//   egomi_record check DIR...            check raw episode folders offline (no service)
// start/stop/status talk to egomi_recorder_svc over its Unix socket (--socket, default the
// service's default). Prints the JSON reply; exit 0 when it says ok, 1 otherwise, 2 on a
// bad command line.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <iostream>

#include "capture_svc/recorder/control_socket.hpp"
#include "capture_svc/recorder/episode_check.hpp"

namespace {

int request(const std::string& socket, const std::string& line, double timeout_s) {
  try {
    const std::string reply = egomi::recorder::control_request(socket, line, timeout_s);
    std::cout << reply << "\n";
    const auto j = nlohmann::json::parse(reply, nullptr, false);
    return !j.is_discarded() && j.value("ok", false) ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "egomi_record: " << e.what() << "\n";
    return 1;
  }
}

int check(const std::vector<std::string>& dirs) {
  int status = 0;
  for (const auto& dir : dirs) {
    const auto c = egomi::recorder::check_episode(dir);
    nlohmann::json j = {{"path", dir}, {"partial", c.partial}, {"meta_ok", c.meta_ok},
                        {"intact", c.intact}, {"problems", c.problems}};
    for (const auto& s : c.streams) {
      j["streams"][s.file] = {{"rows", s.rows}, {"truncated_last_line", s.truncated_last_line}};
    }
    for (const auto& k : c.cameras) {
      j["cameras"][k.name] = {{"rows", k.rows}, {"decoded_frames", k.decoded_frames},
                              {"width_px", k.width_px}, {"height_px", k.height_px}};
    }
    std::cout << j.dump() << "\n";
    if (!c.intact) status = 1;
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Start, stop and inspect raw episode recordings (egomi_recorder_svc)"};
  std::string socket = "/tmp/egomi_recorder.sock";
  double timeout_s = 30.0;
  app.add_option("--socket", socket, "the service's control socket (its control_socket key)")
      ->capture_default_str();
  app.add_option("--timeout", timeout_s, "seconds to wait for the reply")->capture_default_str();
  app.require_subcommand(1);
  std::string prompt;
  auto* start = app.add_subcommand("start", "start an episode");
  start->add_option("--prompt", prompt, "task prompt for meta.json (default: the latest policy/prompt)");
  auto* stop = app.add_subcommand("stop", "stop and finalise the episode");
  auto* status = app.add_subcommand("status", "state and counters");
  std::vector<std::string> dirs;
  auto* check_cmd = app.add_subcommand("check", "check episode folders offline (exit 1 if one is not intact)");
  check_cmd->add_option("dirs", dirs, "episode folders")->required();
  CLI11_PARSE(app, argc, argv);
  if (*start) return request(socket, prompt.empty() ? "start" : "start " + prompt, timeout_s);
  if (*stop) return request(socket, "stop", timeout_s);
  if (*status) return request(socket, "status", timeout_s);
  if (*check_cmd) return check(dirs);
  return 2;
}
