// The episode monitor's evaluation: what `./egomi demo` concludes from a recorded run.
#include <gtest/gtest.h>

#include <cmath>

#include "deploy/episode/episode_summary.hpp"
#include "deploy/episode/html_report.hpp"
#include "deploy/episode/seq_tracker.hpp"
#include "deploy/episode/summary_text.hpp"
#include "policy_gateway/episode.hpp"
#include "services/math/se3.hpp"

namespace ep = egomi::episode;
using egomi::math::EeSample;

namespace {

constexpr int64_t kSecond = 1'000'000'000;

ep::Demonstration synthetic_demo() {
  const auto episode = egomi::gateway::Episode::synthetic();
  ep::Demonstration d;
  d.fps = episode.fps();
  for (std::size_t i = 0; i < episode.size(); ++i) d.frames.push_back(egomi::math::unpack_ee(episode.frame(i), episode.layout()));
  return d;
}

Eigen::Isometry3d shifted(const Eigen::Isometry3d& X, double dx_m) {
  Eigen::Isometry3d Y = X;
  Y.translation().x() += dx_m;
  return Y;
}

// A run in which the robot follows the demonstration from frame `phase_frames` on, placed at
// `T_robot` (the robot's own start pose), targets at 25 Hz; the measured hands are off by
// `offset_m` along x. Health: one IK service with `saturated` of 250 body solves saturated.
ep::RunLog run_following(const ep::Demonstration& demo, std::size_t phase_frames, double offset_m, uint64_t saturated) {
  ep::RunLog log;
  const Eigen::Isometry3d T_robot = Eigen::Translation3d(0.1, -0.2, 0.05) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  const int64_t t0_rt = 1'700'000'000 * kSecond;
  const int64_t t0_mono = 50 * kSecond;
  log.start_mono_ns = t0_mono;
  for (std::size_t k = 0; k < 250; ++k) {  // 10 s
    const EeSample& d = demo.frames[phase_frames + k];
    const EeSample& d0 = demo.frames[phase_frames];
    EeSample target;
    target.X_WL = T_robot * d0.X_WL.inverse() * d.X_WL;
    target.X_WR = T_robot * d0.X_WR.inverse() * d.X_WR;
    target.X_WH = T_robot * d0.X_WH.inverse() * d.X_WH;
    const int64_t t_rt = t0_rt + static_cast<int64_t>(k) * kSecond / 25;
    log.targets.push_back(ep::TargetSample{t0_mono + static_cast<int64_t>(k) * kSecond / 25, t_rt, t0_rt, target});
    EeSample measured = target;
    measured.X_WL = shifted(target.X_WL, offset_m);
    measured.X_WR = shifted(target.X_WR, offset_m);
    log.states.push_back(ep::StateSample{t_rt, measured});
  }
  log.end_mono_ns = t0_mono + 10 * kSecond;
  for (int64_t k = 0; k <= 250; ++k) log.timer_probe_wake_mono_ns.push_back(t0_mono + k * kSecond / 25);
  log.topics["state/ee"] = {250, 0};
  log.topics["target/ee"] = {250, 0};
  for (int i = 0; i <= 11; ++i) {
    ep::HealthReport r;
    r.receive_mono_ns = t0_mono + (i - 1) * kSecond;
    r.pid = 42;
    r.state = "ACTIVE";
    r.loops["body_solver"] = ep::LoopReport{"", 25, 25, 1, 2, 3, static_cast<uint64_t>(i) * 25, 0, 0};
    r.loops["head_solver"] = ep::LoopReport{"", 25, 25, 1, 2, 3, static_cast<uint64_t>(i) * 25, 0, 0};
    r.errors["body_saturated"] = saturated * static_cast<uint64_t>(i) / 10;
    log.health["ik_svc"].push_back(r);
    ep::HealthReport g;
    g.receive_mono_ns = r.receive_mono_ns;
    g.pid = 43;
    g.state = "ACTIVE";
    g.loops["inference"] = ep::LoopReport{"", 20, 0, 40.0 + i, 60.0 + i, 70, static_cast<uint64_t>(i) * 20, 0, 0};
    log.health["policy_gateway"].push_back(g);
  }
  return log;
}

const ep::Check& check(const ep::Summary& s, const std::string& name) {
  for (const auto& c : s.checks) {
    if (c.name == name) return c;
  }
  throw std::runtime_error("no check " + name);
}

}  // namespace

