// The evaluation of one episode: see episode_summary.hpp.
#include "deploy/episode/episode_summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>

namespace egomi::episode {

Stats stats_of(std::vector<double> values) {
  Stats s;
  s.n = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  auto at = [&](double q) {
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size()))) - 1;
    return values[std::min(i, values.size() - 1)];
  };
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  s.p50 = at(0.50);
  s.p95 = at(0.95);
  s.p99 = at(0.99);
  s.max = values.back();
  return s;
}

namespace {

double seconds_between(int64_t from_ns, int64_t to_ns) { return static_cast<double>(to_ns - from_ns) * 1e-9; }

EffectorErrors effector_errors(const ErrorSeries& series, int e) {
  std::vector<double> p, r;
  for (const auto& err : series.per_effector[e]) {
    p.push_back(err.position_m);
    r.push_back(err.rotation_rad);
  }
  return {stats_of(std::move(p)), stats_of(std::move(r))};
}

// The report in force at `t_ns` (the last one received at or before it), else the first.
const HealthReport* report_at(const std::vector<HealthReport>& reports, int64_t t_ns) {
  const HealthReport* found = nullptr;
  for (const auto& r : reports) {
    if (r.receive_mono_ns > t_ns) break;
    found = &r;
  }
  return found != nullptr ? found : (reports.empty() ? nullptr : &reports.front());
}

// Intervals between consecutive times in [from_ns, to_ns] (ms), and each one's distance from
// the period (ms): the jitter of a periodic arrival or wake-up.
struct Intervals {
  std::vector<double> t_s, interval_ms, jitter_ms;
};
Intervals intervals_of(const std::vector<int64_t>& times_ns, int64_t from_ns, int64_t to_ns, double period_ms) {
  Intervals out;
  for (std::size_t i = 1; i < times_ns.size(); ++i) {
    if (times_ns[i - 1] < from_ns || times_ns[i] > to_ns) continue;
    const double dt_ms = static_cast<double>(times_ns[i] - times_ns[i - 1]) * 1e-6;
    out.t_s.push_back(seconds_between(from_ns, times_ns[i]));
    out.interval_ms.push_back(dt_ms);
    out.jitter_ms.push_back(std::abs(dt_ms - period_ms));
  }
  return out;
}

// Each arrival interval's distance from the period less the host timer's worst distance
// over the same span (its wake-ups from the interval's start to one period past its end, as
// a wake-up delayed by the same stall lands after it): the stack's share, interval by
// interval. A host stall stretches both and cancels; a stalled control loop does not.
std::vector<double> beyond_host(const Intervals& arrivals, const Intervals& host, double period_ms) {
  std::vector<double> out;
  std::size_t first = 0;
  for (std::size_t k = 0; k < arrivals.t_s.size(); ++k) {
    const double start_s = arrivals.t_s[k] - arrivals.interval_ms[k] * 1e-3;
    const double end_s = arrivals.t_s[k] + period_ms * 1e-3;
    while (first < host.t_s.size() && host.t_s[first] < start_s) ++first;
    double host_ms = 0.0;
    for (std::size_t j = first; j < host.t_s.size() && host.t_s[j] <= end_s; ++j) {
      host_ms = std::max(host_ms, host.jitter_ms[j]);
    }
    out.push_back(std::max(0.0, arrivals.jitter_ms[k] - host_ms));
  }
  return out;
}

uint64_t increase(uint64_t before, uint64_t after) { return after >= before ? after - before : after; }

void summarize_health(const RunLog& log, double health_lost_s, Summary& s) {
  for (const auto& [service, reports] : log.health) {
    s.services.push_back(service);
    const HealthReport* first = report_at(reports, log.start_mono_ns);
    const HealthReport* last = report_at(reports, log.end_mono_ns);
    if (first == nullptr || last == nullptr) continue;
    if (first->pid != last->pid) {
      s.faults.push_back(fmt::format("{}: restarted during the episode (pid {} -> {})", service, first->pid, last->pid));
    }
    int64_t previous_ns = log.start_mono_ns;
    double longest_gap_s = 0.0;
    bool error_seen = false;
    for (const auto& r : reports) {
      if (r.receive_mono_ns < log.start_mono_ns || r.receive_mono_ns > log.end_mono_ns) continue;
      longest_gap_s = std::max(longest_gap_s, seconds_between(previous_ns, r.receive_mono_ns));
      previous_ns = r.receive_mono_ns;
      if (r.state == "ERROR" && !error_seen) {
        error_seen = true;
        s.faults.push_back(fmt::format("{}: ERROR ({})", service, r.message));
      }
    }
    longest_gap_s = std::max(longest_gap_s, seconds_between(previous_ns, log.end_mono_ns));
    if (longest_gap_s > health_lost_s) {
      s.faults.push_back(fmt::format("{}: no health for {:.1f} s (lost)", service, longest_gap_s));
    }
    for (const auto& [reason, count] : last->errors) {
      const auto before = first->errors.find(reason);
      const uint64_t grown = increase(before == first->errors.end() ? 0 : before->second, count);
      if (grown > 0 && first != last) s.rejected[service + ": " + reason] = grown;
    }
    auto error_delta = [&](const std::string& reason) {
      const auto a = first->errors.find(reason);
      const auto b = last->errors.find(reason);
      return b == last->errors.end() ? 0 : increase(a == first->errors.end() ? 0 : a->second, b->second);
    };
    for (const auto& [name, loop] : last->loops) {
      const auto before = first->loops.find(name);
      const uint64_t iterations = increase(before == first->loops.end() ? 0 : before->second.iterations, loop.iterations);
      if (name == "body_solver" || name == "head_solver") {
        s.ik_seen = true;
        const bool body = name == "body_solver";
        const std::string saturated_reason = body ? "body_saturated" : "head_saturated";
        // ik_svc solves nothing before its first target, so its counts since start are the
        // counts since the first target, whenever the monitor started (docs/demo.md).
        const auto solves = last->loops.find(body ? "body_solve" : "head_solve");
        double fraction = 1.0;
        if (solves != last->loops.end()) {
          const auto it = last->errors.find(saturated_reason);
          const double saturated = it == last->errors.end() ? 0.0 : static_cast<double>(it->second);
          if (solves->second.iterations > 0) fraction = saturated / static_cast<double>(solves->second.iterations);
        } else if (iterations > 0) {
          fraction = static_cast<double>(error_delta(saturated_reason)) / static_cast<double>(iterations);
        }
        (body ? s.ik_body_saturation : s.ik_head_saturation) = fraction;
      }
      LoopSummary ls{service, name, 0.0, loop.target_rate_hz, 0.0,
                     increase(before == first->loops.end() ? 0 : before->second.overruns, loop.overruns)};
      std::size_t n = 0;
      for (const auto& r : reports) {
        if (r.receive_mono_ns < log.start_mono_ns || r.receive_mono_ns > log.end_mono_ns) continue;
        const auto it = r.loops.find(name);
        if (it == r.loops.end()) continue;
        ls.rate_hz += it->second.rate_hz;
        ls.latency_p99_max_ms = std::max(ls.latency_p99_max_ms, it->second.latency_p99_ms);
        ++n;
        if (name == "inference" && it->second.rate_hz > 0.0) {
          s.inference_window_t_s.push_back(seconds_between(log.start_mono_ns, r.receive_mono_ns));
          s.inference_window_p50_ms.push_back(it->second.latency_p50_ms);
          s.inference_window_p99_ms.push_back(it->second.latency_p99_ms);
        }
      }
      if (n > 0) ls.rate_hz /= static_cast<double>(n);
      s.loops.push_back(ls);
    }
  }
  s.inference_p50_ms = stats_of(s.inference_window_p50_ms);
  for (const double v : s.inference_window_p99_ms) s.inference_p99_ms = std::max(s.inference_p99_ms, v);
}

// The demonstration from frame `first` on, as the replay server serves it: looping back to
// frame 0 after the last, `count` frames.
std::vector<math::EeSample> looped_from(const Demonstration& demo, std::size_t first, std::size_t count) {
  std::vector<math::EeSample> out;
  if (demo.frames.empty()) return out;
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) out.push_back(demo.frames[(first + k) % demo.frames.size()]);
  return out;
}

