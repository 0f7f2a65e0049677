// The 6-D rotation representation of Zhou et al. ("On the Continuity of Rotation
// Representations in Neural Networks", CVPR 2019) in both layouts used by datasets and
// models, and its Gram-Schmidt decoding. The layout is a named setting (rot6d_layout) that
// travels with every dataset and is checked by the gateway: decoding with the wrong layout
// silently yields R^T, not an error. Pure functions, thread-safe.
#pragma once

#include <optional>
#include <string_view>

#include <Eigen/Core>

#include "services/math/se3.hpp"

namespace egomi::math {

/// Which two 3-vectors of R a rot6d vector holds.
///
/// | layout   | v(0..2)  | v(3..5)  | decoded b1, b2, b3 placed as |
/// |----------|----------|----------|------------------------------|
/// | kColumns | R(:, 0)  | R(:, 1)  | columns of R                 |
/// | kRows    | R(0, :)  | R(1, :)  | rows of R                    |
enum class Rot6dLayout { kColumns, kRows };

/// The default layout (config key rot6d_layout: columns).
inline constexpr Rot6dLayout kDefaultRot6dLayout = Rot6dLayout::kColumns;

/// Parses "columns" or "rows" (exact, lower case). Throws MathError naming the value found.
Rot6dLayout parse_rot6d_layout(std::string_view text);

/// "columns" or "rows".
std::string_view to_string(Rot6dLayout layout);

/// Decoding rejects |a1| or |a2| below this, and a2 whose angle to a1 has a sine below it
/// (|a1 x a2| / (|a1| |a2|) < kRot6dDegenerateTolerance). Absolute on the lengths: model
/// outputs are O(1), a vector of length 1e-9 carries no direction.
inline constexpr double kRot6dDegenerateTolerance = 1e-9;

/// v = [a1; a2] with a1, a2 the first two columns (kColumns) or rows (kRows) of R.
Vector6d encode_rot6d(const Eigen::Matrix3d& R, Rot6dLayout layout = kDefaultRot6dLayout);

/// Gram-Schmidt: b1 = a1 / |a1|, b2 = normalize(a2 - (b1 . a2) b1), b3 = b1 x b2, placed as
/// columns (kColumns) or rows (kRows) of the result, which is orthonormal with det +1 for
/// any accepted input (a scaled or skewed pair is fine). b2 is re-orthogonalized once more
/// against b1 ("twice is enough"), which only matters when a2 is close to parallel.
/// Throws MathError on non-finite input, a short a1 or a2, or a2 parallel to a1, e.g.
/// "rot6d: second vector parallel to first (|cross| = 3e-12)".
Eigen::Matrix3d decode_rot6d(const Vector6d& v, Rot6dLayout layout = kDefaultRot6dLayout);

/// As decode_rot6d, but returns std::nullopt instead of throwing; allocation-free, for
/// control loops. Same implementation and tolerances.
std::optional<Eigen::Matrix3d> try_decode_rot6d(const Vector6d& v,
                                                Rot6dLayout layout = kDefaultRot6dLayout);

}  // namespace egomi::math
