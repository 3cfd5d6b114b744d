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

// x = 0 .. n-1 (generations); every series the same length.
std::string line_plot_svg(const std::string& title, const std::string& x_label,
                          const std::string& y_label, const std::vector<PlotSeries>& series);

}  // namespace ihu::evolver
