// Relative model input and relative action chunks: see relative.hpp.
#include "services/math/relative.hpp"

#include <string>

#include "services/math/math_error.hpp"

namespace egomi::math {
namespace {

EeSample relative_to(const EeSample& step_W, const EeSample& now_W) {
  EeSample rel = step_W;
  rel.X_WL = now_W.X_WL.inverse() * step_W.X_WL;
  rel.X_WR = now_W.X_WR.inverse() * step_W.X_WR;
  rel.X_WH = now_W.X_WH.inverse() * step_W.X_WH;
  return rel;
}

EeSample absolute_from(const EeSample& step_rel, const EeSample& now_W) {
  EeSample abs = step_rel;
  abs.X_WL = now_W.X_WL * step_rel.X_WL;
  abs.X_WR = now_W.X_WR * step_rel.X_WR;
  abs.X_WH = now_W.X_WH * step_rel.X_WH;
  return abs;
}

EeSample unpack_now(const EeVector& now_W, Rot6dLayout layout) {
  try {
    return unpack_ee(now_W, layout);
  } catch (const MathError& e) {
    throw MathError(std::string("observation (now): ") + e.what());
  }
}

}  // namespace

EeSample to_relative_input(const EeSample& sample_W) {
  EeSample rel = sample_W;
  const Eigen::Isometry3d X_RW = sample_W.X_WR.inverse();
  rel.X_WL = X_RW * sample_W.X_WL;  // X_RL
  rel.X_WH = X_RW * sample_W.X_WH;  // X_RH
  return rel;
}

EeSample from_relative_input(const EeSample& sample_rel) {
  EeSample abs = sample_rel;
  abs.X_WL = sample_rel.X_WR * sample_rel.X_WL;
  abs.X_WH = sample_rel.X_WR * sample_rel.X_WH;
  return abs;
}

EeVector to_relative_input(const EeVector& v_W, Rot6dLayout layout) {
  return pack_ee(to_relative_input(unpack_ee(v_W, layout)), layout);
}

EeVector from_relative_input(const EeVector& v_rel, Rot6dLayout layout) {
  return pack_ee(from_relative_input(unpack_ee(v_rel, layout)), layout);
}

std::vector<EeSample> chunk_to_relative(const std::vector<EeSample>& chunk_W,
                                        const EeSample& now_W) {
  std::vector<EeSample> out;
  out.reserve(chunk_W.size());
  for (const EeSample& step : chunk_W) out.push_back(relative_to(step, now_W));
  return out;
}

std::vector<EeSample> chunk_to_absolute(const std::vector<EeSample>& chunk_rel,
                                        const EeSample& now_W) {
  std::vector<EeSample> out;
  out.reserve(chunk_rel.size());
  for (const EeSample& step : chunk_rel) out.push_back(absolute_from(step, now_W));
  return out;
}

EeChunk chunk_to_relative(const EeChunk& chunk_W, const EeVector& now_W, Rot6dLayout layout) {
  return pack_ee_chunk(chunk_to_relative(unpack_ee_chunk(chunk_W, layout),
                                         unpack_now(now_W, layout)),
                       layout);
}

EeChunk chunk_to_absolute(const EeChunk& chunk_rel, const EeVector& now_W,
                          Rot6dLayout layout) {
  return pack_ee_chunk(chunk_to_absolute(unpack_ee_chunk(chunk_rel, layout),
                                         unpack_now(now_W, layout)),
                       layout);
}

}  // namespace egomi::math
