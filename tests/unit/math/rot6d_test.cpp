// Tests of services/math/rot6d: both layouts (golden indices, round trips, the wrong-layout
// transpose), Gram-Schmidt on non-orthonormal input, and degenerate input errors.
#include "services/math/rot6d.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "tests/unit/math/expect_math_error.hpp"
#include "tests/unit/math/random_poses.hpp"

namespace egomi::math {
namespace {

using test_support::RandomPoses;
using test_support::so3_error;
using test_support::throws_math_error;

constexpr int kSamples = 10000;
constexpr double kTol = 1e-12;

// A rotation with R != R^T (30 deg about (1, 2, 3)).
Eigen::Matrix3d non_symmetric_rotation() {
  return Eigen::AngleAxisd(std::numbers::pi / 6.0, Eigen::Vector3d(1, 2, 3).normalized())
      .toRotationMatrix();
}

double max_abs(const Eigen::Matrix3d& M) { return M.cwiseAbs().maxCoeff(); }

TEST(Rot6d, ParseAndPrintLayout) {
  EXPECT_EQ(parse_rot6d_layout("columns"), Rot6dLayout::kColumns);
  EXPECT_EQ(parse_rot6d_layout("rows"), Rot6dLayout::kRows);
  EXPECT_EQ(to_string(Rot6dLayout::kColumns), "columns");
  EXPECT_EQ(to_string(Rot6dLayout::kRows), "rows");
  EXPECT_EQ(kDefaultRot6dLayout, Rot6dLayout::kColumns);
  EXPECT_TRUE(throws_math_error([] { parse_rot6d_layout("Columns"); },
                                "expected 'columns' or 'rows', found 'Columns'"));
  EXPECT_TRUE(throws_math_error([] { parse_rot6d_layout(""); }, "found ''"));
}

TEST(Rot6d, GoldenLayouts) {
  Eigen::Matrix3d M;
  M << 1, 2, 3,
       4, 5, 6,
       7, 8, 9;  // encode only copies entries; any matrix shows where they go
  Vector6d columns;
  columns << 1, 4, 7, 2, 5, 8;
  Vector6d rows;
  rows << 1, 2, 3, 4, 5, 6;
  EXPECT_EQ(encode_rot6d(M, Rot6dLayout::kColumns), columns);
  EXPECT_EQ(encode_rot6d(M, Rot6dLayout::kRows), rows);
  EXPECT_EQ(encode_rot6d(M), columns);
}

TEST(Rot6d, RoundTripBothLayouts) {
  constexpr std::uint64_t kSeed = 2001;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  for (const Rot6dLayout layout : {Rot6dLayout::kColumns, Rot6dLayout::kRows}) {
    SCOPED_TRACE(std::string(to_string(layout)));
    double worst = 0.0;
    for (int i = 0; i < kSamples; ++i) {
      const Eigen::Matrix3d R = rng.rotation();
      worst = std::max(worst, max_abs(decode_rot6d(encode_rot6d(R, layout), layout) - R));
    }
    EXPECT_LT(worst, kTol);
  }
}

TEST(Rot6d, LayoutsDifferAndWrongLayoutTransposes) {
  const Eigen::Matrix3d R = non_symmetric_rotation();
  ASSERT_GT(max_abs(R - R.transpose()), 0.1);
  const Vector6d v_columns = encode_rot6d(R, Rot6dLayout::kColumns);
  const Vector6d v_rows = encode_rot6d(R, Rot6dLayout::kRows);
  EXPECT_GT((v_columns - v_rows).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_LT(max_abs(decode_rot6d(v_columns, Rot6dLayout::kColumns) - R), kTol);
  EXPECT_LT(max_abs(decode_rot6d(v_rows, Rot6dLayout::kRows) - R), kTol);
  // The silent failure the rot6d_layout setting guards against: a valid rotation, but R^T.
  EXPECT_LT(max_abs(decode_rot6d(v_columns, Rot6dLayout::kRows) - R.transpose()), kTol);
  EXPECT_LT(max_abs(decode_rot6d(v_rows, Rot6dLayout::kColumns) - R.transpose()), kTol);
}

TEST(Rot6d, NonOrthonormalInputDecodesToRotation) {
  constexpr std::uint64_t kSeed = 2002;
  SCOPED_TRACE(test_support::seed_trace(kSeed));
  RandomPoses rng(kSeed);
  for (const Rot6dLayout layout : {Rot6dLayout::kColumns, Rot6dLayout::kRows}) {
    SCOPED_TRACE(std::string(to_string(layout)));
    double worst_so3 = 0.0;
    double worst_gs = 0.0;
    for (int i = 0; i < kSamples; ++i) {
      const Eigen::Matrix3d R = rng.rotation();
      const Vector6d v = encode_rot6d(R, layout);
      // Scaling each half and adding some of a1 to a2 leaves Gram-Schmidt's answer as R.
      Vector6d skewed;
      skewed.head<3>() = rng.uniform(0.1, 10.0) * v.head<3>();
      skewed.tail<3>() = rng.uniform(0.1, 10.0) * v.tail<3>() + rng.uniform(-3, 3) * v.head<3>();
      worst_gs = std::max(worst_gs, max_abs(decode_rot6d(skewed, layout) - R));
      // Arbitrary perturbations still give an orthonormal, right-handed result.
      Vector6d noisy = v;
      for (int k = 0; k < 6; ++k) noisy(k) += rng.uniform(-0.3, 0.3);
      worst_so3 = std::max(worst_so3, so3_error(decode_rot6d(noisy, layout)));
    }
    EXPECT_LT(worst_gs, kTol);
    EXPECT_LT(worst_so3, kTol);
  }
}

TEST(Rot6d, NearlyParallelButAcceptedIsStillOrthonormal) {
  for (const double sine : {1e-3, 1e-6, 1e-8}) {
    SCOPED_TRACE("sine = " + std::to_string(sine));
    Vector6d v;
    v << 1.0, 0.0, 0.0, 1.0, sine, 0.0;
    for (const Rot6dLayout layout : {Rot6dLayout::kColumns, Rot6dLayout::kRows}) {
      EXPECT_LT(so3_error(decode_rot6d(v, layout)), kTol);
    }
  }
}

TEST(Rot6d, DegenerateInputThrows) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Vector6d zero_first;
  zero_first << 0, 0, 0, 0, 1, 0;
  Vector6d zero_second;
  zero_second << 1, 0, 0, 0, 0, 0;
  Vector6d parallel;
  parallel << 1, 2, 3, 2, 4, 6;
  Vector6d antiparallel;
  antiparallel << 1, 2, 3, -0.5, -1, -1.5;
  Vector6d almost_parallel;  // sine 1e-10, below the 1e-9 tolerance
  almost_parallel << 1, 0, 0, 1, 1e-10, 0;
  Vector6d with_nan;
  with_nan << 1, 0, 0, 0, nan, 0;
  Vector6d with_inf;
  with_inf << inf, 0, 0, 0, 1, 0;
  for (const Rot6dLayout layout : {Rot6dLayout::kColumns, Rot6dLayout::kRows}) {
    SCOPED_TRACE(std::string(to_string(layout)));
    const auto decode = [layout](const Vector6d& v) {
      return [v, layout] { decode_rot6d(v, layout); };
    };
    EXPECT_TRUE(throws_math_error(decode(zero_first), "rot6d: first vector too short"));
    EXPECT_TRUE(throws_math_error(decode(zero_second), "rot6d: second vector too short"));
    EXPECT_TRUE(throws_math_error(decode(parallel),
                                  "rot6d: second vector parallel to first (|cross| = "));
    EXPECT_TRUE(throws_math_error(decode(antiparallel), "parallel to first"));
    EXPECT_TRUE(throws_math_error(decode(almost_parallel), "parallel to first"));
    EXPECT_TRUE(throws_math_error(decode(with_nan), "rot6d: non-finite input"));
    EXPECT_TRUE(throws_math_error(decode(with_inf), "rot6d: non-finite input"));
    for (const Vector6d& v : {zero_first, zero_second, parallel, almost_parallel, with_nan}) {
      EXPECT_FALSE(try_decode_rot6d(v, layout).has_value());
    }
  }
}

TEST(Rot6d, TryDecodeMatchesDecode) {
  const Eigen::Matrix3d R = non_symmetric_rotation();
  for (const Rot6dLayout layout : {Rot6dLayout::kColumns, Rot6dLayout::kRows}) {
    Vector6d v = 2.0 * encode_rot6d(R, layout);
    v(4) += 0.1;
    const std::optional<Eigen::Matrix3d> R_try = try_decode_rot6d(v, layout);
    ASSERT_TRUE(R_try.has_value());
    EXPECT_EQ(*R_try, decode_rot6d(v, layout));
  }
}

}  // namespace
}  // namespace egomi::math
