// egomi_replay_server (`./egomi replay-server`): an openpi-protocol policy server that
// replays a recorded episode (or a built-in synthetic demonstration) with artificial
// latency. Prints "listening on ws://HOST:PORT" on stdout once it accepts connections.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <map>

#include "policy_gateway/replay_server.hpp"
#include "services/core/log.hpp"
#include "services/core/shutdown_signal.hpp"

int main(int argc, char** argv) {
  egomi::ShutdownSignal shutdown;
  using egomi::gateway::ReplayMode;
  egomi::gateway::ReplayOptions options;
  CLI::App app{"EgoMI replay policy server: openpi websocket protocol, chunks from an episode"};
  std::string episode_path;
  std::string mode = "replay";
  std::string dtype = "<f4";
  std::string fault = "none";
  std::string log_level = "info";
  std::string layout = "columns";
  app.add_option("--host", options.host, "IPv4 address to bind")->capture_default_str();
  app.add_option("--port", options.port, "TCP port (0: any free port)")->capture_default_str();
  app.add_option("--episode", episode_path,
                 "episode file (docs/policy_gateway.md); default: built-in synthetic demo");
  app.add_option("--mode", mode, "replay | nearest")->check(CLI::IsMember({"replay", "nearest"}))
      ->capture_default_str();
  app.add_option("--horizon", options.horizon, "action horizon H")->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--dtype", dtype, "action dtype")->check(CLI::IsMember({"<f4", "<f8"}))
      ->capture_default_str();
  app.add_option("--latency-ms", options.latency_ms, "artificial inference latency")
      ->check(CLI::Range(0.0, 60000.0))->capture_default_str();
  app.add_option("--jitter-ms", options.jitter_ms, "uniform jitter around the latency")
      ->check(CLI::Range(0.0, 60000.0))->capture_default_str();
  app.add_option("--seed", options.seed, "jitter random seed")->capture_default_str();
  app.add_option("--state-key", options.state_key, "request key of the state")->capture_default_str();
  app.add_option("--rot6d-layout", layout, "layout of the synthetic demo")
      ->check(CLI::IsMember({"columns", "rows"}))->capture_default_str();
  app.add_option("--fault", fault,
                 "test fault: none nan wrong_shape wrong_dtype truncated string_keys error_1011")
      ->capture_default_str();
  app.add_option("--fault-after", options.fault_after, "requests served normally before faults")
      ->capture_default_str();
  app.add_option("--slow-first", options.slow_first, "the first N requests wait --slow-ms")
      ->capture_default_str();
  app.add_option("--slow-ms", options.slow_ms, "latency of the slow requests")->capture_default_str();
  app.add_option("--log-level", log_level, "trace debug info warn error")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    egomi::init_logging("replay_server", egomi::parse_log_level(log_level));
    options.mode = mode == "nearest" ? ReplayMode::kNearest : ReplayMode::kReplay;
    options.float64 = dtype == "<f8";
    options.fault = egomi::gateway::parse_replay_fault(fault);
    egomi::gateway::Episode episode =
        episode_path.empty()
            ? egomi::gateway::Episode::synthetic(egomi::math::parse_rot6d_layout(layout))
            : egomi::gateway::Episode::load(episode_path);
    spdlog::info("episode: {} frames at {} Hz ({})", episode.size(), episode.fps(),
                 episode_path.empty() ? "synthetic demo" : episode_path);
    egomi::gateway::ReplayServer server(options, std::move(episode));
    const uint16_t port = server.listen();
    std::printf("listening on ws://%s:%u\n", options.host.c_str(), static_cast<unsigned>(port));
    std::fflush(stdout);
    server.run([&] { return shutdown.requested(); });
    spdlog::info("stopped after {} requests", server.requests_served());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