TEST(SeqTracker, CountsGapsButNotRestartsOrDuplicates) {
  ep::SeqTracker t;
  EXPECT_EQ(t.observe(10), 0U);
  EXPECT_EQ(t.observe(11), 0U);
  EXPECT_EQ(t.observe(14), 2U);
  EXPECT_EQ(t.observe(14), 0U);  // duplicate
  EXPECT_EQ(t.observe(0), 0U);   // the publisher restarted
  EXPECT_EQ(t.observe(1), 0U);
  EXPECT_EQ(t.received(), 5U);
  EXPECT_EQ(t.missing(), 2U);
  EXPECT_EQ(t.restarts(), 1U);
}

TEST(Tracking, InterpolatesPositionLinearlyAndRotationBySlerp) {
  ep::Trajectory t;
  EeSample a, b;
  b.X_WR = Eigen::Translation3d(0.2, 0, 0) * Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ());
  t.t_s = {1.0, 2.0};
  t.ee = {a, b};
  const Eigen::Isometry3d X = ep::pose_at(t, ep::Effector::kRight, 1.25);
  EXPECT_NEAR(X.translation().x(), 0.05, 1e-12);
  EXPECT_NEAR(egomi::math::rotation_angle_rad(X.linear()), 0.2, 1e-9);
  EXPECT_NEAR(ep::pose_at(t, ep::Effector::kRight, 5.0).translation().x(), 0.2, 1e-12);  // clamped
}

TEST(Tracking, ErrorsAreDistanceAndAngleOnlyInsideTheReferenceSpan) {
  ep::Trajectory ref, meas;
  for (int i = 0; i < 5; ++i) {
    EeSample s;
    s.X_WH = Eigen::Isometry3d(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitY()));
    ref.t_s.push_back(i);
    ref.ee.push_back(s);
    EeSample m = s;
    m.X_WL = shifted(s.X_WL, 0.01);
    m.X_WH = s.X_WH * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX());
    meas.t_s.push_back(i + 0.5);
    meas.ee.push_back(m);
  }
  const ep::ErrorSeries e = ep::errors_against(ref, meas);
  ASSERT_EQ(e.t_s.size(), 4U);  // 4.5 s is past the reference
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(e.per_effector[0][i].position_m, 0.01, 1e-12);
    EXPECT_NEAR(e.per_effector[1][i].position_m, 0.0, 1e-12);
    // The head's reference at i + 0.5 is half a step further about y; the measurement adds
    // 0.05 rad about x on the sample's own pose.
    EXPECT_GT(e.per_effector[2][i].rotation_rad, 0.05);
    EXPECT_LT(e.per_effector[2][i].rotation_rad, 0.05 + 0.05 + 1e-9);
  }
}

TEST(Tracking, TheLagIsTheShiftThatBestAlignsTheMeasuredWithTheTarget) {
  // The head yaws sinusoidally; the measured head is the same motion 60 ms later, the left
  // hand's 25 ms later, the right hand's on time.
  ep::Trajectory ref, meas;
  const auto sample_at = [](double t_s, double head_delay_s, double left_delay_s) {
    EeSample s;
    s.X_WH.linear() = egomi::math::yaw_rotation(0.8 * std::sin(2.0 * (t_s - head_delay_s)));
    s.X_WL.translation().y() = 0.1 * std::sin(3.0 * (t_s - left_delay_s));
    s.X_WR.translation().y() = 0.1 * std::sin(3.0 * t_s);
    return s;
  };
  for (int i = 0; i <= 250; ++i) {
    ref.t_s.push_back(i * 0.04);
    ref.ee.push_back(sample_at(i * 0.04, 0.0, 0.0));
  }
  for (int i = 0; i <= 500; ++i) {
    meas.t_s.push_back(i * 0.02);
    meas.ee.push_back(sample_at(i * 0.02, 0.06, 0.025));
  }
  EXPECT_NEAR(ep::tracking_lag_s(ref, meas, ep::Effector::kHead), 0.06, 0.0051);
  EXPECT_NEAR(ep::tracking_lag_s(ref, meas, ep::Effector::kLeft), 0.025, 0.0051);
  EXPECT_NEAR(ep::tracking_lag_s(ref, meas, ep::Effector::kRight), 0.0, 0.0051);
  EXPECT_EQ(ep::tracking_lag_s(ep::Trajectory{}, meas, ep::Effector::kHead), 0.0);
}

