// The evaluation of ./egomi sparks eval (docs/sparks.md): keyframe recall on the scripted
// memory task (look left at the side table, look back, pick the can of the side can's
// colour) for SPARKS against two baselines with the same K.
//
// Episodes: the head pose stream of capture_svc/synth's OperatorScript, sampled at `fps`
// on the scene `./egomi synth --task memory --seed N` builds (the same motion as the
// rendered raw episodes; no rendering, no video, so hundreds of episodes take seconds).
// "Frame shows the side table": a grid of points over the side table's top (the box
// side_table_top of capture_svc/camera's TabletopScene) projected through the head camera
// model (pinhole, horizontal FOV hfov, width x height, SceneRenderer's axes): the frame shows
// it when at least min_visible_fraction of the points are in front of the camera and inside
// the image. Decision steps: the steps from the end of the first look at the side table (the
// first frame after it that does not show it) up to and including the pick (the right trigger
// first reaches 0.5) at which the side table is out of view (looking at a can on the left of
// the table can bring it back into view; those steps do not count). Recall of a
// method: the fraction of decision steps whose memory holds at least one frame that shows
// the side table. Pure: no files (eval_report.hpp writes them).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sparks_svc/head_view.hpp"
#include "sparks_svc/sparks_params.hpp"

namespace egomi::sparks {

struct EvalOptions {
  int episodes = 20;
  uint32_t first_seed = 1;
  double fps = 30.0;
  SparksParams params;                       // K and the selection; L is swept
  std::vector<int> lookbacks_L = {50, 100, 200};
  double hfov_rad = 1.5708;                  // the simulated head camera's (capture_svc)
  int width_px = 1280;
  int height_px = 720;
  int grid = 5;                              // grid x grid points over the table top
  double min_visible_fraction = 0.5;
};

// One episode's pose stream and its ground truth.
struct MemoryEpisode {
  uint32_t seed = 0;
  std::vector<HeadView> views;
  std::vector<double> visible_fraction;  // of the side table, per frame
  std::vector<uint8_t> shows_table;     // 1 when the frame shows the side table
  int64_t first_decision = -1;           // end of the first look at the side table, -1: none
  int64_t pick = -1;                     // the step the right hand closes on the can
  std::vector<int64_t> decision_steps;   // in [first_decision, pick], table out of view
};

MemoryEpisode make_memory_episode(uint32_t seed, const EvalOptions& options);

// The fraction of `points_W` in front of the head camera at X_WH (body axes: x forward)
// and inside the image.
double visible_fraction(const std::vector<Eigen::Vector3d>& points_W, const Eigen::Isometry3d& X_WH,
                        const EvalOptions& options);

struct MethodResult {
  std::string method;        // "sparks", "fixed_window", "uniform_stride"
  int lookback_L = 0;        // window of sparks and uniform_stride (fixed_window: K)
  int keyframes_K = 0;
  int64_t decision_steps = 0;
  int64_t hits = 0;
  double recall = 0.0;       // hits / decision_steps
  std::vector<double> per_episode_recall;
};

// Per decision step of `episode`, whether the memory rows (K per step) hold a table frame.
int64_t count_hits(const MemoryEpisode& episode, const std::vector<int64_t>& rows, int K);

struct EvalResult {
  EvalOptions options;
  std::vector<MethodResult> methods;  // sparks and uniform_stride per L, then fixed_window
  std::vector<MemoryEpisode> episodes;
  double seconds = 0.0;
};

EvalResult run_memory_eval(const EvalOptions& options);

}  // namespace egomi::sparks
