// Conversion report, JSON and HTML (conversion_report.hpp).
#include "capture_svc/convert/conversion_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "capture_svc/convert/file_util.hpp"
#include "services/core/xml_escape.hpp"

namespace egomi::convert {
using nlohmann::json;

namespace {

const char* kind_name(OutcomeKind k) {
  switch (k) {
    case OutcomeKind::kConverted: return "converted";
    case OutcomeKind::kRejected: return "rejected";
    case OutcomeKind::kResumed: return "resumed";
    case OutcomeKind::kResumedRejected: return "resumed_rejected";
    case OutcomeKind::kFailed: return "failed";
  }
  return "failed";
}

std::string num(double v, int precision = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(precision);
  s << v;
  return s.str();
}

// A number with 4 significant digits (integers as they are), empty for null.
std::string short_number(const json& v) {
  if (v.is_null()) return "";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  std::ostringstream s;
  s.precision(4);
  s << v.get<double>();
  return s.str();
}

// One SVG plot of several series (x, y) with axes ticks at the data's bounds.
struct Series {
  std::string name, colour;
  std::vector<std::pair<double, double>> xy;
};

std::string svg_plot(const std::string& title, const std::string& x_label, const std::string& y_label,
                     const std::vector<Series>& series, bool equal_axes) {
  constexpr double W = 360, H = 260, L = 48, R = 10, T = 22, B = 36;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const Series& s : series) {
    for (auto [x, y] : s.xy) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-6) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-6) y0 -= 0.5, y1 += 0.5;
  double sx = (W - L - R) / (x1 - x0), sy = (H - T - B) / (y1 - y0);
  if (equal_axes) sx = sy = std::min(sx, sy);
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' class='plot'>";
  o << "<text x='" << L << "' y='14' class='title'>" << xml_escape(title) << "</text>";
  o << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B
    << "' fill='none' stroke='#999'/>";
  o << "<text x='" << L << "' y='" << H - 20 << "'>" << num(x0, 2) << "</text>";
  o << "<text x='" << W - R - 30 << "' y='" << H - 20 << "'>" << num(x0 + (W - L - R) / sx, 2) << "</text>";
  o << "<text x='" << (W + L) / 2 - 20 << "' y='" << H - 6 << "'>" << xml_escape(x_label) << "</text>";
  o << "<text x='2' y='" << H - B << "'>" << num(y0, 2) << "</text>";
  o << "<text x='2' y='" << T + 10 << "'>" << num(y0 + (H - T - B) / sy, 2) << "</text>";
  o << "<text x='2' y='" << (H - B + T) / 2 << "'>" << xml_escape(y_label) << "</text>";
  int legend = 0;
  for (const Series& s : series) {
    o << "<polyline fill='none' stroke='" << s.colour << "' stroke-width='1.5' points='";
    for (auto [x, y] : s.xy) o << num(L + (x - x0) * sx, 1) << "," << num(H - B - (y - y0) * sy, 1) << " ";
    o << "'/>";
    if (!s.xy.empty()) {  // the start, visible even when a body did not move
      o << "<circle cx='" << num(L + (s.xy[0].first - x0) * sx, 1) << "' cy='" << num(H - B - (s.xy[0].second - y0) * sy, 1)
        << "' r='3' fill='" << s.colour << "'/>";
    }
    o << "<text x='" << W - R - 80 << "' y='" << T + 14 + 12 * legend++ << "' fill='" << s.colour << "'>"
      << xml_escape(s.name) << "</text>";
  }
  o << "</svg>";
  return o.str();
}

std::string episode_plots(const json& episode) {
  const json& tr = episode["trajectory"];
  const std::pair<const char*, const char*> bodies[] = {{"left", "#1f77b4"}, {"right", "#d62728"}, {"head", "#2ca02c"}};
  std::vector<Series> top, height;
  for (const auto& [body, colour] : bodies) {
    Series a{body, colour, {}}, b{body, colour, {}};
    const json& p = tr[body];
    for (std::size_t i = 0; i < p.size(); ++i) {
      a.xy.emplace_back(p[i][0].get<double>(), p[i][1].get<double>());
      b.xy.emplace_back(tr["t_s"][i].get<double>(), p[i][2].get<double>());
    }
    top.push_back(std::move(a));
    height.push_back(std::move(b));
  }
  return svg_plot("top view (base frame)", "x [m]", "y [m]", top, true) +
         svg_plot("height", "t [s]", "z [m]", height, false);
}

}  // namespace