TEST(EpisodeSummary, PerfectFollowerPassesAndTheDemonstrationPhaseIsFound) {
  const auto demo = synthetic_demo();
  const ep::Summary s = ep::summarize(run_following(demo, 50, 0.0, 5), demo, ep::Thresholds{}, 25.0, 3.0);
  EXPECT_NEAR(s.demo_phase_s, 2.0, 1e-9);
  for (int e = 0; e < ep::kEffectors; ++e) {
    EXPECT_LT(s.tracking[e].position_m.max, 1e-9);
    EXPECT_LT(s.demo[e].position_m.max, 1e-6);
    EXPECT_LT(s.demo[e].rotation_rad.max, 1e-6);
  }
  EXPECT_NEAR(s.ik_body_saturation, 5.0 / 250.0, 1e-12);
  EXPECT_NEAR(s.ik_head_saturation, 0.0, 1e-12);
  EXPECT_NEAR(s.inference_p99_ms, 60 + 11, 1e-9);
  EXPECT_NEAR(s.control_jitter_ms.max, 0.0, 1e-6);
  EXPECT_TRUE(s.faults.empty());
  EXPECT_TRUE(s.passed) << ep::summary_text(s);
}

// Every 10th time `late_ms` late: 1 in 10 intervals long by that, the next short by it.
void delay_every_tenth(std::vector<int64_t>& times_ns, double late_ms) {
  for (std::size_t i = 5; i < times_ns.size(); i += 10) times_ns[i] += static_cast<int64_t>(late_ms * 1e6);
}

double check_value(const ep::Summary& s, const std::string& prefix, bool* passed) {
  for (const auto& c : s.checks) {
    if (c.name.rfind(prefix, 0) == 0) {
      *passed = c.passed;
      return c.value;
    }
  }
  ADD_FAILURE() << "no check named " << prefix;
  return 0.0;
}

TEST(EpisodeSummary, ControlJitterCountsOnlyWhatTheHostsOwnTimerDoesNotShow) {
  const auto demo = synthetic_demo();
  ep::RunLog log = run_following(demo, 50, 0.0, 5);
  for (std::size_t i = 5; i < log.targets.size(); i += 10) log.targets[i].receive_mono_ns += 20'000'000;
  bool passed = true;
  // A quiet host: the 20 ms are the stack's.
  ep::Summary s = ep::summarize(log, demo, ep::Thresholds{}, 25.0, 3.0);
  EXPECT_NEAR(s.control_jitter_ms.p99, 20.0, 1e-6);
  EXPECT_NEAR(s.host_timer_jitter_ms.p99, 0.0, 1e-6);
  EXPECT_NEAR(check_value(s, "control jitter p99", &passed), 20.0, 1e-6);
  EXPECT_FALSE(passed);
  // The host's own timer was as late as often: the machine's, not the stack's.
  delay_every_tenth(log.timer_probe_wake_mono_ns, 18.0);
  s = ep::summarize(log, demo, ep::Thresholds{}, 25.0, 3.0);
  EXPECT_NEAR(s.host_timer_jitter_ms.p99, 18.0, 1e-6);
  EXPECT_NEAR(check_value(s, "control jitter p99", &passed), 2.0, 1e-6);
  EXPECT_TRUE(passed);
  // Without the host's baseline there is nothing to judge against: the check fails.
  log.timer_probe_wake_mono_ns.clear();
  s = ep::summarize(log, demo, ep::Thresholds{}, 25.0, 3.0);
  check_value(s, "control jitter p99", &passed);
  EXPECT_FALSE(passed);
}

