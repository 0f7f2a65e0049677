// What the episode monitor records of one run of the stack: end-effector targets and measured
// states, sequence gaps per topic and the health reports of every service. Plain data, filled
// by the DDS side (monitor_main.cpp) and read by the pure evaluation (episode_summary.hpp).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "services/core/loop_monitor.hpp"
#include "services/math/ee_vector.hpp"

namespace egomi::episode {

// One target/ee sample as the IK receives it.
struct TargetSample {
  int64_t receive_mono_ns = 0;     // CLOCK_MONOTONIC at the monitor
  int64_t stamp_ns = 0;            // the time the target is meant for (CLOCK_REALTIME)
  int64_t observation_stamp_ns = 0;
  math::EeSample ee;
};

// One state/ee sample: forward kinematics of measured joints.
struct StateSample {
  int64_t stamp_ns = 0;  // measurement time (CLOCK_REALTIME)
  math::EeSample ee;
};

// One loop of one health report: the fields of LoopStats (idl/Health.idl) as services/core
// keeps them.
using LoopReport = LoopSnapshot;

// One health report of one service.
struct HealthReport {
  int64_t receive_mono_ns = 0;
  int64_t pid = 0;
  std::string state;  // lifecycle name: ACTIVE, ERROR, ...
  std::map<std::string, LoopReport> loops;
  std::map<std::string, uint64_t> errors;
  std::string message;
};

struct RunLog {
  int64_t start_mono_ns = 0;  // the episode: from the first target on
  int64_t end_mono_ns = 0;
  std::vector<TargetSample> targets;
  std::vector<StateSample> states;  // from before the episode on (the anchor pose)
  // Health reports per service instance, in arrival order.
  std::map<std::string, std::vector<HealthReport>> health;
  // Per topic: samples received and samples missing in the publisher's seq numbering.
  struct TopicCount {
    uint64_t received = 0;
    uint64_t missing = 0;
  };
  std::map<std::string, TopicCount> topics;
  // The monitor's own timer at the control period (timer_probe.hpp): the host's jitter.
  std::vector<int64_t> timer_probe_wake_mono_ns;
};

}  // namespace egomi::episode