// Head rotation weighs against hand positions in the phase search as 10 cm per radian.
constexpr double kPhaseRotationWeight_m_per_rad = 0.1;

// The demonstration frame the episode began at: the replay server counts frames from its own
// first request, which a monitor started later does not see, and loops the demonstration. The
// phase whose demonstration, applied from the anchor, is nearest to the measured effectors
// (mean hand position error plus the head's rotation error at 10 cm per radian: the hands
// repeat every few seconds, the head's motion does not) wins; every frame is tried.
std::size_t demonstration_phase(const Demonstration& demo, const math::EeSample& anchor, const Trajectory& measured,
                                double episode_s) {
  const auto count = static_cast<std::size_t>(std::ceil(episode_s * demo.fps)) + 2;
  std::size_t best = 0;
  double best_error = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < demo.frames.size(); ++f) {
    const Trajectory t = demonstration_on_robot(looped_from(demo, f, count), demo.fps, anchor, 0.0);
    const ErrorSeries e = errors_against(t, measured);
    double sum = 0.0;
    for (std::size_t i = 0; i < e.t_s.size(); ++i) {
      sum += e.per_effector[0][i].position_m + e.per_effector[1][i].position_m +
             kPhaseRotationWeight_m_per_rad * e.per_effector[2][i].rotation_rad;
    }
    const double mean = e.t_s.empty() ? std::numeric_limits<double>::infinity() : sum / static_cast<double>(e.t_s.size());
    if (mean < best_error) {
      best_error = mean;
      best = f;
    }
  }
  return best;
}

