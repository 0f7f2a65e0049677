// ZedSplit: see zed_split.hpp.
#include "capture_svc/camera/zed_split.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>

namespace egomi::camera {

namespace {

constexpr std::array<ZedMode, 4> kZedModes{{
    {"vga", 1344, 376, 100.0},
    {"720p", 2560, 720, 60.0},
    {"1080p", 3840, 1080, 30.0},
    {"2k", 4416, 1242, 15.0},
}};

}  // namespace

const ZedMode* ZedSplit::find_mode(std::string_view name) {
  for (const ZedMode& m : kZedModes) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

std::string ZedSplit::mode_names() {
  std::string names;
  for (const ZedMode& m : kZedModes) {
    if (!names.empty()) names += ", ";
    names += m.name;
  }
  return names;
}

std::optional<ZedEye> ZedSplit::parse_eye(std::string_view text) {
  if (text == "left") return ZedEye::kLeft;
  if (text == "right") return ZedEye::kRight;
  if (text == "both") return ZedEye::kBoth;
  return std::nullopt;
}

cv::Mat ZedSplit::split(const cv::Mat& sbs, ZedEye eye) {
  if (sbs.cols % 2 != 0) {
    std::fprintf(stderr, "ZedSplit::split: odd side-by-side width %d\n", sbs.cols);
    std::abort();
  }
  const int half = sbs.cols / 2;
  switch (eye) {
    case ZedEye::kLeft: return sbs(cv::Rect(0, 0, half, sbs.rows));
    case ZedEye::kRight: return sbs(cv::Rect(half, 0, half, sbs.rows));
    case ZedEye::kBoth: return sbs;
  }
  return sbs;
}

ZedSplit::ZedSplit(std::unique_ptr<CameraSource> side_by_side, const ZedMode& mode, ZedEye eye)
    : source_(std::move(side_by_side)), mode_(mode), eye_(eye) {}

OpenResult ZedSplit::open() {
  OpenResult r = source_->open();
  if (!r.ok()) return r;
  if (source_->width_px() != mode_.sbs_width_px || source_->height_px() != mode_.height_px) {
    source_->close();
    return OpenResult::failure("camera '" + name() + "': ZED mode " + std::string(mode_.name) + " needs a " +
                               std::to_string(mode_.sbs_width_px) + "x" + std::to_string(mode_.height_px) +
                               " side-by-side frame, the source delivers " +
                               std::to_string(source_->width_px()) + "x" + std::to_string(source_->height_px()));
  }
  return r;
}

GrabStatus ZedSplit::retrieve(cv::Mat& image) {
  const GrabStatus s = source_->retrieve(sbs_);
  if (s != GrabStatus::kFrame) return s;
  if (sbs_.cols != mode_.sbs_width_px || sbs_.rows != mode_.height_px) return GrabStatus::kRetry;
  split(sbs_, eye_).copyTo(image);
  return GrabStatus::kFrame;
}

}  // namespace egomi::camera
