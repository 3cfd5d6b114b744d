#pragma once
// A small SVG line plot written by the project itself (no plotting dependency).

#include <string>
#include <vector>

namespace ihu::evolver {

struct PlotSeries {
  std::string label;
  std::string colour;  // CSS colour
  std::vector<double> y;
};

// A line plot's plot area is as wide as every other plot's (640 x 400); its legend takes a
// column on the right.
inline constexpr double kLegendWidth = 180;
inline constexpr double kLinePlotWidth = 640 + kLegendWidth;

// Point i of every series at x = i + x_first (generations from x_first), or, with x_step > 0,
// at x = (i + 1) * x_step (a time axis: the end of tick i). kLinePlotWidth x 400.
std::string line_plot_svg(const std::string& title, const std::string& x_label,
                          const std::string& y_label, const std::vector<PlotSeries>& series,
                          double x_step = 0, long x_first = 1);

// A gait diagram (640 x 400): one row per foot, a bar wherever it is down; tick i spans
// [i, i+1) x period_s. `mark_tick` >= 0 draws a red line there (e.g. a broken rule).
struct ContactRow {
  std::string label;
  std::vector<char> down;  // per tick
};
std::string contact_diagram_svg(const std::string& title, const std::vector<ContactRow>& rows,
                                double period_s, long mark_tick = -1);

// Several plots (each a whole SVG, 400 high, at most kLinePlotWidth wide) stacked into one
// SVG, top to bottom.
std::string stacked_svg(const std::vector<std::string>& panels);

// A top view of a world: its boxes (centre x, y; size x, y; yaw, in m and rad) and a path of
// (x, y) points, start marked green, end red.
struct TopViewBox {
  double x_m, y_m, size_x_m, size_y_m, yaw_rad;
};
std::string top_view_svg(const std::string& title, const std::vector<TopViewBox>& boxes,
                         const std::vector<std::pair<double, double>>& path);

}  // namespace ihu::evolver
