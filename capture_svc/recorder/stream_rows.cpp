// Column layouts of the stream files: headers and rows.
#include "capture_svc/recorder/stream_rows.hpp"

namespace egomi::recorder {
namespace {

void pose_header(std::string& h, const std::string& p) {
  for (const char* c : {"px_m", "py_m", "pz_m", "qx", "qy", "qz", "qw"}) h += "," + p + "_" + c;
}

void pose_row(CsvLine& line, const PoseSample& X) {
  for (double v : X.position_m) line.add(v);
  for (double v : X.orientation_xyzw) line.add(v);
}

void controller_header(std::string& h, const std::string& p) {
  h += "," + p + "_tracked";
  pose_header(h, p);
  for (const char* c : {"trigger", "squeeze", "buttons", "thumb_x", "thumb_y"}) h += "," + p + "_" + c;
}

void controller_row(CsvLine& line, const VrControllerSample& c) {
  line.add(c.tracked);
  pose_row(line, c.X_VG);
  line.add(c.trigger).add(c.squeeze).add(c.buttons).add(c.thumbstick[0]).add(c.thumbstick[1]);
}

}  // namespace

std::string vr_csv_header() {
  std::string h = "stamp_ns,display_time_ns,seq,head_tracked";
  pose_header(h, "head");
  controller_header(h, "left");
  controller_header(h, "right");
  return h + "\n";
}

void vr_csv_row(CsvLine& line, const VrSample& s) {
  line.clear();
  line.add(s.stamp_ns).add(s.display_time_ns).add(s.seq).add(s.head_tracked);
  pose_row(line, s.X_VH);
  controller_row(line, s.left);
  controller_row(line, s.right);
}

std::string gripper_csv_header() {
  return "stamp_ns,seq,activated,closure,current_A,object,fault_code\n";
}

void gripper_csv_row(CsvLine& line, const GripperSample& s) {
  line.clear();
  line.add(s.stamp_ns).add(s.seq).add(s.activated).add(s.closure).add(s.current_A).add(s.object)
      .add(s.fault_code);
}

std::string ee_csv_header() {
  std::string h = "stamp_ns,seq,rot6d_layout";
  for (int i = 0; i < 29; ++i) h += ",ee_" + std::to_string(i);
  return h + "\n";
}

void ee_csv_row(CsvLine& line, const EeSample& s) {
  line.clear();
  line.add(s.stamp_ns).add(s.seq).add(s.rot6d_layout);
  for (double v : s.ee) line.add(v);
}

std::string frames_csv_header() { return "frame_index,stamp_ns,pts\n"; }

void frames_csv_row(CsvLine& line, int64_t frame_index, int64_t stamp_ns, int64_t pts) {
  line.clear();
  line.add(frame_index).add(stamp_ns).add(pts);
}

}  // namespace egomi::recorder
