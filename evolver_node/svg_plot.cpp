#include "evolver_node/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ihu::evolver {

std::string line_plot_svg(const std::string& title, const std::string& x_label,
                          const std::string& y_label, const std::vector<PlotSeries>& series) {
  const double width = 640, height = 400, left = 70, right = 20, top = 40, bottom = 50;
  std::size_t n = 0;
  double lo = 0, hi = 0;
  for (const auto& s : series) {
    n = std::max(n, s.y.size());
    for (double v : s.y) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (hi <= lo) hi = lo + 1;
  const double span_x = n > 1 ? static_cast<double>(n - 1) : 1.0;
  auto px = [&](double i) { return left + (width - left - right) * i / span_x; };
  auto py = [&](double v) { return top + (height - top - bottom) * (1 - (v - lo) / (hi - lo)); };

  std::ostringstream svg;
  svg.precision(6);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << width / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << title
      << "</text>\n";
  // axes with five ticks each
  svg << "<g stroke=\"#444\">\n<line x1=\"" << left << "\" y1=\"" << py(lo) << "\" x2=\"" << width - right
      << "\" y2=\"" << py(lo) << "\"/>\n<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left
      << "\" y2=\"" << height - bottom << "\"/>\n</g>\n";
  for (int k = 0; k <= 4; ++k) {
    const double v = lo + (hi - lo) * k / 4;
    const double i = span_x * k / 4;
    svg << "<text x=\"" << left - 6 << "\" y=\"" << py(v) + 4 << "\" text-anchor=\"end\">" << v << "</text>\n"
        << "<line x1=\"" << left << "\" y1=\"" << py(v) << "\" x2=\"" << width - right << "\" y2=\"" << py(v)
        << "\" stroke=\"#ddd\"/>\n"
        << "<text x=\"" << px(i) << "\" y=\"" << height - bottom + 18 << "\" text-anchor=\"middle\">"
        << std::lround(i) << "</text>\n";
  }
  svg << "<text x=\"" << (left + width - right) / 2 << "\" y=\"" << height - 12
      << "\" text-anchor=\"middle\">" << x_label << "</text>\n"
      << "<text x=\"16\" y=\"" << (top + height - bottom) / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 "
      << (top + height - bottom) / 2 << ")\">" << y_label << "</text>\n";
  // one polyline per series, with a legend entry
  for (std::size_t s = 0; s < series.size(); ++s) {
    svg << "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" << series[s].colour << "\" points=\"";
    for (std::size_t i = 0; i < series[s].y.size(); ++i) {
      svg << px(static_cast<double>(i)) << "," << py(series[s].y[i]) << " ";
    }
    svg << "\"/>\n";
    const double ly = top + 16 * static_cast<double>(s) + 6;
    svg << "<line x1=\"" << left + 12 << "\" y1=\"" << ly << "\" x2=\"" << left + 32 << "\" y2=\"" << ly
        << "\" stroke=\"" << series[s].colour << "\" stroke-width=\"2\"/>\n"
        << "<text x=\"" << left + 38 << "\" y=\"" << ly + 4 << "\">" << series[s].label << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace ihu::evolver
