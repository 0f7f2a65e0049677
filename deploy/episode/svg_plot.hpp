// A line plot as inline SVG for the HTML report: several named series over a shared x axis,
// with axes, ticks and a legend. No dependencies; the output is self-contained markup.
#pragma once

#include <string>
#include <vector>

namespace egomi::episode {

struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  std::string colour = "#1f77b4";
  bool dashed = false;
};

struct PlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width_px = 720;
  int height_px = 260;
  // Horizontal line (a threshold), drawn when finite.
  double limit_y = 0.0;
  bool show_limit = false;
};

std::string svg_line_plot(const std::vector<PlotSeries>& series, const PlotOptions& options);

}  // namespace egomi::episode
