// Table, JSON and SVG of the memory-task evaluation (eval_report.hpp).
#include "sparks_svc/eval_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "sparks_svc/index_episode.hpp"

namespace egomi::sparks {
using nlohmann::json;

namespace {

double stdev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size()));
}

const char* colour(const std::string& method) {
  if (method == "sparks") return "#d62728";
  if (method == "uniform_stride") return "#1f77b4";
  return "#7f7f7f";
}


}  // namespace

std::string eval_table(const EvalResult& r) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-28s %6s %3s %14s %10s %8s %8s\n", "method", "L", "K", "decision_steps",
                "hits", "recall", "std_ep");
  out << line;
  for (const MethodResult& m : r.methods) {
    std::snprintf(line, sizeof line, "%-28s %6d %3d %14lld %10lld %8.3f %8.3f\n", m.method.c_str(), m.lookback_L,
                  m.keyframes_K, static_cast<long long>(m.decision_steps), static_cast<long long>(m.hits), m.recall,
                  stdev(m.per_episode_recall));
    out << line;
  }
  int with = 0;
  for (const MemoryEpisode& e : r.episodes) with += e.decision_steps.empty() ? 0 : 1;
  std::snprintf(line, sizeof line, "%d episodes (%d with decision steps) at %.0f fps in %.2f s\n",
                static_cast<int>(r.episodes.size()), with, r.options.fps, r.seconds);
  out << line;
  return out.str();
}

json eval_json(const EvalResult& r) {
  const EvalOptions& o = r.options;
  json methods = json::array();
  for (const MethodResult& m : r.methods) {
    methods.push_back({{"method", m.method}, {"lookback_L", m.lookback_L}, {"keyframes_K", m.keyframes_K},
                       {"decision_steps", m.decision_steps}, {"hits", m.hits}, {"recall", m.recall},
                       {"per_episode_recall", m.per_episode_recall}});
  }
  json episodes = json::array();
  for (const MemoryEpisode& e : r.episodes) {
    episodes.push_back({{"seed", e.seed}, {"frames", e.views.size()}, {"first_decision", e.first_decision},
                        {"pick", e.pick}, {"decision_steps", e.decision_steps.size()}});
  }
  const SparksParams& p = o.params;
  return {{"task", "memory"},
          {"episodes", o.episodes},
          {"first_seed", o.first_seed},
          {"fps", o.fps},
          {"camera", {{"hfov_deg", o.hfov_rad * 180.0 / M_PI}, {"width_px", o.width_px}, {"height_px", o.height_px}}},
          {"visibility", {{"grid", o.grid}, {"min_visible_fraction", o.min_visible_fraction}}},
          {"params", {{"keyframes_K", p.keyframes_K}, {"fov_deg", p.fov_rad * 180.0 / M_PI}, {"alpha", p.alpha},
                      {"delta_m", p.delta_m}, {"w_novelty", p.w_novelty}, {"w_recency", p.w_recency},
                      {"w_smoothness", p.w_smoothness}, {"smoothness_scale_rad", p.smoothness_scale_rad}}},
          {"methods", methods},
          {"per_episode", episodes},
          {"seconds", r.seconds}};
}

