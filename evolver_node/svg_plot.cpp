#include "evolver_node/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace ihu::evolver {

std::string line_plot_svg(const std::string& title, const std::string& x_label,
                          const std::string& y_label, const std::vector<PlotSeries>& series,
                          double x_step, long x_first) {
  // a plot area as wide as every other plot's, and a column on its right for the legend
  const double width = kLinePlotWidth, height = 400, left = 80, right = 20 + kLegendWidth, top = 40,
               bottom = 50;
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
      << "<text x=\"" << (left + width - right) / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << title
      << "</text>\n";
  // axes with five ticks each
  svg << "<g stroke=\"#444\">\n<line x1=\"" << left << "\" y1=\"" << py(lo) << "\" x2=\"" << width - right
      << "\" y2=\"" << py(lo) << "\"/>\n<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left
      << "\" y2=\"" << height - bottom << "\"/>\n</g>\n";
  for (int k = 0; k <= 4; ++k) {
    const double v = lo + (hi - lo) * k / 4;
    const double i = span_x * k / 4;
    char label[32];
    std::snprintf(label, sizeof label, "%.3g", v);
    char x_text[32];
    if (x_step > 0) {
      std::snprintf(x_text, sizeof x_text, "%.3g", (i + 1) * x_step);
    } else {
      std::snprintf(x_text, sizeof x_text, "%ld", std::lround(i) + x_first);
    }
    svg << "<text x=\"" << left - 6 << "\" y=\"" << py(v) + 4 << "\" text-anchor=\"end\">" << label << "</text>\n"
        << "<line x1=\"" << left << "\" y1=\"" << py(v) << "\" x2=\"" << width - right << "\" y2=\"" << py(v)
        << "\" stroke=\"#ddd\"/>\n"
        << "<text x=\"" << px(i) << "\" y=\"" << height - bottom + 18 << "\" text-anchor=\"middle\">"
        << x_text << "</text>\n";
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
    // legend in its own column, top down: it never hides a curve
    const double ly = top + 8 + 16 * static_cast<double>(s);
    const double lx = width - kLegendWidth;
    svg << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 20 << "\" y2=\"" << ly
        << "\" stroke=\"" << series[s].colour << "\" stroke-width=\"2\"/>\n"
        << "<text x=\"" << lx + 26 << "\" y=\"" << ly + 4 << "\">" << series[s].label << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string top_view_svg(const std::string& title, const std::vector<TopViewBox>& boxes,
                         const std::vector<std::pair<double, double>>& path) {
  // the extent of everything drawn, with a margin
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  auto grow = [&](double x, double y) {
    lo_x = std::min(lo_x, x);
    hi_x = std::max(hi_x, x);
    lo_y = std::min(lo_y, y);
    hi_y = std::max(hi_y, y);
  };
  for (const auto& b : boxes) {
    const double c = std::fabs(std::cos(b.yaw_rad)), s = std::fabs(std::sin(b.yaw_rad));
    const double hx = (c * b.size_x_m + s * b.size_y_m) / 2, hy = (s * b.size_x_m + c * b.size_y_m) / 2;
    grow(b.x_m - hx, b.y_m - hy);
    grow(b.x_m + hx, b.y_m + hy);
  }
  for (const auto& [x, y] : path) grow(x, y);
  if (hi_x < lo_x) lo_x = lo_y = -1, hi_x = hi_y = 1;
  const double size = 560, margin = 20;
  // a path that never moved (and no boxes) spans nothing: show 1 m around it
  const double extent = std::max(hi_x - lo_x, hi_y - lo_y);
  if (!(extent > 1e-9)) lo_x -= 0.5, lo_y -= 0.5;
  const double scale = (size - 2 * margin) / (extent > 1e-9 ? extent : 1.0);
  auto sx = [&](double x) { return margin + (x - lo_x) * scale; };
  auto sy = [&](double y) { return size - margin - (y - lo_y) * scale; };  // y up

  std::ostringstream svg;
  svg.precision(6);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << size << "\" height=\"" << size + 30
      << "\" font-family=\"sans-serif\" font-size=\"13\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << size / 2 << "\" y=\"" << size + 20 << "\" text-anchor=\"middle\">" << title << "</text>\n";
  for (const auto& b : boxes) {
    const double deg = -b.yaw_rad * 180 / 3.14159265358979323846;
    svg << "<rect x=\"" << sx(b.x_m) - b.size_x_m * scale / 2 << "\" y=\"" << sy(b.y_m) - b.size_y_m * scale / 2
        << "\" width=\"" << b.size_x_m * scale << "\" height=\"" << b.size_y_m * scale
        << "\" fill=\"#bbb\" transform=\"rotate(" << deg << " " << sx(b.x_m) << " " << sy(b.y_m) << ")\"/>\n";
  }
  if (!path.empty()) {
    svg << "<polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.5\" points=\"";
    for (const auto& [x, y] : path) svg << sx(x) << "," << sy(y) << " ";
    svg << "\"/>\n<circle cx=\"" << sx(path.front().first) << "\" cy=\"" << sy(path.front().second)
        << "\" r=\"5\" fill=\"green\"/>\n<circle cx=\"" << sx(path.back().first) << "\" cy=\""
        << sy(path.back().second) << "\" r=\"5\" fill=\"red\"/>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string contact_diagram_svg(const std::string& title, const std::vector<ContactRow>& rows,
                                double period_s, long mark_tick) {
  const double width = 640, height = 400, left = 80, right = 20, top = 40, bottom = 50;
  std::size_t ticks = 1;
  for (const auto& r : rows) ticks = std::max(ticks, r.down.size());
  const double duration = static_cast<double>(ticks) * period_s;
  auto px = [&](double t) { return left + (width - left - right) * t / duration; };
  const double row_h = (height - top - bottom) / static_cast<double>(std::max<std::size_t>(rows.size(), 1));

  std::ostringstream svg;
  svg.precision(6);
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << width / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << title << "</text>\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double y = top + row_h * static_cast<double>(r);
    svg << "<text x=\"" << left - 6 << "\" y=\"" << y + row_h / 2 + 4 << "\" text-anchor=\"end\">" << rows[r].label
        << "</text>\n<rect x=\"" << left << "\" y=\"" << y + 2 << "\" width=\"" << width - left - right
        << "\" height=\"" << row_h - 4 << "\" fill=\"#f2f2f2\"/>\n";
    // one bar per run of ticks down
    const auto& down = rows[r].down;
    for (std::size_t i = 0; i < down.size();) {
      if (!down[i]) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < down.size() && down[j]) ++j;
      svg << "<rect x=\"" << px(static_cast<double>(i) * period_s) << "\" y=\"" << y + 2 << "\" width=\""
          << px(static_cast<double>(j) * period_s) - px(static_cast<double>(i) * period_s) << "\" height=\""
          << row_h - 4 << "\" fill=\"#333\"/>\n";
      i = j;
    }
  }
  for (int k = 0; k <= 4; ++k) {
    const double t = duration * k / 4;
    char label[32];
    std::snprintf(label, sizeof label, "%.3g", t);
    svg << "<text x=\"" << px(t) << "\" y=\"" << height - bottom + 18 << "\" text-anchor=\"middle\">" << label
        << "</text>\n";
  }
  svg << "<text x=\"" << (left + width - right) / 2 << "\" y=\"" << height - 12
      << "\" text-anchor=\"middle\">time (s); dark: foot down</text>\n";
  if (mark_tick >= 0) {
    const double x = px(static_cast<double>(mark_tick) * period_s);
    svg << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << height - bottom
        << "\" stroke=\"#d62728\" stroke-width=\"2\"/>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string stacked_svg(const std::vector<std::string>& panels) {
  const int width = static_cast<int>(kLinePlotWidth), height = 400;  // the widest panel's size
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\""
      << height * static_cast<int>(panels.size()) << "\">\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    // a nested <svg> element placed at its offset; drop each panel's XML namespace attribute
    std::string panel = panels[i];
    const std::string ns = " xmlns=\"http://www.w3.org/2000/svg\"";
    if (const auto at = panel.find(ns); at != std::string::npos) panel.erase(at, ns.size());
    panel.insert(4, " y=\"" + std::to_string(height * static_cast<int>(i)) + "\"");
    svg << panel;
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace ihu::evolver
