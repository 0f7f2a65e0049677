// Packing and unpacking of the 29-D end-effector vector: see ee_vector.hpp.
#include "services/math/ee_vector.hpp"

#include <cmath>
#include <cstddef>
#include <string>

#include "services/math/math_error.hpp"

namespace egomi::math {
namespace {

void put_pose(const Eigen::Isometry3d& X, int rot_index, int pos_index, Rot6dLayout layout,
              EeVector* v) {
  v->segment<6>(rot_index) = encode_rot6d(X.linear(), layout);
  v->segment<3>(pos_index) = X.translation();
}

Eigen::Isometry3d get_pose(const EeVector& v, int rot_index, int pos_index,
                           Rot6dLayout layout, const char* name) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  try {
    X.linear() = decode_rot6d(v.segment<6>(rot_index), layout);
  } catch (const MathError& e) {
    throw MathError(std::string("ee_vector: ") + name + ": " + e.what());
  }
  X.translation() = v.segment<3>(pos_index);
  return X;
}

const char* field_name(int index) {
  if (index < kLeftPos) return "left rot6d";
  if (index < kLeftGrip) return "left position";
  if (index < kRightRot6d) return "left grip";
  if (index < kRightPos) return "right rot6d";
  if (index < kRightGrip) return "right position";
  if (index < kHeadRot6d) return "right grip";
  if (index < kHeadPos) return "head rot6d";
  return "head position";
}

// Name of the first non-finite field of the sample, or nullptr if all are finite.
const char* non_finite_field(const EeSample& s) {
  if (!is_finite(s.X_WL)) return "left pose";
  if (!std::isfinite(s.grip_left)) return "left grip";
  if (!is_finite(s.X_WR)) return "right pose";
  if (!std::isfinite(s.grip_right)) return "right grip";
  if (!is_finite(s.X_WH)) return "head pose";
  return nullptr;
}

}  // namespace

bool is_finite(const EeSample& sample) {
  return non_finite_field(sample) == nullptr;
}

EeVector pack_ee(const EeSample& sample, Rot6dLayout layout) {
  if (const char* field = non_finite_field(sample)) {
    throw MathError(std::string("ee_vector: pack_ee: non-finite ") + field);
  }
  EeVector v;
  put_pose(sample.X_WL, kLeftRot6d, kLeftPos, layout, &v);
  v(kLeftGrip) = sample.grip_left;
  put_pose(sample.X_WR, kRightRot6d, kRightPos, layout, &v);
  v(kRightGrip) = sample.grip_right;
  put_pose(sample.X_WH, kHeadRot6d, kHeadPos, layout, &v);
  return v;
}

EeSample unpack_ee(const EeVector& v, Rot6dLayout layout) {
  for (int i = 0; i < kEeDim; ++i) {
    if (!std::isfinite(v(i))) {
      throw MathError("ee_vector: non-finite value at index " + std::to_string(i) + " (" +
                      field_name(i) + ")");
    }
  }
  EeSample s;
  s.X_WL = get_pose(v, kLeftRot6d, kLeftPos, layout, "left");
  s.grip_left = v(kLeftGrip);
  s.X_WR = get_pose(v, kRightRot6d, kRightPos, layout, "right");
  s.grip_right = v(kRightGrip);
  s.X_WH = get_pose(v, kHeadRot6d, kHeadPos, layout, "head");
  return s;
}

EeChunk pack_ee_chunk(const std::vector<EeSample>& samples, Rot6dLayout layout) {
  EeChunk chunk(static_cast<Eigen::Index>(samples.size()), kEeDim);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    chunk.row(static_cast<Eigen::Index>(k)) = pack_ee(samples[k], layout).transpose();
  }
  return chunk;
}

std::vector<EeSample> unpack_ee_chunk(const EeChunk& chunk, Rot6dLayout layout) {
  std::vector<EeSample> samples;
  samples.reserve(static_cast<std::size_t>(chunk.rows()));
  for (Eigen::Index k = 0; k < chunk.rows(); ++k) {
    try {
      samples.push_back(unpack_ee(chunk.row(k).transpose(), layout));
    } catch (const MathError& e) {
      throw MathError("chunk row " + std::to_string(k) + ": " + e.what());
    }
  }
  return samples;
}

}  // namespace egomi::math
