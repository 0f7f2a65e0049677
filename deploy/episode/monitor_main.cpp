// egomi_episode_monitor: watches one episode of the running stack over DDS (the job of
// `./egomi demo`). Waits for the configured services to be ACTIVE and for the first target,
// records targets, measured states, sequence gaps and every service's health for
// `duration_s`, shows a live status line, then prints the summary, writes report.html and
// summary.json and exits 0 only if every threshold was met (3 if not, 1 if the episode never
// started). Keys of the `episode_monitor` section: docs/demo.md.
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>

#include "deploy/episode/episode_summary.hpp"
#include "deploy/episode/html_report.hpp"
#include "deploy/episode/run_log.hpp"
#include "deploy/episode/seq_tracker.hpp"
#include "deploy/episode/summary_text.hpp"
#include "deploy/episode/timer_probe.hpp"
#include "policy_gateway/episode.hpp"
#include "services/core/clock.hpp"
#include "services/dds/lifecycle_name.hpp"
#include "services/dds/service_main.hpp"
#include "services/dds/topics.hpp"

namespace {

using egomi::dds::lifecycle_name;

namespace msg = egomi::msg;
namespace topics = egomi::dds::topics;
namespace ep = egomi::episode;
using egomi::config::Range;
using egomi::dds::QosProfile;

egomi::math::EeSample decode(const std::array<double, 29>& ee, msg::Rot6dLayout layout) {
  egomi::math::EeVector v;
  for (int i = 0; i < egomi::math::kEeDim; ++i) v[i] = ee[static_cast<std::size_t>(i)];
  return egomi::math::unpack_ee(v, layout == msg::ROT6D_ROWS ? egomi::math::Rot6dLayout::kRows
                                                             : egomi::math::Rot6dLayout::kColumns);
}

ep::HealthReport to_report(const msg::Health& h) {
  ep::HealthReport r;
  r.receive_mono_ns = egomi::monotonic_ns();
  r.pid = h.pid();
  r.state = lifecycle_name(h.state());
  for (const auto& l : h.loops()) {
    r.loops[l.name().to_string()] = ep::LoopReport{l.name().to_string(), l.rate_hz(), l.target_rate_hz(), l.latency_p50_ms(),
                                                   l.latency_p99_ms(), l.latency_max_ms(), l.iterations(), l.overruns(), 0};
  }
  for (const auto& e : h.errors()) r.errors[e.reason().to_string()] = e.count();
  r.message = h.message().to_string();
  return r;
}

constexpr std::size_t kMaxSamples = 200'000;  // bounds memory whatever the rates

class EpisodeMonitor final : public egomi::dds::Service {
 public:
  void add_options(CLI::App& app) override {
    app.add_option("--report-dir", report_dir_, "where report.html and summary.json go")->required();
    app.add_option("--duration-s", duration_override_s_, "episode length (default: duration_s of the config)");
  }

  void configure(const egomi::config::Section& s) override {
    duration_s_ = s.get<double>("duration_s", 12.0, Range{1.0, 3600.0});
    if (duration_override_s_ > 0.0) duration_s_ = duration_override_s_;
    start_timeout_s_ = s.get<double>("start_timeout_s", 60.0, Range::positive());
    health_lost_s_ = s.get<double>("health_lost_s", 3.0, Range::positive());
    control_rate_hz_ = s.get<double>("control_rate_hz", 25.0, Range{1.0, 1000.0});
    title_ = s.get<std::string>("title", "EgoMI simulated robot: one episode");
    wait_for_ = s.get<std::vector<std::string>>("wait_for_services", {});
    const std::string demo = s.get<std::string>("demonstration", "synthetic");
    const auto episode = demo == "synthetic" ? egomi::gateway::Episode::synthetic() : egomi::gateway::Episode::load(demo);
    demo_.fps = episode.fps();
    for (std::size_t i = 0; i < episode.size(); ++i) demo_.frames.push_back(egomi::math::unpack_ee(episode.frame(i), episode.layout()));
    const auto t = s.optional_child("thresholds");
    auto& th = thresholds_;
    th.hand_position_p95_m = t.get<double>("hand_position_p95_m", th.hand_position_p95_m, Range::positive());
    th.head_rotation_p95_rad = t.get<double>("head_rotation_p95_rad", th.head_rotation_p95_rad, Range::positive());
    th.head_position_p95_m = t.get<double>("head_position_p95_m", th.head_position_p95_m, Range::positive());
    th.demo_hand_position_p95_m = t.get<double>("demo_hand_position_p95_m", th.demo_hand_position_p95_m, Range::positive());
    th.demo_head_rotation_p95_rad = t.get<double>("demo_head_rotation_p95_rad", th.demo_head_rotation_p95_rad, Range::positive());
    th.ik_body_saturation_max_fraction =
        t.get<double>("ik_body_saturation_max_fraction", th.ik_body_saturation_max_fraction, Range{0.0, 1.0});
    th.ik_head_saturation_max_fraction =
        t.get<double>("ik_head_saturation_max_fraction", th.ik_head_saturation_max_fraction, Range{0.0, 1.0});
    th.inference_latency_p99_max_ms = t.get<double>("inference_latency_p99_max_ms", th.inference_latency_p99_max_ms, Range::positive());
    th.control_jitter_p99_max_ms = t.get<double>("control_jitter_p99_max_ms", th.control_jitter_p99_max_ms, Range::positive());
    th.dropped_max_fraction = t.get<double>("dropped_max_fraction", th.dropped_max_fraction, Range{0.0, 1.0});
    th.target_rate_min_fraction = t.get<double>("target_rate_min_fraction", th.target_rate_min_fraction, Range{0.0, 1.0});
  }

