// ZedSplit: the ZED 2i as a plain UVC camera. The device delivers one side-by-side frame,
// left eye in the left half and right eye in the right half (PROTOCOLS.md §8); this source
// publishes the left eye (the head image), the right eye, or both halves unchanged.
//
// | mode  | side-by-side frame | one eye     | max fps |
// |-------|--------------------|-------------|---------|
// | vga   | 1344 x 376         | 672 x 376   | 100     |
// | 720p  | 2560 x 720         | 1280 x 720  | 60      |
// | 1080p | 3840 x 1080        | 1920 x 1080 | 30      |
// | 2k    | 4416 x 1242        | 2208 x 1242 | 15      |
//
// The side-by-side source is injected (a V4l2Camera opened at the mode's full size in
// production, a synthetic source in tests); open() checks that it delivers exactly the
// mode's frame size. Crops are views, copied once into the output image.
//
// Threading: see CameraSource.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "capture_svc/camera/camera_source.hpp"

namespace egomi::camera {

struct ZedMode {
  std::string_view name;
  int sbs_width_px;   // the whole side-by-side frame
  int height_px;
  double max_fps;
};

enum class ZedEye { kLeft, kRight, kBoth };

class ZedSplit final : public CameraSource {
 public:
  // The modes of the table above.
  static const ZedMode* find_mode(std::string_view name);
  static std::string mode_names();  // "vga, 720p, 1080p, 2k"
  static std::optional<ZedEye> parse_eye(std::string_view text);

  // The eye's part of a side-by-side frame (a view into sbs, no copy). sbs.cols must be even.
  static cv::Mat split(const cv::Mat& sbs, ZedEye eye);

  ZedSplit(std::unique_ptr<CameraSource> side_by_side, const ZedMode& mode, ZedEye eye);

  const std::string& name() const override { return source_->name(); }
  std::string kind() const override { return "zed"; }
  OpenResult open() override;
  void close() override { source_->close(); }
  bool is_open() const override { return source_->is_open(); }
  GrabStatus grab() override { return source_->grab(); }
  GrabStatus retrieve(cv::Mat& image) override;
  std::optional<int64_t> capture_mono_ns() const override { return source_->capture_mono_ns(); }
  int width_px() const override { return eye_ == ZedEye::kBoth ? mode_.sbs_width_px : mode_.sbs_width_px / 2; }
  int height_px() const override { return mode_.height_px; }
  PixelFormat format() const override { return source_->format(); }
  double fps() const override { return source_->fps(); }

  ZedEye eye() const { return eye_; }
  const ZedMode& mode() const { return mode_; }

 private:
  std::unique_ptr<CameraSource> source_;
  ZedMode mode_;
  ZedEye eye_;
  cv::Mat sbs_;
};

}  // namespace egomi::camera