TEST(EpisodeSummary, AHandOffByMoreThanTheLimitFailsItsChecks) {
  const auto demo = synthetic_demo();
  ep::Thresholds th;
  th.hand_position_p95_m = 0.02;
  const ep::Summary s = ep::summarize(run_following(demo, 0, 0.03, 0), demo, th, 25.0, 3.0);
  EXPECT_NEAR(s.tracking[0].position_m.p95, 0.03, 1e-9);
  EXPECT_FALSE(check(s, "hand position error p95 (vs target)").passed);
  EXPECT_TRUE(check(s, "head rotation error p95 (vs target)").passed);
  EXPECT_FALSE(s.passed);
}

TEST(EpisodeSummary, HeadSaturationCountsFromTheFirstTargetNotFromWhenTheMonitorArmed) {
  // ik_svc saturated 30 head solves in its first ticks, before the monitor's first report;
  // none after. Its head_solve loop counts every solve since the first target.
  const auto demo = synthetic_demo();
  ep::RunLog log = run_following(demo, 50, 0.0, 0);
  auto& reports = log.health["ik_svc"];
  for (std::size_t i = 0; i < reports.size(); ++i) {
    reports[i].errors["head_saturated"] = 30;
    reports[i].loops["head_solve"] = ep::LoopReport{"", 25, 0, 1, 2, 3, 50 + 25 * static_cast<uint64_t>(i), 0, 0};
  }
  const ep::Summary s = ep::summarize(log, demo, ep::Thresholds{}, 25.0, 3.0);
  EXPECT_NEAR(s.ik_head_saturation, 30.0 / (50.0 + 25.0 * 11.0), 1e-12);
}

TEST(EpisodeSummary, SaturationDropsErrorsAndSilenceAreFaults) {
  const auto demo = synthetic_demo();
  ep::RunLog log = run_following(demo, 0, 0.0, 100);
  log.topics["state/ee"].missing = 10;
  log.health["policy_gateway"][6].state = "ERROR";
  log.health["policy_gateway"][6].message = "server gone";
  log.health["policy_gateway"][7].errors["stale_observation"] = 4;
  log.health["policy_gateway"][11].errors["stale_observation"] = 4;
  // The ik_svc stops reporting after 4 s of the episode.
  log.health["ik_svc"].resize(6);
  const ep::Summary s = ep::summarize(log, demo, ep::Thresholds{}, 25.0, 3.0);
  EXPECT_FALSE(check(s, "IK saturation, body solver").passed);
  EXPECT_NEAR(check(s, "dropped messages").value, 10.0 / 510.0, 1e-12);
  EXPECT_FALSE(check(s, "dropped messages").passed);
  EXPECT_EQ(s.rejected.at("policy_gateway: stale_observation"), 4U);
  ASSERT_EQ(s.faults.size(), 2U);
  EXPECT_NE(s.faults[0].find("ik_svc: no health"), std::string::npos) << s.faults[0];
  EXPECT_NE(s.faults[1].find("policy_gateway: ERROR (server gone)"), std::string::npos) << s.faults[1];
  EXPECT_FALSE(s.passed);
}

TEST(EpisodeSummary, AnEmptyRunFailsEveryMeasurementWithoutCrashing) {
  const ep::Summary s = ep::summarize(ep::RunLog{}, synthetic_demo(), ep::Thresholds{}, 25.0, 3.0);
  EXPECT_FALSE(s.passed);
  EXPECT_FALSE(check(s, "inference latency p99").passed);
  EXPECT_NE(ep::summary_text(s).find("not measured"), std::string::npos);
  const std::string html = ep::html_report(s, ep::Thresholds{}, "empty <run>");
  EXPECT_NE(html.find("no data"), std::string::npos);
  EXPECT_NE(html.find("empty &lt;run&gt;"), std::string::npos);
}

TEST(EpisodeSummary, ReportAndJsonCarryEveryCheck) {
  const auto demo = synthetic_demo();
  const ep::Summary s = ep::summarize(run_following(demo, 10, 0.0, 0), demo, ep::Thresholds{}, 25.0, 3.0);
  const auto j = ep::summary_json(s);
  EXPECT_EQ(j["checks"].size(), s.checks.size());
  EXPECT_TRUE(j["passed"].get<bool>());
  const std::string html = ep::html_report(s, ep::Thresholds{}, "run");
  EXPECT_NE(html.find("PASS"), std::string::npos);
  std::size_t plots = 0;
  for (std::size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1)) ++plots;
  EXPECT_EQ(plots, 9U);
}