  int run(egomi::dds::Node& node, egomi::ShutdownSignal& shutdown) override {
    subscribe(node);
    const ep::TimerProbe host_timer(1.0 / control_rate_hz_);
    node.ready();
    const int64_t begin_ns = egomi::monotonic_ns();
    tty_ = isatty(STDERR_FILENO) == 1;
    spdlog::info("waiting for {} services and the first target/ee (up to {:.0f} s)",
                 wait_for_.empty() ? std::string("no") : std::to_string(wait_for_.size()), start_timeout_s_);
    while (!shutdown.wait_for(0.05)) {
      const int64_t now_ns = egomi::monotonic_ns();
      bool started = false;
      {
        const std::lock_guard lock(mutex_);
        started = log_.start_mono_ns != 0;
        if (!started && services_ready()) armed_ = true;
        if (started && now_ns >= log_.start_mono_ns + egomi::s_to_ns(duration_s_)) {
          log_.end_mono_ns = now_ns;
          break;
        }
      }
      if (!started && now_ns - begin_ns > egomi::s_to_ns(start_timeout_s_)) {
        readers_.clear();
        status_line_end();
        spdlog::error("the episode did not start within {:.0f} s: {}", start_timeout_s_, waiting_for());
        return 1;
      }
      status_line(now_ns);
    }
    readers_.clear();  // no callback runs past this point
    log_.timer_probe_wake_mono_ns = host_timer.wakes();
    status_line_end();
    if (log_.end_mono_ns == 0) {
      spdlog::warn("stopped before the episode ended");
      return 1;
    }
    const ep::Summary summary = ep::summarize(log_, demo_, thresholds_, control_rate_hz_, health_lost_s_);
    std::fputs(ep::summary_text(summary).c_str(), stdout);
    std::filesystem::create_directories(report_dir_);
    const auto html_path = std::filesystem::path(report_dir_) / "report.html";
    std::ofstream(html_path) << ep::html_report(summary, thresholds_, title_);
    std::ofstream(std::filesystem::path(report_dir_) / "summary.json") << ep::summary_json(summary).dump(2) << "\n";
    std::printf("report: %s\n", html_path.c_str());
    std::fflush(stdout);
    return summary.passed ? 0 : 3;
  }

 private:
  bool services_ready() const {
    return std::all_of(wait_for_.begin(), wait_for_.end(), [&](const std::string& s) {
      const auto it = log_.health.find(s);
      return it != log_.health.end() && !it->second.empty() && it->second.back().state == "ACTIVE";
    });
  }

  std::string waiting_for() {
    const std::lock_guard lock(mutex_);
    std::string missing;
    for (const auto& s : wait_for_) {
      const auto it = log_.health.find(s);
      if (it == log_.health.end() || it->second.empty()) missing += " " + s + " (no health)";
      else if (it->second.back().state != "ACTIVE") missing += " " + s + " (" + it->second.back().state + ")";
    }
    return missing.empty() ? "no target/ee arrived" : "services not ACTIVE:" + missing;
  }

  template <class T, class F>
  void add(egomi::dds::Node& node, const std::string& topic, QosProfile qos, F on_sample) {
    readers_.push_back(node.reader<T>(topic, qos, [this, topic, on_sample](const T& m, const egomi::dds::SampleMeta&) {
      const std::lock_guard lock(mutex_);
      if (log_.start_mono_ns != 0 && log_.end_mono_ns == 0) {
        auto& tracker = seq_[topic];
        tracker.observe(m.seq());
        log_.topics[topic] = ep::RunLog::TopicCount{tracker.received(), tracker.missing()};
      }
      on_sample(m);
    }));
  }