std::string eval_svg(const EvalResult& r) {
  std::ostringstream s;
  const int W = 820, H = 560;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"20\" y=\"24\" font-size=\"15\">SPARKS keyframe recall on the memory task ("
    << r.episodes.size() << " episodes, K=" << r.options.params.keyframes_K
    << ")</text>\n<text x=\"20\" y=\"40\" font-size=\"12\">recall: the fraction of decision steps with a side-table frame in memory</text>\n";
  // Bars.
  const int x0 = 60, y0 = 60, bh = 210, bw = 700;
  s << "<line x1=\"" << x0 << "\" y1=\"" << y0 + bh << "\" x2=\"" << x0 + bw << "\" y2=\"" << y0 + bh
    << "\" stroke=\"black\"/>\n";
  for (int i = 0; i <= 4; ++i) {
    const double y = y0 + bh - bh * i / 4.0;
    s << "<line x1=\"" << x0 << "\" y1=\"" << y << "\" x2=\"" << x0 + bw << "\" y2=\"" << y
      << "\" stroke=\"#ddd\"/><text x=\"" << x0 - 8 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">"
      << i * 25 << "%</text>\n";
  }
  const double slot = static_cast<double>(bw) / static_cast<double>(std::max<std::size_t>(r.methods.size(), 1));
  for (std::size_t i = 0; i < r.methods.size(); ++i) {
    const MethodResult& m = r.methods[i];
    const double h = bh * m.recall;
    const double x = x0 + slot * static_cast<double>(i) + slot * 0.15;
    s << "<rect x=\"" << x << "\" y=\"" << y0 + bh - h << "\" width=\"" << slot * 0.7 << "\" height=\"" << h
      << "\" fill=\"" << colour(m.method) << "\"/>\n";
    s << "<text x=\"" << x + slot * 0.35 << "\" y=\"" << y0 + bh - h - 4 << "\" text-anchor=\"middle\">"
      << std::lround(100.0 * m.recall) << "%</text>\n";
    const std::string name = m.method == "sparks" ? "SPARKS" : (m.method == "uniform_stride" ? "uniform stride" : "fixed window");
    const std::string window = m.method == "fixed_window" ? "last " + std::to_string(m.keyframes_K) : "L=" + std::to_string(m.lookback_L);
    s << "<text x=\"" << x + slot * 0.35 << "\" y=\"" << y0 + bh + 16 << "\" text-anchor=\"middle\" font-size=\"10\">"
      << name << "</text>\n<text x=\"" << x + slot * 0.35 << "\" y=\"" << y0 + bh + 29
      << "\" text-anchor=\"middle\" font-size=\"10\">" << window << "</text>\n";
  }
  // Timeline of the first episode.
  if (!r.episodes.empty()) {
    const MemoryEpisode& e = r.episodes.front();
    const auto n = static_cast<double>(e.views.size());
    const int tx = 160, ty = 330, tw = 620, row = 26;
    s << "<text x=\"20\" y=\"" << ty - 12 << "\" font-size=\"13\">Episode seed " << e.seed
      << ": frames (" << r.options.fps << " fps); shaded: decision steps</text>\n";
    for (const int64_t t : e.decision_steps) {
      s << "<rect x=\"" << tx + tw * static_cast<double>(t) / n << "\" y=\"" << ty << "\" width=\""
        << tw / n + 0.05 << "\" height=\"" << row * 4 + 8 << "\" fill=\"#fff3c4\"/>\n";
    }
    std::vector<std::pair<std::string, std::vector<bool>>> rows;
    rows.emplace_back("table in view", std::vector<bool>(e.shows_table.begin(), e.shows_table.end()));
    const int K = r.options.params.keyframes_K;
    const auto in_memory = [&](const std::vector<int64_t>& idx) {
      std::vector<bool> v(e.views.size(), false);
      for (std::size_t t = 0; t < e.views.size(); ++t) {
        for (int k = 0; k < K; ++k) {
          const int64_t tau = idx[t * static_cast<std::size_t>(K) + static_cast<std::size_t>(k)];
          if (tau >= 0 && e.shows_table[static_cast<std::size_t>(tau)]) v[t] = true;
        }
      }
      return v;
    };
    const int L = r.options.lookbacks_L.empty() ? r.options.params.lookback_L : r.options.lookbacks_L[r.options.lookbacks_L.size() / 2];
    SparksParams p = r.options.params;
    p.lookback_L = L;
    rows.emplace_back("SPARKS L=" + std::to_string(L), in_memory(index_episode(e.views, p)));
    rows.emplace_back("uniform stride L=" + std::to_string(L),
                      in_memory(index_uniform_stride(static_cast<int64_t>(e.views.size()), K, L)));
    rows.emplace_back("fixed window", in_memory(index_fixed_window(static_cast<int64_t>(e.views.size()), K)));
    const char* colours[] = {"#9467bd", "#d62728", "#1f77b4", "#7f7f7f"};
    for (std::size_t j = 0; j < rows.size(); ++j) {
      const double y = ty + row * static_cast<double>(j) + 4;
      s << "<text x=\"" << tx - 8 << "\" y=\"" << y + 13 << "\" text-anchor=\"end\">" << rows[j].first << "</text>\n";
      const std::vector<bool>& v = rows[j].second;
      for (std::size_t t = 0; t < v.size();) {
        if (!v[t]) {
          ++t;
          continue;
        }
        std::size_t u = t;
        while (u < v.size() && v[u]) ++u;
        s << "<rect x=\"" << tx + tw * static_cast<double>(t) / n << "\" y=\"" << y << "\" width=\""
          << tw * static_cast<double>(u - t) / n << "\" height=\"" << row - 8 << "\" fill=\"" << colours[j] << "\"/>\n";
        t = u;
      }
    }
    const double axis_y = ty + row * static_cast<double>(rows.size()) + 8;
    s << "<line x1=\"" << tx << "\" y1=\"" << axis_y << "\" x2=\"" << tx + tw << "\" y2=\"" << axis_y
      << "\" stroke=\"black\"/>\n";
    for (int sec = 0; sec <= static_cast<int>(n / r.options.fps); ++sec) {
      const double x = tx + tw * sec * r.options.fps / n;
      s << "<text x=\"" << x << "\" y=\"" << axis_y + 14 << "\" text-anchor=\"middle\" font-size=\"10\">" << sec
        << " s</text>\n";
    }
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace egomi::sparks
