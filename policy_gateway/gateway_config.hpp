// The policy_gateway section of the YAML configuration, read in full at start-up
// (services/config: unknown keys are rejected). Every key and its default:
//
// | key                                   | default                | meaning                          |
// |---------------------------------------|------------------------|----------------------------------|
// | server.url                            | ws://127.0.0.1:8000    | openpi server                    |
// | server.api_key                        | ""                     | Authorization: Api-Key           |
// | server.tls_ca_file / tls_verify       | "" / true              | wss://: extra CA, verification   |
// | server.connect_timeout_s              | 2.0                    | TCP + upgrade + metadata         |
// | server.receive_timeout_s              | 2.0                    | reply wait; then socket dropped  |
// | server.backoff_initial_s / _max_s     | 0.1 / 5.0              | reconnect backoff                |
// | observation.state_key                 | state                  | request key of the 29-D state    |
// | observation.images_key                | images                 | "" puts images at top level      |
// | observation.prompt_key / prompt       | prompt / ""            | "" key: no prompt; policy/prompt |
// |                                       |                        | overrides the default            |
// | observation.image_width_px/height_px  | 224 / 224              | resize-with-pad target           |
// | observation.image_layout              | chw                    | chw or hwc                       |
// | observation.state_dtype               | float32                | float32 or float64               |
// | observation.camera_keys.{head,wrist_left,wrist_right} | cam_high, cam_left_wrist, cam_right_wrist | "" drops it |
// | observation.keyframe_keys             | []                     | names of the newest keyframes    |
// | observation.max_skew_s                | 0.1                    | images vs state stamps           |
// | observation.max_age_s                 | 0.5                    | newest input vs now              |
// | action.horizon / action.dim / dt_s    | 40 / 29 / 0.04         | chunk shape checked, step period |
// | rot6d_layout                          | columns                | must match the server's          |
// | ensemble.mode                         | act                    | act, latest or blend             |
// | ensemble.act_m / blend_old_weight     | 0.01 / 0.3             |                                  |
// | ensemble.hold_after_s                 | 0.5                    | starved this long: hold          |
// | control.rate_hz                       | 25                     | target/ee rate                   |
// | inference.max_rate_hz                 | 0                      | 0: send as soon as a reply came  |
// | gripper.speed / gripper.force         | 0.5 / 0.5              | GripperCommand fields            |
// | robot.wait_for_home                   | [arm_driver, neck_driver] | no observation before these  |
// |                                       |                        | report ACTIVE (homed) on health  |
// | robot.health_timeout_s                | 3.0                    | older health: not ready again    |
#pragma once

#include <string>
#include <vector>

#include "policy_gateway/image_preprocessor.hpp"
#include "policy_gateway/openpi_client.hpp"
#include "policy_gateway/openpi_protocol.hpp"
#include "policy_gateway/temporal_ensembler.hpp"
#include "services/config/section.hpp"
#include "services/math/rot6d.hpp"

namespace egomi::gateway {

struct GatewayConfig {
  ClientOptions client;
  double backoff_initial_s = 0.1;
  double backoff_max_s = 5.0;
  ObservationKeys keys;
  std::string prompt;
  int image_width_px = 224;
  int image_height_px = 224;
  ImageLayout image_layout = ImageLayout::kChw;
  bool state_float64 = false;
  std::string head_key = "cam_high";
  std::string wrist_left_key = "cam_left_wrist";
  std::string wrist_right_key = "cam_right_wrist";
  std::vector<std::string> keyframe_keys;
  double max_skew_s = 0.1;
  double max_age_s = 0.5;
  std::vector<std::string> wait_for_home{"arm_driver", "neck_driver"};
  double health_timeout_s = 3.0;
  int horizon = 40;
  int dim = 29;
  double dt_s = 0.04;
  math::Rot6dLayout layout = math::kDefaultRot6dLayout;
  EnsemblerOptions ensemble;
  double control_rate_hz = 25.0;
  double max_inference_rate_hz = 0.0;
  float gripper_speed = 0.5F;
  float gripper_force = 0.5F;
};

// Reads every key (defaults above); throws config::ConfigError on bad values.
GatewayConfig read_gateway_config(const config::Section& section);

}  // namespace egomi::gateway
