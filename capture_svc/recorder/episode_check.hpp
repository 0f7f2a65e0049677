// check_episode: reads a raw episode folder back and says whether it is intact
// (docs/raw_episode.md, "Reading, salvaging, rejecting"): meta.json parses and has the
// known format version; every stream file has its header, line-complete rows of the
// header's column count; every video decodes with as many frames as its frames.csv has
// rows and the recorded size. A `.partial` folder is checked for what can be salvaged:
// complete rows, decodable frames, and a last line cut short is reported, not an error.
//
// Threading: a pure function over the file system; any thread.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace egomi::recorder {

struct StreamCheck {
  std::string file;              // relative path
  uint64_t rows = 0;             // complete data lines
  bool truncated_last_line = false;
};

struct CameraCheck {
  std::string name;
  uint64_t rows = 0;             // complete lines of frames.csv
  int64_t decoded_frames = -1;   // -1: no video file
  int width_px = 0;
  int height_px = 0;
};

struct EpisodeCheck {
  bool partial = false;          // the folder still has its `.partial` name
  bool meta_ok = false;
  bool intact = false;           // complete and every check passed
  std::vector<std::string> problems;
  std::vector<StreamCheck> streams;
  std::vector<CameraCheck> cameras;
};

EpisodeCheck check_episode(const std::string& path);

}  // namespace egomi::recorder
