// Terminal and JSON forms of the episode summary: see summary_text.hpp.
#include "deploy/episode/summary_text.hpp"

#include <cmath>

#include <fmt/format.h>

namespace egomi::episode {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::string value_text(const Check& c) {
  if (!std::isfinite(c.value)) return "not measured";
  if (c.unit == "m") return fmt::format("{:.1f} mm", c.value * 1e3);
  if (c.unit == "rad") return fmt::format("{:.2f} deg", c.value * kRadToDeg);
  if (c.unit == "ms") return fmt::format("{:.1f} ms", c.value);
  return fmt::format("{:.3g}", c.value);
}

std::string limit_text(const Check& c) {
  Check limit = c;
  limit.value = c.limit;
  return (c.at_most ? "<= " : ">= ") + value_text(limit);
}

nlohmann::json stats_json(const Stats& s) {
  return {{"n", s.n}, {"mean", s.mean}, {"p50", s.p50}, {"p95", s.p95}, {"p99", s.p99}, {"max", s.max}};
}

}  // namespace

std::string summary_text(const Summary& s) {
  std::string out = fmt::format("episode: {:.1f} s, {} targets, {} measured states, {} services\n\n", s.duration_s,
                                s.targets, s.states, s.services.size());
  out += fmt::format("{:<12} {:>22} {:>22} {:>24}\n", "tracking", "position p50/p95 (mm)", "rotation p50/p95 (deg)",
                     "vs demo: pos p95 / rot p95");
  for (int e = 0; e < kEffectors; ++e) {
    const auto& t = s.tracking[e];
    const auto& d = s.demo[e];
    out += fmt::format("{:<12} {:>10.1f} / {:<9.1f} {:>10.2f} / {:<9.2f} {:>9.1f} mm / {:.2f} deg\n",
                       effector_name(static_cast<Effector>(e)), t.position_m.p50 * 1e3, t.position_m.p95 * 1e3,
                       t.rotation_rad.p50 * kRadToDeg, t.rotation_rad.p95 * kRadToDeg, d.position_m.p95 * 1e3,
                       d.rotation_rad.p95 * kRadToDeg);
  }
  out += fmt::format("lag behind the target: left {:.0f} ms, right {:.0f} ms, head {:.0f} ms\n", 1e3 * s.lag_s[0],
                     1e3 * s.lag_s[1], 1e3 * s.lag_s[2]);
  out += fmt::format("\nIK saturation: body {:.1f} %, head {:.1f} % of solves (since the first target)\n",
                     100.0 * s.ik_body_saturation, 100.0 * s.ik_head_saturation);
  out += fmt::format("inference latency: p50 {:.1f} ms (median of 1 s windows), worst window p99 {:.1f} ms\n",
                     s.inference_p50_ms.p50, s.inference_p99_ms);
  out += fmt::format("control (target/ee at the IK): interval p50 {:.1f} ms, jitter p99 {:.2f} ms, max {:.2f} ms; "
                     "the host's own timer at the same period: jitter p99 {:.2f} ms, max {:.2f} ms\n",
                     s.control_interval_ms.p50, s.control_jitter_ms.p99, s.control_jitter_ms.max,
                     s.host_timer_jitter_ms.p99, s.host_timer_jitter_ms.max);
  out += fmt::format("messages: {} received, {} dropped (seq gaps)", s.received, s.missing);
  for (const auto& [topic, c] : s.topics) {
    if (c.missing > 0) out += fmt::format("; {} {}", topic, c.missing);
  }
  out += "\n";
  if (!s.rejected.empty()) {
    out += "rejected or faulted inputs counted by the services during the episode:\n";
    for (const auto& [what, n] : s.rejected) out += fmt::format("  {} +{}\n", what, n);
  }
  out += "loops:\n";
  for (const auto& l : s.loops) {
    out += fmt::format("  {:<22} {:<14} {:>7.1f}/{:<5.0f} Hz  p99 {:>7.3f} ms  overruns {}\n", l.service, l.loop,
                       l.rate_hz, l.target_rate_hz, l.latency_p99_max_ms, l.overruns);
  }
  for (const auto& f : s.faults) out += "FAULT: " + f + "\n";
  out += "\nchecks:\n";
  for (const auto& c : s.checks) {
    out += fmt::format("  {:<4} {:<44} {:>14}  (limit {})\n", c.passed ? "ok" : "FAIL", c.name, value_text(c),
                       limit_text(c));
  }
  out += s.passed ? "result: PASS, every threshold met\n" : "result: FAIL\n";
  return out;
}

nlohmann::json summary_json(const Summary& s) {
  nlohmann::json j;
  j["passed"] = s.passed;
  j["duration_s"] = s.duration_s;
  j["targets"] = s.targets;
  j["states"] = s.states;
  for (int e = 0; e < kEffectors; ++e) {
    const std::string name = effector_name(static_cast<Effector>(e));
    j["tracking"][name] = {{"position_m", stats_json(s.tracking[e].position_m)},
                           {"rotation_rad", stats_json(s.tracking[e].rotation_rad)}};
    j["demonstration"][name] = {{"position_m", stats_json(s.demo[e].position_m)},
                                {"rotation_rad", stats_json(s.demo[e].rotation_rad)}};
  }
  j["ik_saturation"] = {{"body", s.ik_body_saturation}, {"head", s.ik_head_saturation}};
  j["lag_s"] = {{"left", s.lag_s[0]}, {"right", s.lag_s[1]}, {"head", s.lag_s[2]}};
  j["inference_latency_ms"] = {{"window_p50", stats_json(s.inference_p50_ms)}, {"worst_window_p99", s.inference_p99_ms}};
  j["control_interval_ms"] = stats_json(s.control_interval_ms);
  j["control_jitter_ms"] = stats_json(s.control_jitter_ms);
  j["host_timer_jitter_ms"] = stats_json(s.host_timer_jitter_ms);
  j["control_jitter_beyond_host_ms"] = stats_json(s.control_jitter_beyond_host_ms);
  j["messages"] = {{"received", s.received}, {"dropped", s.missing}};
  for (const auto& [topic, c] : s.topics) j["topics"][topic] = {{"received", c.received}, {"dropped", c.missing}};
  j["rejected"] = s.rejected;
  j["faults"] = s.faults;
  j["services"] = s.services;
  for (const auto& l : s.loops) {
    j["loops"].push_back({{"service", l.service}, {"loop", l.loop}, {"rate_hz", l.rate_hz},
                          {"target_rate_hz", l.target_rate_hz}, {"latency_p99_max_ms", l.latency_p99_max_ms},
                          {"overruns", l.overruns}});
  }
  for (const auto& c : s.checks) {
    j["checks"].push_back({{"name", c.name}, {"value", std::isfinite(c.value) ? nlohmann::json(c.value) : nlohmann::json()},
                           {"limit", c.limit}, {"unit", c.unit}, {"at_most", c.at_most}, {"passed", c.passed}});
  }
  return j;
}

}  // namespace egomi::episode
