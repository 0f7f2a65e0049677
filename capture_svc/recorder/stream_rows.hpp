// The column layout of every stream file of a raw episode (docs/raw_episode.md): the header
// line and the row of each sample type. Pure formatting, no I/O.
#pragma once

#include <string>

#include "capture_svc/recorder/csv_line.hpp"
#include "capture_svc/recorder/samples.hpp"

namespace egomi::recorder {

std::string vr_csv_header();
void vr_csv_row(CsvLine& line, const VrSample& s);

std::string gripper_csv_header();
void gripper_csv_row(CsvLine& line, const GripperSample& s);

std::string ee_csv_header();
void ee_csv_row(CsvLine& line, const EeSample& s);

std::string frames_csv_header();
void frames_csv_row(CsvLine& line, int64_t frame_index, int64_t stamp_ns, int64_t pts);

}  // namespace egomi::recorder
