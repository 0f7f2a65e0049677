// The encode path of write_dataset_video: decode the source once on a decoder thread
// (SourceDecoder, image stats of the sampled rows), hand each mapped frame through a
// BoundedQueue of kQueueFrames to the encoder on the calling thread (DatasetEncoder),
// which sends it once per row that shows it. decode_s is the decoder thread's busy time
// (decoding and stats), encode_s the encoder's.
//
// Threading: as write_dataset_video. Never throws.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "capture_svc/lerobot_video/dataset_video.hpp"

namespace egomi::lerobot_video {

// source_frame_of_row is already validated (non-empty, non-negative, non-decreasing).
VideoResult transcode_to(const std::string& source, const std::vector<int64_t>& source_frame_of_row,
                         int fps, const std::string& out_path, const VideoOutputOptions& options);

}  // namespace egomi::lerobot_video