json build_report(const ReportInput& in, const std::vector<EpisodeOutcome>& outcomes, const PublishResult& published) {
  json episodes = json::array(), rejected = json::array(), failed = json::array();
  std::map<std::string, int> by_code;
  int64_t converted = 0, resumed = 0, n_rejected = 0, frames_run = 0;
  double seconds_run = 0.0;
  for (const EpisodeOutcome& o : outcomes) {
    json e = {{"raw_episode", o.raw_name}, {"raw_path", o.raw_path}, {"status", kind_name(o.kind)}};
    if (o.kind == OutcomeKind::kConverted || o.kind == OutcomeKind::kResumed) {
      e["frames"] = o.frames;
      e["duration_s"] = o.duration_s;
      (o.kind == OutcomeKind::kConverted ? converted : resumed)++;
      if (o.kind == OutcomeKind::kConverted) frames_run += o.frames, seconds_run += o.duration_s;
      episodes.push_back(e);
    } else if (o.kind == OutcomeKind::kFailed) {
      e["error"] = o.error;
      failed.push_back(e);
    } else {
      ++n_rejected;
      json reasons = json::array();
      for (const Reason& r : o.reasons) {
        reasons.push_back(to_json(r));
        ++by_code[r.code];
      }
      e["reasons"] = reasons;
      rejected.push_back(e);
    }
  }
  return {{"dataset", in.dataset},
          {"raw_dir", in.raw_dir},
          {"shard", std::to_string(in.shard_index) + "/" + std::to_string(in.shard_count)},
          {"settings", json::parse(in.settings_fingerprint)},
          {"wall_s", in.wall_s},
          {"totals",
           {{"discovered", in.discovered},
            {"in_shard", outcomes.size()},
            {"converted", converted},
            {"resumed", resumed},
            {"rejected", n_rejected},
            {"failed", failed.size()},
            {"dataset_episodes", published.episodes},
            {"dataset_frames", published.frames},
            {"frames_converted_this_run", frames_run},
            {"recorded_s_converted_this_run", seconds_run},
            {"x_real_time", in.wall_s > 0 ? seconds_run / in.wall_s : 0.0}}},
          {"published", published.ok},
          {"publish_error", published.error},
          {"rejected_by_code", by_code},
          {"episodes", episodes},
          {"rejected", rejected},
          {"failed", failed}};
}

json merge_reports(const std::vector<json>& shard_reports, const std::string& dataset, const PublishResult& published) {
  json merged = {{"dataset", dataset},
                 {"raw_dir", ""},
                 {"shard", "merged " + std::to_string(shard_reports.size()) + " shards"},
                 {"settings", shard_reports.empty() ? json::object() : shard_reports[0]["settings"]},
                 {"wall_s", 0.0},
                 {"episodes", json::array()},
                 {"rejected", json::array()},
                 {"failed", json::array()},
                 {"rejected_by_code", json::object()},
                 {"published", published.ok},
                 {"publish_error", published.error}};
  json totals = {{"discovered", 0}, {"in_shard", 0}, {"converted", 0}, {"resumed", 0}, {"rejected", 0}, {"failed", 0},
                 {"frames_converted_this_run", 0}, {"recorded_s_converted_this_run", 0.0}};
  for (const json& r : shard_reports) {
    merged["raw_dir"] = r.value("raw_dir", std::string());
    merged["wall_s"] = std::max(merged["wall_s"].get<double>(), r.value("wall_s", 0.0));
    for (const char* list : {"episodes", "rejected", "failed"}) {
      for (const json& e : r[list]) merged[list].push_back(e);
    }
    for (const auto& [code, n] : r["rejected_by_code"].items()) {
      merged["rejected_by_code"][code] = merged["rejected_by_code"].value(code, 0) + n.get<int>();
    }
    for (auto& [k, v] : totals.items()) {
      if (k != "discovered") v = v.is_number_integer() ? json(v.get<int64_t>() + r["totals"].value(k, int64_t{0}))
                                                          : json(v.get<double>() + r["totals"].value(k, 0.0));
    }
    totals["discovered"] = r["totals"].value("discovered", 0);  // every shard saw the same raw folder
  }
  totals["dataset_episodes"] = published.episodes;
  totals["dataset_frames"] = published.frames;
  const double wall = merged["wall_s"].get<double>();
  totals["x_real_time"] = wall > 0 ? totals["recorded_s_converted_this_run"].get<double>() / wall : 0.0;
  merged["totals"] = totals;
  return merged;
}

