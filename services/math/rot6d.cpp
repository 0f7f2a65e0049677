// rot6d encoding and Gram-Schmidt decoding: see rot6d.hpp. One implementation reports why
// an input is degenerate; decode_rot6d turns that into a MathError, try_decode_rot6d into
// std::nullopt.
#include "services/math/rot6d.hpp"

#include <sstream>
#include <string>

#include "services/math/math_error.hpp"

namespace egomi::math {
namespace {

enum class Rot6dFault { kNone, kNonFinite, kFirstShort, kSecondShort, kParallel };

struct Rot6dDecode {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Rot6dFault fault = Rot6dFault::kNone;
  double measure = 0.0;  // the offending length or sine, for the error message
};

Rot6dDecode decode_impl(const Vector6d& v, Rot6dLayout layout) {
  Rot6dDecode out;
  if (!v.allFinite()) {
    out.fault = Rot6dFault::kNonFinite;
    return out;
  }
  const Eigen::Vector3d a1 = v.head<3>();
  const Eigen::Vector3d a2 = v.tail<3>();
  const double n1 = a1.norm();
  const double n2 = a2.norm();
  if (n1 < kRot6dDegenerateTolerance) {
    out.fault = Rot6dFault::kFirstShort;
    out.measure = n1;
    return out;
  }
  if (n2 < kRot6dDegenerateTolerance) {
    out.fault = Rot6dFault::kSecondShort;
    out.measure = n2;
    return out;
  }
  const Eigen::Vector3d b1 = a1 / n1;
  const double sine = b1.cross(a2).norm() / n2;
  if (sine < kRot6dDegenerateTolerance) {
    out.fault = Rot6dFault::kParallel;
    out.measure = sine;
    return out;
  }
  Eigen::Vector3d b2 = a2 - b1.dot(a2) * b1;
  b2 -= b1.dot(b2) * b1;
  b2.normalize();
  const Eigen::Vector3d b3 = b1.cross(b2);
  if (layout == Rot6dLayout::kColumns) {
    out.R.col(0) = b1;
    out.R.col(1) = b2;
    out.R.col(2) = b3;
  } else {
    out.R.row(0) = b1.transpose();
    out.R.row(1) = b2.transpose();
    out.R.row(2) = b3.transpose();
  }
  return out;
}

std::string fault_message(const Rot6dDecode& d) {
  std::ostringstream msg;
  msg << "rot6d: ";
  switch (d.fault) {
    case Rot6dFault::kNonFinite:
      msg << "non-finite input";
      break;
    case Rot6dFault::kFirstShort:
      msg << "first vector too short (|a1| = " << d.measure << ")";
      break;
    case Rot6dFault::kSecondShort:
      msg << "second vector too short (|a2| = " << d.measure << ")";
      break;
    case Rot6dFault::kParallel:
      msg << "second vector parallel to first (|cross| = " << d.measure << ")";
      break;
    case Rot6dFault::kNone:
      break;
  }
  msg << "; tolerance " << kRot6dDegenerateTolerance;
  return msg.str();
}

}  // namespace

Rot6dLayout parse_rot6d_layout(std::string_view text) {
  if (text == "columns") return Rot6dLayout::kColumns;
  if (text == "rows") return Rot6dLayout::kRows;
  throw MathError("rot6d_layout: expected 'columns' or 'rows', found '" + std::string(text) +
                  "'");
}

std::string_view to_string(Rot6dLayout layout) {
  return layout == Rot6dLayout::kColumns ? "columns" : "rows";
}

Vector6d encode_rot6d(const Eigen::Matrix3d& R, Rot6dLayout layout) {
  Vector6d v;
  if (layout == Rot6dLayout::kColumns) {
    v.head<3>() = R.col(0);
    v.tail<3>() = R.col(1);
  } else {
    v.head<3>() = R.row(0).transpose();
    v.tail<3>() = R.row(1).transpose();
  }
  return v;
}

Eigen::Matrix3d decode_rot6d(const Vector6d& v, Rot6dLayout layout) {
  const Rot6dDecode d = decode_impl(v, layout);
  if (d.fault != Rot6dFault::kNone) throw MathError(fault_message(d));
  return d.R;
}

std::optional<Eigen::Matrix3d> try_decode_rot6d(const Vector6d& v, Rot6dLayout layout) {
  const Rot6dDecode d = decode_impl(v, layout);
  if (d.fault != Rot6dFault::kNone) return std::nullopt;
  return d.R;
}

}  // namespace egomi::math