void add_check(Summary& s, std::string name, double value, double limit, std::string unit, bool at_most = true) {
  const bool ok = std::isfinite(value) && (at_most ? value <= limit : value >= limit);
  s.checks.push_back(Check{std::move(name), value, limit, std::move(unit), at_most, ok});
}

}  // namespace

Summary summarize(const RunLog& log, const Demonstration& demo, const Thresholds& th,
                  double control_rate_hz, double health_lost_s) {
  Summary s;
  s.duration_s = seconds_between(log.start_mono_ns, log.end_mono_ns);
  s.targets = log.targets.size();
  const int64_t t0_ns = log.targets.empty() ? 0 : log.targets.front().observation_stamp_ns;
  for (const auto& t : log.targets) {
    s.commanded.t_s.push_back(seconds_between(t0_ns, t.stamp_ns));
    s.commanded.ee.push_back(t.ee);
  }
  const int64_t end_rt_ns = log.targets.empty() ? 0 : log.targets.back().stamp_ns;
  for (const auto& st : log.states) {
    if (st.stamp_ns > end_rt_ns) continue;
    s.measured.t_s.push_back(seconds_between(t0_ns, st.stamp_ns));
    s.measured.ee.push_back(st.ee);
  }
  s.states = s.measured.t_s.size();
  s.tracking_series = errors_against(s.commanded, s.measured);
  if (!s.measured.empty() && !log.targets.empty()) {
    const math::EeSample anchor = [&] {
      math::EeSample a;
      a.X_WL = pose_at(s.measured, Effector::kLeft, 0.0);
      a.X_WR = pose_at(s.measured, Effector::kRight, 0.0);
      a.X_WH = pose_at(s.measured, Effector::kHead, 0.0);
      return a;
    }();
    Trajectory after_anchor;
    for (std::size_t i = 0; i < s.measured.t_s.size(); ++i) {
      if (s.measured.t_s[i] < 0.0 || s.measured.t_s[i] > s.commanded.t_s.back()) continue;
      after_anchor.t_s.push_back(s.measured.t_s[i]);
      after_anchor.ee.push_back(s.measured.ee[i]);
    }
    const std::size_t first_frame = demonstration_phase(demo, anchor, after_anchor, s.commanded.t_s.back());
    s.demo_phase_s = static_cast<double>(first_frame) / demo.fps;
    s.demonstration = demonstration_on_robot(
        looped_from(demo, first_frame, static_cast<std::size_t>(std::ceil(s.commanded.t_s.back() * demo.fps)) + 2),
        demo.fps, anchor, 0.0);
    s.demo_series = errors_against(s.demonstration, after_anchor);
  }
  for (int e = 0; e < kEffectors; ++e) {
    s.tracking[e] = effector_errors(s.tracking_series, e);
    s.demo[e] = effector_errors(s.demo_series, e);
    s.lag_s[e] = tracking_lag_s(s.commanded, s.measured, static_cast<Effector>(e));
  }

  const double period_ms = 1e3 / control_rate_hz;
  std::vector<int64_t> arrivals_ns;
  for (const auto& t : log.targets) arrivals_ns.push_back(t.receive_mono_ns);
  Intervals control = intervals_of(arrivals_ns, log.start_mono_ns, log.end_mono_ns, period_ms);
  const Intervals host = intervals_of(log.timer_probe_wake_mono_ns, log.start_mono_ns, log.end_mono_ns, period_ms);
  s.control_jitter_beyond_host_ms = stats_of(beyond_host(control, host, period_ms));
  s.host_timer_jitter_ms = stats_of(host.jitter_ms);
  s.control_interval_t_s = control.t_s;
  s.control_interval_series_ms = control.interval_ms;
  s.control_interval_ms = stats_of(std::move(control.interval_ms));
  s.control_jitter_ms = stats_of(std::move(control.jitter_ms));

  s.topics = log.topics;
  for (const auto& [topic, count] : log.topics) {
    s.received += count.received;
    s.missing += count.missing;
  }
  summarize_health(log, health_lost_s, s);

  const double expected_targets = s.duration_s * control_rate_hz;
  add_check(s, "targets received / expected", expected_targets > 0 ? static_cast<double>(s.targets) / expected_targets : 0.0,
            th.target_rate_min_fraction, "", false);
  const int L = static_cast<int>(Effector::kLeft), R = static_cast<int>(Effector::kRight), H = static_cast<int>(Effector::kHead);
  add_check(s, "hand position error p95 (vs target)", std::max(s.tracking[L].position_m.p95, s.tracking[R].position_m.p95),
            th.hand_position_p95_m, "m");
  add_check(s, "head rotation error p95 (vs target)", s.tracking[H].rotation_rad.p95, th.head_rotation_p95_rad, "rad");
  add_check(s, "head position error p95 (vs target)", s.tracking[H].position_m.p95, th.head_position_p95_m, "m");
  add_check(s, "hand position error p95 (vs demonstration)", std::max(s.demo[L].position_m.p95, s.demo[R].position_m.p95),
            th.demo_hand_position_p95_m, "m");
  add_check(s, "head rotation error p95 (vs demonstration)", s.demo[H].rotation_rad.p95, th.demo_head_rotation_p95_rad, "rad");
  const double nan = std::nan("");
  add_check(s, "IK saturation, body solver", s.ik_seen ? s.ik_body_saturation : nan, th.ik_body_saturation_max_fraction, "");
  add_check(s, "IK saturation, head solver", s.ik_seen ? s.ik_head_saturation : nan, th.ik_head_saturation_max_fraction, "");
  add_check(s, "inference latency p99", s.inference_window_p99_ms.empty() ? nan : s.inference_p99_ms,
            th.inference_latency_p99_max_ms, "ms");
  // The stack's share of the jitter: what the host's own timer shows over the same span is
  // the machine's, not the stack's (a shared, loaded machine stretches both alike).
  add_check(s, "control jitter p99, less the host's",
            s.control_jitter_ms.n > 0 && s.host_timer_jitter_ms.n > 0 ? s.control_jitter_beyond_host_ms.p99 : nan,
            th.control_jitter_p99_max_ms, "ms");
  const double total = static_cast<double>(s.received + s.missing);
  add_check(s, "dropped messages", total > 0 ? static_cast<double>(s.missing) / total : nan, th.dropped_max_fraction, "");
  add_check(s, "faults (ERROR, lost, restarted)", static_cast<double>(s.faults.size()), 0.0, "");
  s.passed = std::all_of(s.checks.begin(), s.checks.end(), [](const Check& c) { return c.passed; });
  return s;
}

}  // namespace egomi::episode
