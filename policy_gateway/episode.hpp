// A recorded episode for the replay server: absolute world-frame 29-D states at a fixed
// rate, from which it cuts action chunks the way a trained policy would return them.
//
// Episode file (text, until the conversion pipeline writes LeRobot v2.1 datasets):
//   # comment lines start with '#'
//   fps 25
//   rot6d_layout columns          (optional; default columns)
//   <29 numbers>                  one line per frame: the state/ee vector, absolute, world
//   ...
// Chunk for frame i (horizon H): row k is frame min(i + k, N - 1) relative to frame i
// (math::chunk_to_relative: each end-effector relative to its own pose at frame i, grips
// absolute), so row 0 is the identity. Not thread-safe to build; const methods are.
#pragma once

#include <string>
#include <vector>

#include "services/math/ee_vector.hpp"
#include "services/math/rot6d.hpp"

namespace egomi::gateway {

class Episode {
 public:
  // Throws std::runtime_error naming the file and line on bad content.
  static Episode load(const std::string& path);
  // The built-in synthetic demonstration, 20 s at 25 Hz: hands on 8 cm circles (4 s period),
  // grippers opening and closing, and a human-like head turning about a neck pivot at
  // (0, 0, 1.38) in W (so the eyes translate): mostly looking 30 degrees down at the table,
  // with a look left to 90 degrees, right to -45, down to 45 and up to 10 above the horizon,
  // rolls under 7 degrees, leaning under 5 cm, minimum-jerk moves peaking at 0.6-2 rad/s. The
  // last frame is the rest pose of the first, so the replay server's loop closes smoothly.
  static Episode synthetic(math::Rot6dLayout layout = math::kDefaultRot6dLayout);

  double fps() const { return fps_; }
  std::size_t size() const { return frames_W_.size(); }
  math::Rot6dLayout layout() const { return layout_; }
  const math::EeVector& frame(std::size_t i) const { return frames_W_[i]; }
  // The relative action chunk (H x 29) starting at frame i.
  math::EeChunk chunk_at(std::size_t i, int horizon) const;
  // The frame whose relative model input (math::to_relative_input) is nearest, in the
  // Euclidean norm over the 29 entries, to `state_rel` (the request's state).
  std::size_t nearest_frame(const math::EeVector& state_rel) const;

 private:
  double fps_ = 25.0;
  math::Rot6dLayout layout_ = math::kDefaultRot6dLayout;
  std::vector<math::EeVector> frames_W_;
  std::vector<math::EeVector> frames_rel_;
  void finish();
};

}  // namespace egomi::gateway
