// Reading the policy_gateway configuration section: see gateway_config.hpp.
#include "policy_gateway/gateway_config.hpp"

#include "services/config/range.hpp"

namespace egomi::gateway {

GatewayConfig read_gateway_config(const config::Section& s) {
  using config::Range;
  GatewayConfig c;
  const config::Section server = s.optional_child("server");
  c.client.url = server.get<std::string>("url", c.client.url);
  try {
    (void)parse_server_url(c.client.url);
  } catch (const std::invalid_argument& e) {
    server.fail("url", e.what());
  }
  c.client.api_key = server.get<std::string>("api_key", "");
  c.client.tls_ca_file = server.get<std::string>("tls_ca_file", "");
  c.client.tls_verify = server.get<bool>("tls_verify", true);
  c.client.connect_timeout_s = server.get<double>("connect_timeout_s", 2.0, Range{0.01, 60.0});
  c.client.receive_timeout_s = server.get<double>("receive_timeout_s", 2.0, Range{0.01, 600.0});
  c.backoff_initial_s = server.get<double>("backoff_initial_s", 0.1, Range{0.001, 60.0});
  c.backoff_max_s = server.get<double>("backoff_max_s", 5.0, Range{0.001, 600.0});
  if (c.backoff_max_s < c.backoff_initial_s) server.fail("backoff_max_s", "must be >= backoff_initial_s");

  const config::Section obs = s.optional_child("observation");
  c.keys.state_key = obs.get<std::string>("state_key", "state");
  c.keys.images_key = obs.get<std::string>("images_key", "images");
  c.keys.prompt_key = obs.get<std::string>("prompt_key", "prompt");
  c.prompt = obs.get<std::string>("prompt", "");
  c.image_width_px = obs.get<int>("image_width_px", 224, Range{8, 4096});
  c.image_height_px = obs.get<int>("image_height_px", 224, Range{8, 4096});
  c.image_layout = obs.one_of("image_layout", {"chw", "hwc"}, "chw") == "hwc" ? ImageLayout::kHwc
                                                                               : ImageLayout::kChw;
  c.state_float64 = obs.one_of("state_dtype", {"float32", "float64"}, "float32") == "float64";
  const config::Section cams = obs.optional_child("camera_keys");
  c.head_key = cams.get<std::string>("head", c.head_key);
  c.wrist_left_key = cams.get<std::string>("wrist_left", c.wrist_left_key);
  c.wrist_right_key = cams.get<std::string>("wrist_right", c.wrist_right_key);
  c.keyframe_keys = obs.get<std::vector<std::string>>("keyframe_keys", {});
  if (c.keyframe_keys.size() > 8) obs.fail("keyframe_keys", "at most 8 keyframes (kMaxKeyframes)");
  c.max_skew_s = obs.get<double>("max_skew_s", 0.1, Range::positive());
  c.max_age_s = obs.get<double>("max_age_s", 0.5, Range::positive());

  const config::Section action = s.optional_child("action");
  c.horizon = action.get<int>("horizon", 40, Range{1, 1000});
  c.dim = action.get<int>("dim", 29, Range{29, 29});
  c.dt_s = action.get<double>("dt_s", 0.04, Range{0.001, 1.0});
  c.layout = math::parse_rot6d_layout(s.one_of("rot6d_layout", {"columns", "rows"}, "columns"));

  const config::Section ens = s.optional_child("ensemble");
  const std::string mode = ens.one_of("mode", {"act", "latest", "blend"}, "act");
  c.ensemble.mode = mode == "latest" ? EnsembleMode::kLatest
                    : mode == "blend" ? EnsembleMode::kBlend
                                      : EnsembleMode::kAct;
  c.ensemble.act_m = ens.get<double>("act_m", 0.01, Range{0.0, 10.0});
  c.ensemble.blend_old_weight = ens.get<double>("blend_old_weight", 0.3, Range{0.0, 1.0});
  c.ensemble.hold_after_s = ens.get<double>("hold_after_s", 0.5, Range{0.0, 60.0});

  c.control_rate_hz = s.optional_child("control").get<double>("rate_hz", 25.0, Range{1.0, 1000.0});
  c.max_inference_rate_hz =
      s.optional_child("inference").get<double>("max_rate_hz", 0.0, Range{0.0, 1000.0});
  const config::Section grip = s.optional_child("gripper");
  c.gripper_speed = static_cast<float>(grip.get<double>("speed", 0.5, Range{0.0, 1.0}));
  c.gripper_force = static_cast<float>(grip.get<double>("force", 0.5, Range{0.0, 1.0}));
  const config::Section robot = s.optional_child("robot");
  c.wait_for_home = robot.get<std::vector<std::string>>("wait_for_home", c.wait_for_home);
  c.health_timeout_s = robot.get<double>("health_timeout_s", c.health_timeout_s, Range{0.1, 60.0});
  return c;
}

}  // namespace egomi::gateway
