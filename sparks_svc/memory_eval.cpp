// Keyframe recall on the scripted memory task (memory_eval.hpp).
#include "sparks_svc/memory_eval.hpp"

#include <chrono>
#include <cmath>
#include <random>

#include "capture_svc/camera/scene_renderer.hpp"
#include "capture_svc/camera/tabletop_scene.hpp"
#include "capture_svc/synth/operator_script.hpp"
#include "sparks_svc/index_episode.hpp"

namespace egomi::sparks {
namespace {

// The scene of ./egomi synth for `seed` (capture_svc/synth/synth_main.cpp make_scene): the
// camera scene's boxes give the operator's layout, the side can takes a table can's colour.
capture::SceneLayout synth_layout(const camera::TabletopScene& base, uint32_t seed) {
  std::vector<const camera::SceneBox*> cans;
  for (const auto& b : base.boxes()) {
    if (b.name.rfind("can_", 0) == 0 && b.name != "can_side") cans.push_back(&b);
  }
  std::mt19937 rng(seed ^ 0x5eedu);
  const camera::SceneBox* cue = cans[std::uniform_int_distribution<std::size_t>(0, cans.size() - 1)(rng)];
  capture::SceneLayout layout;
  for (const auto& b : base.boxes()) {
    if (b.name == "can_side") {
      layout.side_can_W = b.p_WB - Eigen::Vector3d(0, 0, b.size_m.z() / 2);
    } else if (b.name.rfind("can_", 0) == 0) {
      layout.cans_W.push_back(b.p_WB - Eigen::Vector3d(0, 0, b.size_m.z() / 2));
      layout.can_colours.push_back(b.name.substr(4));
    } else if (b.name == "bin_left") {
      layout.bin_left_W = b.p_WB;
    } else if (b.name == "bin_right") {
      layout.bin_right_W = b.p_WB;
    }
  }
  layout.side_can_colour = cue->name.substr(4);
  return layout;
}

std::vector<Eigen::Vector3d> table_top_points(const camera::TabletopScene& scene, int grid) {
  std::vector<Eigen::Vector3d> points;
  for (const auto& b : scene.boxes()) {
    if (b.name != "side_table_top") continue;
    const double z = b.p_WB.z() + b.size_m.z() / 2;
    for (int i = 0; i < grid; ++i) {
      for (int j = 0; j < grid; ++j) {
        const double u = grid == 1 ? 0.5 : static_cast<double>(i) / (grid - 1);
        const double v = grid == 1 ? 0.5 : static_cast<double>(j) / (grid - 1);
        const Eigen::Vector3d local((u - 0.5) * b.size_m.x(), (v - 0.5) * b.size_m.y(), 0.0);
        points.push_back(Eigen::Vector3d(b.p_WB.x(), b.p_WB.y(), z) +
                         Eigen::AngleAxisd(b.yaw_rad, Eigen::Vector3d::UnitZ()) * local);
      }
    }
  }
  return points;
}

}  // namespace

double visible_fraction(const std::vector<Eigen::Vector3d>& points_W, const Eigen::Isometry3d& X_WH,
                        const EvalOptions& o) {
  if (points_W.empty()) return 0.0;
  const camera::PinholeIntrinsics k = camera::PinholeIntrinsics::from_hfov(o.width_px, o.height_px, o.hfov_rad);
  const Eigen::Isometry3d X_HW = X_WH.inverse();
  int in = 0;
  for (const Eigen::Vector3d& p_W : points_W) {
    const Eigen::Vector3d p_H = X_HW * p_W;  // body axes: x forward, y left, z up
    if (p_H.x() <= camera::SceneRenderer::kNearPlaneM) continue;
    const double u = k.cx_px + k.fx_px * (-p_H.y() / p_H.x());  // optical x right = -y
    const double v = k.cy_px + k.fy_px * (-p_H.z() / p_H.x());  // optical y down = -z
    in += (u >= 0 && u < k.width_px && v >= 0 && v < k.height_px) ? 1 : 0;
  }
  return static_cast<double>(in) / static_cast<double>(points_W.size());
}

MemoryEpisode make_memory_episode(uint32_t seed, const EvalOptions& o) {
  const camera::TabletopScene scene = camera::TabletopScene::make_default(seed);
  const capture::OperatorScript script(capture::SynthTask::kMemory, seed, synth_layout(scene, seed));
  const std::vector<Eigen::Vector3d> points = table_top_points(scene, o.grid);
  MemoryEpisode e;
  e.seed = seed;
  const auto n = static_cast<int64_t>(std::floor(script.duration_s() * o.fps)) + 1;
  int64_t pick = -1;
  for (int64_t i = 0; i < n; ++i) {
    const capture::OperatorSample s = script.sample(static_cast<double>(i) / o.fps);
    e.views.push_back(head_view(s.X_WH));
    e.visible_fraction.push_back(visible_fraction(points, s.X_WH, o));
    e.shows_table.push_back(e.visible_fraction.back() >= o.min_visible_fraction ? 1 : 0);
    if (pick < 0 && s.trigger_right >= 0.5) pick = i;
  }
  int64_t first_seen = -1;
  for (int64_t i = 0; i < n && first_seen < 0; ++i) {
    if (e.shows_table[static_cast<std::size_t>(i)]) first_seen = i;
  }
  int64_t look_end = -1;
  for (int64_t i = std::max<int64_t>(first_seen, 0); first_seen >= 0 && i < n && look_end < 0; ++i) {
    if (!e.shows_table[static_cast<std::size_t>(i)]) look_end = i;
  }
  if (pick >= 0 && look_end >= 0 && look_end <= pick) {
    e.first_decision = look_end;
    e.pick = pick;
    for (int64_t t = look_end; t <= pick; ++t) {
      if (!e.shows_table[static_cast<std::size_t>(t)]) e.decision_steps.push_back(t);
    }
  }
  return e;
}

int64_t count_hits(const MemoryEpisode& e, const std::vector<int64_t>& rows, int K) {
  int64_t hits = 0;
  for (const int64_t t : e.decision_steps) {
    bool hit = false;
    for (int k = 0; k < K && !hit; ++k) {
      const int64_t tau = rows[static_cast<std::size_t>(t * K + k)];
      hit = tau >= 0 && e.shows_table[static_cast<std::size_t>(tau)];
    }
    hits += hit ? 1 : 0;
  }
  return hits;
}

EvalResult run_memory_eval(const EvalOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  EvalResult result;
  result.options = options;
  for (int i = 0; i < options.episodes; ++i) {
    result.episodes.push_back(make_memory_episode(options.first_seed + static_cast<uint32_t>(i), options));
  }
  const int K = options.params.keyframes_K;
  const auto tally = [&](MethodResult m, const auto& rows_of) {
    for (const MemoryEpisode& e : result.episodes) {
      if (e.decision_steps.empty()) continue;
      const auto steps = static_cast<int64_t>(e.decision_steps.size());
      const int64_t hits = count_hits(e, rows_of(e), K);
      m.decision_steps += steps;
      m.hits += hits;
      m.per_episode_recall.push_back(static_cast<double>(hits) / static_cast<double>(steps));
    }
    m.recall = m.decision_steps > 0 ? static_cast<double>(m.hits) / static_cast<double>(m.decision_steps) : 0.0;
    result.methods.push_back(std::move(m));
  };
  for (int L : options.lookbacks_L) {
    SparksParams p = options.params;
    p.lookback_L = L;
    tally(MethodResult{"sparks", L, K, 0, 0, 0.0, {}}, [&](const MemoryEpisode& e) { return index_episode(e.views, p); });
    tally(MethodResult{"uniform_stride", L, K, 0, 0, 0.0, {}}, [&](const MemoryEpisode& e) {
      return index_uniform_stride(static_cast<int64_t>(e.views.size()), K, L);
    });
  }
  tally(MethodResult{"fixed_window", K, K, 0, 0, 0.0, {}},
        [&](const MemoryEpisode& e) { return index_fixed_window(static_cast<int64_t>(e.views.size()), K); });
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace egomi::sparks
