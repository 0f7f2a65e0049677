// Head views from poses and 29-D vectors (head_view.hpp).
#include "sparks_svc/head_view.hpp"

#include <limits>

#include "services/math/ee_vector.hpp"

namespace egomi::sparks {

HeadView HeadView::missing() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return HeadView{Eigen::Vector3d::Constant(nan), Eigen::Vector3d::Constant(nan),
                  Eigen::Quaterniond::Identity()};
}

HeadView head_view(const Eigen::Isometry3d& X_WH) {
  HeadView v{X_WH.linear().col(0), X_WH.translation(), Eigen::Quaterniond::Identity()};
  const double n = v.forward_W.norm();
  if (!(n > 1e-9) || !v.finite() || !X_WH.linear().allFinite()) return HeadView::missing();
  v.forward_W /= n;
  v.q_WH = Eigen::Quaterniond(X_WH.linear()).normalized();
  return v;
}

namespace {

template <class T>
HeadView from_ee(std::span<const T> ee, math::Rot6dLayout layout) {
  if (ee.size() < static_cast<std::size_t>(math::kEeDim)) return HeadView::missing();
  math::Vector6d r6;
  for (int i = 0; i < 6; ++i) r6[i] = static_cast<double>(ee[static_cast<std::size_t>(math::kHeadRot6d + i)]);
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) p[i] = static_cast<double>(ee[static_cast<std::size_t>(math::kHeadPos + i)]);
  if (!r6.allFinite() || !p.allFinite()) return HeadView::missing();
  const std::optional<Eigen::Matrix3d> R = math::try_decode_rot6d(r6, layout);
  if (!R) return HeadView::missing();
  return HeadView{R->col(0), p, Eigen::Quaterniond(*R)};
}

}  // namespace

HeadView head_view_from_ee(std::span<const double> ee, math::Rot6dLayout layout) {
  return from_ee(ee, layout);
}

HeadView head_view_from_ee(std::span<const float> ee, math::Rot6dLayout layout) {
  return from_ee(ee, layout);
}

std::vector<HeadView> head_views_from_rows(std::span<const float> rows, int row_dim,
                                           math::Rot6dLayout layout) {
  std::vector<HeadView> out;
  if (row_dim < math::kEeDim) return out;
  const std::size_t n = rows.size() / static_cast<std::size_t>(row_dim);
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(head_view_from_ee(rows.subspan(i * static_cast<std::size_t>(row_dim),
                                                 static_cast<std::size_t>(row_dim)), layout));
  }
  return out;
}

}  // namespace egomi::sparks
