// The "head envelope" rows of benchmark `ik`: the head solver tracking human head motions
// tick by tick, exactly as ik_svc's head thread does at 50 Hz (the service's head options,
// the neck driver's velocity and acceleration limits, the previous command as seed and
// q_prev, v_prev from the previous two commands), next to the old head design (camera along
// the flange axis, rest at mid-limits, w 50/10, no acceleration limit) on the same motions.
//
// Targets: X_WC*(t) = X_WC0 * X_C0C(t), X_WC0 the design's camera at its rest posture (the new
// design: q_torso nominal and q_nom) and X_C0C a human head turned about a neck pivot
// (head_trajectory.hpp: yaw +-90 deg, pitch 45 deg down to 20 deg up, roll +-10 deg, pivot
// shifted up to +-10 cm per axis, peak angular speed 1 or 2 rad/s). The old design cannot
// reach the new design's forward-looking X_WC0, hence each design's own. Method and numbers:
// docs/ik_svc.md "Head envelope (issue 15)".
//
// Threading: call from one thread (the solvers' timing is wall clock on that thread).
#pragma once

#include "tests/bench/bench_report.hpp"

namespace egomi::ik {

/// Runs both speeds for the new and the old head design and adds their rows to `report`;
/// prints where in the envelope each design saturates. quick: 3 trajectories per case
/// instead of 80. Throws std::runtime_error (or config::ConfigError) when the scene, the
/// neck driver configuration or the temporary old-design scene cannot be read or written.
void add_head_envelope_rows(bench::BenchReport& report, bool quick);

}  // namespace egomi::ik