std::string report_html(const json& report, const std::string& dataset) {
  std::ostringstream o;
  const json& t = report["totals"];
  o << "<!doctype html><html><head><meta charset='utf-8'><title>EgoMI conversion report</title><style>"
       "body{font-family:sans-serif;margin:1.5em;color:#222}table{border-collapse:collapse;margin:0.5em 0}"
       "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;font-size:13px}"
       ".plot text{font-size:11px;font-family:sans-serif}.plot .title{font-weight:bold}"
       ".ep{margin:1em 0;padding-top:0.5em;border-top:1px solid #ddd}.bad{color:#b00}</style></head><body>";
  o << "<h1>Conversion report</h1><p>" << xml_escape(report["raw_dir"].get<std::string>()) << " &rarr; "
    << xml_escape(report["dataset"].get<std::string>()) << " (shard " << xml_escape(report["shard"].get<std::string>())
    << ")</p><table>";
  for (const char* k : {"discovered", "in_shard", "converted", "resumed", "rejected", "failed", "dataset_episodes",
                        "dataset_frames", "x_real_time"}) {
    o << "<tr><th>" << k << "</th><td>" << short_number(t[k]) << "</td></tr>";
  }
  o << "<tr><th>wall time</th><td>" << num(report["wall_s"].get<double>(), 1) << " s</td></tr></table>";
  o << "<h2>Rejected episodes</h2>";
  if (report["rejected"].empty()) o << "<p>None.</p>";
  else {
    o << "<table><tr><th>episode</th><th>code</th><th>where</th><th>value</th><th>limit</th><th>message</th></tr>";
    for (const json& e : report["rejected"]) {
      for (const json& r : e["reasons"]) {
        o << "<tr><td>" << xml_escape(e["raw_episode"].get<std::string>()) << "</td><td class='bad'>"
          << xml_escape(r["code"].get<std::string>()) << "</td><td>" << xml_escape(r["where"].get<std::string>()) << "</td><td>"
          << short_number(r["value"]) << " " << xml_escape(r["unit"].get<std::string>()) << "</td><td>"
          << short_number(r["limit"]) << "</td><td>" << xml_escape(r["message"].get<std::string>())
          << "</td></tr>";
      }
    }
    o << "</table>";
  }
  if (!report["failed"].empty()) {
    o << "<h2>Failed (could not be written)</h2><ul>";
    for (const json& e : report["failed"]) {
      o << "<li>" << xml_escape(e["raw_episode"].get<std::string>()) << ": " << xml_escape(e["error"].get<std::string>()) << "</li>";
    }
    o << "</ul>";
  }
  o << "<h2>Converted episodes</h2>";
  for (const json& e : report["episodes"]) {
    const std::string name = e["raw_episode"];
    o << "<div class='ep'><h3>" << xml_escape(name) << "</h3><p>" << e["frames"].dump() << " frames, "
      << num(e["duration_s"].get<double>(), 2) << " s";
    if (auto staged = read_json_file(staged_episode_dir(dataset, name) + "/episode.json")) {
      o << ", task &ldquo;" << xml_escape(staged->value("task", std::string())) << "&rdquo;, alignment yaw "
        << num((*staged)["alignment"]["yaw_rad"].get<double>(), 3) << " rad; cameras:";
      for (const json& c : (*staged)["cameras"]) {
        o << " " << xml_escape(c["name"].get<std::string>()) << " (" << (c["remuxed"].get<bool>() ? "remuxed" : "encoded")
          << ", max offset " << num(c["max_offset_s"].get<double>() * 1000.0, 1) << " ms)";
      }
      o << "</p>" << episode_plots(*staged);
    } else {
      o << "</p>";
    }
    o << "</div>";
  }
  o << "</body></html>\n";
  return o.str();
}

std::string write_report(const std::string& dataset, const json& report) {
  if (std::string e = write_file_atomic(dataset + "/conversion_report.json", report.dump(2) + "\n"); !e.empty()) return e;
  return write_file_atomic(dataset + "/conversion_report.html", report_html(report, dataset));
}

}  // namespace egomi::convert
