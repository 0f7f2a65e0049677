// Relative frames of the policy interface (DESIGN.md, Conventions):
//  - model input: left hand and head relative to the right hand, right hand in the world;
//  - action chunks: each end-effector at step k relative to its own pose at observation
//    time ("now"), as in UMI; grippers stay absolute.
// Each has its exact inverse, on EeSample and on packed 29-D vectors / H x 29 chunks.
// The relative forms reuse EeSample; the field comments below say what each field holds.
// Pure functions, thread-safe.
#pragma once

#include <vector>

#include "services/math/ee_vector.hpp"
#include "services/math/rot6d.hpp"

namespace egomi::math {

/// In: poses in the world W. Out: X_WR unchanged, field X_WL holds X_RL = X_WR^-1 X_WL,
/// field X_WH holds X_RH = X_WR^-1 X_WH; grips unchanged.
EeSample to_relative_input(const EeSample& sample_W);

/// Exact inverse of to_relative_input: X_WL = X_WR X_RL, X_WH = X_WR X_RH.
EeSample from_relative_input(const EeSample& sample_rel);

/// Packed forms; the input is unpacked (re-orthonormalized, validated: MathError on NaN or
/// a degenerate rot6d) and the result packed in the same layout. The layout is required
/// here on purpose: a wrong one transposes every rotation without any error.
EeVector to_relative_input(const EeVector& v_W, Rot6dLayout layout);
EeVector from_relative_input(const EeVector& v_rel, Rot6dLayout layout);

/// Action chunk to relative: element k holds X_WL_now^-1 X_WL_k in field X_WL, and the
/// same for R and H with their own pose now; grips copied (absolute).
std::vector<EeSample> chunk_to_relative(const std::vector<EeSample>& chunk_W,
                                        const EeSample& now_W);

/// Exact inverse of chunk_to_relative: X_WE_k = X_WE_now X_rel_k for E in {L, R, H}.
std::vector<EeSample> chunk_to_absolute(const std::vector<EeSample>& chunk_rel,
                                        const EeSample& now_W);

/// Packed forms, one row per step; now_W is the absolute observation packed in the same
/// layout. MathError (naming the row) on NaN or a degenerate rot6d.
EeChunk chunk_to_relative(const EeChunk& chunk_W, const EeVector& now_W, Rot6dLayout layout);
EeChunk chunk_to_absolute(const EeChunk& chunk_rel, const EeVector& now_W,
                          Rot6dLayout layout);

}  // namespace egomi::math
