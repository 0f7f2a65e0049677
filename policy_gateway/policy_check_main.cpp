// egomi_policy_check (`./egomi policy-check --server URL [--config FILE] [--n N] [--json]`):
// brings up a real policy server from the user's side. Connects, prints the metadata,
// sends N observations shaped by the gateway configuration (synthetic images, the demo
// state), prints the action shape and dtype and the round-trip latency p50/p90/p99, and
// exits 1 with a clear message on any protocol error (2 on a bad command line or config).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "policy_gateway/episode.hpp"
#include "policy_gateway/gateway_config.hpp"
#include "policy_gateway/openpi_client.hpp"
#include "policy_gateway/openpi_protocol.hpp"
#include "services/config/config.hpp"
#include "services/core/clock.hpp"
#include "services/math/relative.hpp"

namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace egomi::gateway;
  CLI::App app{"Check an openpi policy server: metadata, action shape and dtype, latency"};
  std::string server;
  std::string config_path;
  std::string section_name = "policy_gateway";
  int n = 10;
  bool json = false;
  app.add_option("--server", server, "ws://HOST:PORT of the policy server")->required();
  app.add_option("--config", config_path, "YAML configuration (observation keys, sizes)");
  app.add_option("--section", section_name, "section of the gateway")->capture_default_str();
  app.add_option("--n", n, "observations to send")->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_flag("--json", json, "print one JSON object instead of text");
  CLI11_PARSE(app, argc, argv);

  GatewayConfig cfg;
  try {
    if (!config_path.empty()) {
      const auto file = egomi::config::ConfigFile::load(config_path);
      cfg = read_gateway_config(file.optional_section(section_name));
      file.finish();
    }
  } catch (const std::exception& e) {
    std::cerr << "policy-check: " << e.what() << "\n";
    return 2;
  }
  cfg.client.url = server;
  nlohmann::json out;
  std::vector<std::string> errors;
  std::vector<double> rtt_ms;
  std::string metadata = "null";
  std::vector<int64_t> action_shape;
  std::string action_dtype;
  try {
    OpenpiClient client(cfg.client);
    client.connect();
    metadata = msgpack_to_json(client.metadata().data(), client.metadata().size()).value_or("null");
    if (!json) std::printf("metadata: %s\n", metadata.c_str());
    const Episode demo = Episode::synthetic(cfg.layout);
    const egomi::math::EeVector state_rel = egomi::math::to_relative_input(demo.frame(0), cfg.layout);
    std::vector<float> s32(state_rel.data(), state_rel.data() + state_rel.size());
    std::vector<double> s64(state_rel.data(), state_rel.data() + state_rel.size());
    const std::vector<int64_t> shape =
        ImagePreprocessor(cfg.image_width_px, cfg.image_height_px, cfg.image_layout).shape();
    std::vector<uint8_t> image(static_cast<std::size_t>(cfg.image_width_px * cfg.image_height_px * 3));
    for (std::size_t i = 0; i < image.size(); ++i) image[i] = static_cast<uint8_t>(i * 7);
    ObservationView obs;
    obs.state = cfg.state_float64
                    ? NdArrayView{DType::kFloat64, {egomi::math::kEeDim}, reinterpret_cast<const uint8_t*>(s64.data()), 8 * s64.size()}
                    : NdArrayView{DType::kFloat32, {egomi::math::kEeDim}, reinterpret_cast<const uint8_t*>(s32.data()), 4 * s32.size()};
    for (const std::string& key : {cfg.head_key, cfg.wrist_left_key, cfg.wrist_right_key}) {
      if (!key.empty()) obs.images.push_back({key, {DType::kUint8, shape, image.data(), image.size()}});
    }
    for (const std::string& key : cfg.keyframe_keys) obs.images.push_back({key, {DType::kUint8, shape, image.data(), image.size()}});
    obs.prompt = cfg.prompt;
    msgpack::sbuffer request;
    encode_observation(cfg.keys, obs, request);
    for (int i = 0; i < n; ++i) {
      const int64_t t0 = egomi::monotonic_ns();
      const std::vector<uint8_t> reply = client.infer(request.data(), request.size());
      rtt_ms.push_back(static_cast<double>(egomi::monotonic_ns() - t0) * 1e-6);
      const DecodedResponse r = decode_response(reply.data(), reply.size(), cfg.horizon, cfg.dim);
      if (r.error != ResponseError::kNone) {
        errors.push_back(std::string(to_string(r.error)) + ": " + r.detail);
        break;
      }
      action_shape = {r.actions.rows(), r.actions.cols()};
      action_dtype = std::string(dtype_str(r.dtype));
    }
  } catch (const ClientError& e) {
    errors.push_back(std::string(to_string(e.kind())) + ": " + e.what());
  } catch (const std::exception& e) {
    errors.push_back(e.what());
  }
  const double p50 = percentile(rtt_ms, 0.5);
  const double p90 = percentile(rtt_ms, 0.9);
  const double p99 = percentile(rtt_ms, 0.99);
  if (json) {
    out["metadata"] = nlohmann::json::parse(metadata, nullptr, false);
    if (out["metadata"].is_discarded()) out["metadata"] = metadata;
    out["action_shape"] = action_shape;
    out["action_dtype"] = action_dtype;
    out["rtt_ms"] = {{"p50", p50}, {"p90", p90}, {"p99", p99}};
    out["requests"] = rtt_ms.size();
    out["errors"] = errors;
    std::printf("%s\n", out.dump().c_str());
  } else {
    if (!action_shape.empty()) {
      std::printf("actions: shape (%lld, %lld) dtype %s\n", static_cast<long long>(action_shape[0]),
                  static_cast<long long>(action_shape[1]), action_dtype.c_str());
    }
    std::printf("round trip over %zu requests: p50 %.2f ms  p90 %.2f ms  p99 %.2f ms\n",
                rtt_ms.size(), p50, p90, p99);
    for (const std::string& e : errors) std::fprintf(stderr, "policy-check: error: %s\n", e.c_str());
  }
  return errors.empty() ? 0 : 1;
}
