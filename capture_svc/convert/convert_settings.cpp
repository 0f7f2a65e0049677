// Conversion settings: the config section and the fingerprint.
#include "capture_svc/convert/convert_settings.hpp"

#include <nlohmann/json.hpp>

#include "services/config/config.hpp"
#include "sparks_svc/sparks_config.hpp"

namespace egomi::convert {

const char* codec_name(OutputCodec c) { return c == OutputCodec::kAv1 ? "av1" : "h264"; }

ConvertSettings load_convert_settings(const std::string& config_file, const ConvertSettings& base,
                                      const std::string& section) {
  using config::Range;
  const config::ConfigFile file = config::ConfigFile::load(config_file);
  const config::Section c = file.section(section);
  ConvertSettings s = base;
  s.fps = c.get<int>("fps", s.fps, Range{1, 1000});
  s.rot6d_layout = math::parse_rot6d_layout(
      c.one_of("rot6d_layout", {"columns", "rows"}, s.rot6d_layout == math::Rot6dLayout::kColumns ? "columns" : "rows"));
  s.trigger_dead_band = c.get<double>("trigger_dead_band", s.trigger_dead_band, Range{0.0, 0.99});
  s.codec = c.one_of("codec", {"av1", "h264"}, codec_name(s.codec)) == std::string("av1") ? OutputCodec::kAv1
                                                                                        : OutputCodec::kH264;
  s.crf = c.get<int>("crf", s.crf, Range{-1, 63});
  s.preset = c.get<std::string>("preset", s.preset);
  s.allow_remux = c.get<bool>("allow_remux", s.allow_remux);
  s.robot_type = c.get<std::string>("robot_type", s.robot_type);
  s.sparks = sparks::read_sparks_params(c.optional_child("sparks"));
  if (const std::string e = sparks::validate(s.sparks); !e.empty()) c.fail("sparks", e);
  const config::Section v = c.optional_child("validation");
  ValidationSettings& t = s.validation;
  t.max_frame_gap_periods = v.get<double>("max_frame_gap_periods", t.max_frame_gap_periods, Range::at_least(1.0));
  t.max_fps_deviation = v.get<double>("max_fps_deviation", t.max_fps_deviation, Range::positive());
  t.max_pose_gap_s = v.get<double>("max_pose_gap_s", t.max_pose_gap_s, Range::positive());
  t.max_gripper_gap_s = v.get<double>("max_gripper_gap_s", t.max_gripper_gap_s, Range::positive());
  t.max_step_translation_m = v.get<double>("max_step_translation_m", t.max_step_translation_m, Range::positive());
  t.max_step_rotation_rad = v.get<double>("max_step_rotation_rad", t.max_step_rotation_rad, Range::positive());
  t.min_length_s = v.get<double>("min_length_s", t.min_length_s, Range::non_negative());
  t.max_length_s = v.get<double>("max_length_s", t.max_length_s, Range::positive());
  t.max_quaternion_norm_error = v.get<double>("max_quaternion_norm_error", t.max_quaternion_norm_error, Range::positive());
  file.finish();
  return s;
}

std::string settings_fingerprint(const ConvertSettings& s) {
  const ValidationSettings& v = s.validation;
  const nlohmann::json j = {
      {"fps", s.fps},
      {"rot6d_layout", s.rot6d_layout == math::Rot6dLayout::kColumns ? "columns" : "rows"},
      {"trigger_dead_band", s.trigger_dead_band},
      {"codec", codec_name(s.codec)},
      {"crf", s.crf},
      {"preset", s.preset},
      {"allow_remux", s.allow_remux},
      {"robot_type", s.robot_type},
      {"sparks", sparks::sparks_info(s.sparks)},
      {"validation",
       {{"max_frame_gap_periods", v.max_frame_gap_periods},
        {"max_fps_deviation", v.max_fps_deviation},
        {"max_pose_gap_s", v.max_pose_gap_s},
        {"max_gripper_gap_s", v.max_gripper_gap_s},
        {"max_step_translation_m", v.max_step_translation_m},
        {"max_step_rotation_rad", v.max_step_rotation_rad},
        {"min_length_s", v.min_length_s},
        {"max_length_s", v.max_length_s},
        {"max_quaternion_norm_error", v.max_quaternion_norm_error}}}};
  return j.dump();
}

}  // namespace egomi::convert