  void subscribe(egomi::dds::Node& node) {
    add<msg::EeTarget>(node, std::string(topics::kTargetEe), QosProfile::kCommand, [this](const msg::EeTarget& m) {
      const int64_t now_ns = egomi::monotonic_ns();
      if (log_.start_mono_ns == 0) {
        if (!armed_) return;
        log_.start_mono_ns = now_ns;
        seq_[std::string(topics::kTargetEe)].observe(m.seq());
        log_.topics[std::string(topics::kTargetEe)] = ep::RunLog::TopicCount{1, 0};
      }
      if (log_.end_mono_ns != 0 || log_.targets.size() >= kMaxSamples) return;
      log_.targets.push_back(ep::TargetSample{now_ns, m.stamp_ns(), m.observation_stamp_ns(), decode(m.ee(), m.layout())});
    });
    add<msg::EeState>(node, std::string(topics::kStateEe), QosProfile::kSensor, [this](const msg::EeState& m) {
      if (log_.end_mono_ns != 0 || log_.states.size() >= kMaxSamples) return;
      log_.states.push_back(ep::StateSample{m.stamp_ns(), decode(m.ee(), m.layout())});
    });
    for (const auto group : topics::kJointGroups) {
      add<msg::JointState>(node, topics::joint_state(group), QosProfile::kSensor, [](const msg::JointState&) {});
    }
    for (const auto side : topics::kSides) {
      add<msg::GripperState>(node, topics::gripper_state(side), QosProfile::kSensor, [](const msg::GripperState&) {});
    }
    readers_.push_back(node.reader<msg::Health>(std::string(topics::kHealth), QosProfile::kSensor,
                                                [this](const msg::Health& h, const egomi::dds::SampleMeta&) {
                                                  const std::lock_guard lock(mutex_);
                                                  auto& reports = log_.health[h.service().to_string()];
                                                  if (reports.size() < kMaxSamples) reports.push_back(to_report(h));
                                                }));
  }

  // Once per 0.5 s: rewritten in place on a terminal, every 2 s as a plain line otherwise.
  void status_line(int64_t now_ns) {
    if (now_ns - last_status_ns_ < egomi::s_to_ns(tty_ ? 0.5 : 2.0)) return;
    last_status_ns_ = now_ns;
    std::string line;
    {
      const std::lock_guard lock(mutex_);
      std::size_t active = 0, errors = 0;
      double infer_ms = 0.0;
      uint64_t faults = 0;
      for (const auto& [service, reports] : log_.health) {
        if (reports.empty()) continue;
        const auto& r = reports.back();
        const bool fresh = now_ns - r.receive_mono_ns < egomi::s_to_ns(health_lost_s_);
        active += fresh && r.state == "ACTIVE" ? 1 : 0;
        errors += r.state == "ERROR" || !fresh ? 1 : 0;
        for (const auto& [reason, n] : r.errors) faults += n;
        if (const auto it = r.loops.find("inference"); it != r.loops.end()) infer_ms = it->second.latency_p50_ms;
      }
      uint64_t missing = 0;
      for (const auto& [topic, t] : seq_) missing += t.missing();
      const double t_s = log_.start_mono_ns == 0 ? 0.0 : egomi::ns_to_s(now_ns - log_.start_mono_ns);
      line = fmt::format("{} {:5.1f}/{:.0f} s | services {} ACTIVE{} | targets {} | states {} | inference p50 {:.0f} ms | "
                         "dropped {} | error counts {}",
                         log_.start_mono_ns == 0 ? "waiting" : "episode", t_s, duration_s_, active,
                         errors > 0 ? fmt::format(", {} ERROR/LOST", errors) : "", log_.targets.size(),
                         log_.states.size(), infer_ms, missing, faults);
    }
    if (tty_) {
      std::fprintf(stderr, "\r\033[K%s", line.c_str());
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  }

  void status_line_end() const {
    if (tty_) std::fputs("\n", stderr);
  }

  std::string report_dir_;
  double duration_override_s_ = 0.0;
  double duration_s_ = 12.0;
  double start_timeout_s_ = 60.0;
  double health_lost_s_ = 3.0;
  double control_rate_hz_ = 25.0;
  std::string title_;
  std::vector<std::string> wait_for_;
  ep::Demonstration demo_;
  ep::Thresholds thresholds_;
  bool tty_ = false;
  int64_t last_status_ns_ = 0;

  std::mutex mutex_;
  bool armed_ = false;
  ep::RunLog log_;
  std::map<std::string, ep::SeqTracker> seq_;
  std::vector<std::shared_ptr<void>> readers_;
};

}  // namespace

int main(int argc, char** argv) {
  EpisodeMonitor monitor;
  return egomi::dds::service_main(argc, argv, "episode_monitor",
                                  "EgoMI episode monitor: tracking, IK saturation, latency, jitter and drops of one run",
                                  monitor);
}
