// The evaluation of one episode of the stack: what `./egomi demo` prints at the end and puts
// in its report, and the pass/fail checks against configured thresholds. Pure: a RunLog and
// the demonstration in, numbers out.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "deploy/episode/run_log.hpp"
#include "deploy/episode/tracking.hpp"

namespace egomi::episode {

struct Thresholds {
  double hand_position_p95_m = 0.03;        // measured vs commanded target
  double head_rotation_p95_rad = 0.035;     // 2 degrees: the head meets the hands' standard
  double head_position_p95_m = 0.01;
  double demo_hand_position_p95_m = 0.08;   // measured vs the demonstration on the robot
  double demo_head_rotation_p95_rad = 0.15;
  double ik_body_saturation_max_fraction = 0.2;  // solves outside tolerance
  double ik_head_saturation_max_fraction = 0.02;
  double inference_latency_p99_max_ms = 250.0;
  double control_jitter_p99_max_ms = 15.0;  // |target interval - period| at the IK's side, less the host's own
  double dropped_max_fraction = 0.01;       // seq gaps over all tracked topics
  double target_rate_min_fraction = 0.9;    // targets received vs duration x rate
};

struct Stats {
  std::size_t n = 0;
  double mean = 0.0;
  double p50 = 0.0;
  double p95 = 0.0;
  double p99 = 0.0;
  double max = 0.0;
};
Stats stats_of(std::vector<double> values);

struct EffectorErrors {
  Stats position_m;
  Stats rotation_rad;
};

struct LoopSummary {
  std::string service;
  std::string loop;
  double rate_hz = 0.0;         // mean over the episode's reports
  double target_rate_hz = 0.0;
  double latency_p99_max_ms = 0.0;
  uint64_t overruns = 0;        // during the episode
};

struct Check {
  std::string name;
  double value = 0.0;
  double limit = 0.0;
  std::string unit;
  bool at_most = true;  // value <= limit passes; false: value >= limit passes
  bool passed = false;
};

struct Summary {
  double duration_s = 0.0;
  std::size_t targets = 0;
  std::size_t states = 0;
  EffectorErrors tracking[kEffectors];  // against the commanded target
  EffectorErrors demo[kEffectors];      // against the demonstration
  double lag_s[kEffectors] = {0.0, 0.0, 0.0};  // how far the measured trails the target (tracking_lag_s)
  ErrorSeries tracking_series;
  ErrorSeries demo_series;
  Trajectory commanded;                 // for the plots
  Trajectory measured;
  Trajectory demonstration;
  double demo_phase_s = 0.0;          // where in the demonstration the episode began (estimated)
  double ik_body_saturation = 0.0;  // fraction of solves
  double ik_head_saturation = 0.0;
  bool ik_seen = false;
  Stats inference_p50_ms;           // over the gateway's 1 s health windows
  double inference_p99_ms = 0.0;    // the worst window's p99
  std::vector<double> inference_window_t_s, inference_window_p50_ms, inference_window_p99_ms;
  Stats control_interval_ms;
  Stats control_jitter_ms;
  Stats host_timer_jitter_ms;           // the monitor's own timer at the same period, same run
  Stats control_jitter_beyond_host_ms;  // per interval: its jitter less the host timer's over its span
  std::vector<double> control_interval_t_s, control_interval_series_ms;
  std::vector<LoopSummary> loops;
  uint64_t received = 0;
  uint64_t missing = 0;
  std::map<std::string, RunLog::TopicCount> topics;
  std::map<std::string, uint64_t> rejected;  // "service: reason" -> increase during the episode
  std::vector<std::string> faults;           // services in ERROR, lost or restarted
  std::vector<std::string> services;
  std::vector<Check> checks;
  bool passed = false;
};

struct Demonstration {
  std::vector<math::EeSample> frames;
  double fps = 25.0;
};

// `control_rate_hz`: the gateway's target rate; `health_lost_s`: a service silent this long
// during the episode counts as lost.
Summary summarize(const RunLog& log, const Demonstration& demo, const Thresholds& thresholds,
                  double control_rate_hz, double health_lost_s);

}  // namespace egomi::episode
