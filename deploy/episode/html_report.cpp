// The HTML report: see html_report.hpp.
#include "deploy/episode/html_report.hpp"

#include <cmath>

#include <fmt/format.h>

#include "deploy/episode/summary_text.hpp"
#include "deploy/episode/svg_plot.hpp"
#include "services/core/xml_escape.hpp"
#include "services/math/se3.hpp"

namespace egomi::episode {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c"};

std::string error_plot(const ErrorSeries& series, bool rotation, const std::string& title, double limit) {
  std::vector<PlotSeries> lines;
  for (int e = 0; e < kEffectors; ++e) {
    PlotSeries p{effector_name(static_cast<Effector>(e)), series.t_s, {}, kColours[e]};
    for (const auto& err : series.per_effector[e]) {
      p.y.push_back(rotation ? err.rotation_rad * kRadToDeg : err.position_m * 1e3);
    }
    lines.push_back(std::move(p));
  }
  PlotOptions o{title, "episode time (s)", rotation ? "error (deg)" : "error (mm)"};
  o.limit_y = rotation ? limit * kRadToDeg : limit * 1e3;
  o.show_limit = true;
  return svg_line_plot(lines, o);
}

// One coordinate of an effector over time: demonstration, commanded, measured.
std::string coordinate_plot(const Summary& s, Effector e, int axis, const std::string& title) {
  auto series = [&](const Trajectory& t, const std::string& name, const char* colour, bool dashed) {
    PlotSeries p{name, t.t_s, {}, colour, dashed};
    for (const auto& ee : t.ee) p.y.push_back(pose_of(ee, e).translation()[axis]);
    return p;
  };
  return svg_line_plot({series(s.demonstration, "demonstration", "#7f7f7f", true),
                        series(s.commanded, "target", "#ff7f0e", false),
                        series(s.measured, "measured", "#1f77b4", false)},
                       PlotOptions{title, "episode time (s)", "m"});
}

// The head's rotation away from its pose at episode time 0 (angle of R(0)^T R(t)): well
// defined whichever camera axis points forward.
std::string head_rotation_plot(const Summary& s) {
  auto series = [&](const Trajectory& t, const std::string& name, const char* colour, bool dashed) {
    PlotSeries p{name, t.t_s, {}, colour, dashed};
    if (t.empty()) return p;
    const Eigen::Matrix3d R0 = pose_at(t, Effector::kHead, 0.0).linear();
    for (const auto& ee : t.ee) p.y.push_back(math::rotation_angle_rad(R0.transpose() * ee.X_WH.linear()) * kRadToDeg);
    return p;
  };
  return svg_line_plot({series(s.demonstration, "demonstration", "#7f7f7f", true),
                        series(s.commanded, "target", "#ff7f0e", false),
                        series(s.measured, "measured", "#1f77b4", false)},
                       PlotOptions{"head rotation from its pose at t = 0", "episode time (s)", "deg"});
}

}  // namespace

std::string html_report(const Summary& s, const Thresholds& th, const std::string& title) {
  std::string html = fmt::format(
      "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>{0}</title><style>"
      "body{{font-family:sans-serif;margin:24px;max-width:1000px}}"
      "table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:3px 8px;text-align:left}}"
      ".ok{{color:#2ca02c;font-weight:bold}}.fail{{color:#d62728;font-weight:bold}}"
      "pre{{background:#f6f6f6;padding:10px;overflow-x:auto}}</style></head><body><h1>{0}</h1>",
      xml_escape(title));
  html += fmt::format("<p class=\"{}\">{}</p>", s.passed ? "ok" : "fail",
                      s.passed ? "PASS: every threshold met" : "FAIL: some thresholds not met");
  html += "<h2>Checks</h2><table><tr><th></th><th>check</th><th>value</th><th>limit</th></tr>";
  for (const auto& c : s.checks) {
    const bool angle = c.unit == "rad", length = c.unit == "m";
    const double scale = angle ? kRadToDeg : (length ? 1e3 : 1.0);
    const char* unit = angle ? " deg" : (length ? " mm" : (c.unit == "ms" ? " ms" : ""));
    html += fmt::format("<tr><td class=\"{}\">{}</td><td>{}</td><td>{}</td><td>{} {:.4g}{}</td></tr>",
                        c.passed ? "ok" : "fail", c.passed ? "ok" : "FAIL", xml_escape(c.name),
                        std::isfinite(c.value) ? fmt::format("{:.4g}{}", c.value * scale, unit) : "not measured",
                        c.at_most ? "&le;" : "&ge;", c.limit * scale, unit);
  }
  html += "</table>";
  html += "<h2>Tracking: measured against the commanded target</h2>";
  html += error_plot(s.tracking_series, false, "position error vs target/ee", th.hand_position_p95_m);
  html += error_plot(s.tracking_series, true, "rotation error vs target/ee", th.head_rotation_p95_rad);
  html += "<h2>Against the demonstration</h2><p>The replay server's demonstration, each effector's motion applied "
          "from its measured pose at the first observation (docs/demo.md).</p>";
  html += error_plot(s.demo_series, false, "position error vs demonstration", th.demo_hand_position_p95_m);
  html += coordinate_plot(s, Effector::kRight, 0, "right hand x");
  html += coordinate_plot(s, Effector::kRight, 1, "right hand y");
  html += coordinate_plot(s, Effector::kLeft, 2, "left hand z");
  html += head_rotation_plot(s);
  html += "<h2>Timing</h2>";
  {
    PlotOptions o{"inference latency per 1 s health window", "episode time (s)", "ms"};
    o.limit_y = th.inference_latency_p99_max_ms;
    o.show_limit = true;
    html += svg_line_plot({{"p50", s.inference_window_t_s, s.inference_window_p50_ms, "#1f77b4"},
                           {"p99", s.inference_window_t_s, s.inference_window_p99_ms, "#d62728"}},
                          o);
  }
  html += svg_line_plot({{"target/ee interval at the IK", s.control_interval_t_s, s.control_interval_series_ms, "#1f77b4"}},
                        PlotOptions{"control interval", "episode time (s)", "ms"});
  html += "<h2>Summary</h2><pre>" + xml_escape(summary_text(s)) + "</pre></body></html>\n";
  return html;
}

}  // namespace egomi::episode
