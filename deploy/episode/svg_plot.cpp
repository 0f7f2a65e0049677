// SVG line plots: see svg_plot.hpp.
#include "deploy/episode/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "services/core/xml_escape.hpp"

namespace egomi::episode {

namespace {

// A "nice" tick step covering span in about `count` steps.
double tick_step(double span, int count) {
  const double raw = span / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * magnitude >= raw) return m * magnitude;
  }
  return 10.0 * magnitude;
}

// A tick's label value: rounding residue near zero printed as 0, not -0 or 1e-17.
double tick_value(double v, double step) { return std::abs(v) < 1e-6 * step ? 0.0 : v; }

}  // namespace

std::string svg_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  if (o.show_limit && std::isfinite(o.limit_y)) {
    y0 = std::min(y0, o.limit_y);
    y1 = std::max(y1, o.limit_y);
  }
  const int left = 64, right = 16, top = 28, bottom = 40;
  const int w = o.width_px - left - right, h = o.height_px - top - bottom;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
      "font-size=\"11\"><rect width=\"100%\" height=\"100%\" fill=\"white\"/>"
      "<text x=\"{}\" y=\"16\" font-size=\"13\" font-weight=\"bold\">{}</text>",
      o.width_px, o.height_px, left, xml_escape(o.title));
  if (!std::isfinite(x0)) {
    return svg + fmt::format("<text x=\"{}\" y=\"{}\">no data</text></svg>", left + w / 2 - 20, top + h / 2);
  }
  if (y1 - y0 < 1e-12) {
    y0 -= 0.5;
    y1 += 0.5;
  }
  if (x1 - x0 < 1e-12) x1 = x0 + 1.0;
  const double ystep = tick_step(y1 - y0, 5);
  y0 = std::floor(y0 / ystep) * ystep;
  y1 = std::ceil(y1 / ystep) * ystep;
  const double xstep = tick_step(x1 - x0, 8);
  auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * w; };
  auto py = [&](double y) { return top + h - (y - y0) / (y1 - y0) * h; };
  for (double y = y0; y <= y1 + 1e-9 * ystep; y += ystep) {
    svg += fmt::format("<line x1=\"{}\" x2=\"{}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
                       "<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.4g}</text>",
                       left, left + w, py(y), py(y), left - 4, py(y) + 4, tick_value(y, ystep));
  }
  for (double x = std::ceil(x0 / xstep) * xstep; x <= x1 + 1e-9 * xstep; x += xstep) {
    svg += fmt::format("<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"{}\" y2=\"{}\" stroke=\"#eee\"/>"
                       "<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:.4g}</text>",
                       px(x), px(x), top, top + h, px(x), top + h + 14, tick_value(x, xstep));
  }
  svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#888\"/>", left, top, w, h);
  svg += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", left + w / 2, o.height_px - 6,
                     xml_escape(o.x_label));
  svg += fmt::format("<text transform=\"translate(14,{}) rotate(-90)\" text-anchor=\"middle\">{}</text>",
                     top + h / 2, xml_escape(o.y_label));
  if (o.show_limit && std::isfinite(o.limit_y)) {
    svg += fmt::format("<line x1=\"{}\" x2=\"{}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#d62728\" stroke-dasharray=\"6,3\"/>",
                       left, left + w, py(o.limit_y), py(o.limit_y));
  }
  int legend_x = left + 8;
  for (const auto& s : series) {
    std::string points;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      points += fmt::format("{:.1f},{:.1f} ", px(s.x[i]), py(s.y[i]));
    }
    svg += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.4\"{} points=\"{}\"/>", s.colour,
                       s.dashed ? " stroke-dasharray=\"5,3\"" : "", points);
    svg += fmt::format("<line x1=\"{}\" x2=\"{}\" y1=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"2\"{}/>"
                       "<text x=\"{}\" y=\"{}\">{}</text>",
                       legend_x, legend_x + 18, top + 10, top + 10, s.colour, s.dashed ? " stroke-dasharray=\"5,3\"" : "",
                       legend_x + 22, top + 14, xml_escape(s.name));
    legend_x += 30 + static_cast<int>(s.name.size()) * 6;
  }
  return svg + "</svg>";
}

}  // namespace egomi::episode
