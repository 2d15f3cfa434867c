#include "reports/plots/line_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace sfsat {
namespace {

// Panel layout (SVG user units).
constexpr double kMarginLeft = 52;
constexpr double kMarginRight = 12;
constexpr double kMarginTop = 24;
constexpr double kMarginBottom = 34;
constexpr double kHeaderHeight = 48;

// Coordinates with two decimals, trailing zeros dropped ("12.5", "-3").
std::string Coord(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", v);
  std::string s(buffer);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

std::string TickLabel(double v, double step) {
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return buffer;
}

double NiceStep(double range, int target) {
  if (!(range > 0) || target < 1) return 1;
  const double raw = range / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  const double nice = f <= 1 ? 1 : (f <= 2 ? 2 : (f <= 5 ? 5 : 10));
  return nice * magnitude;
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo)) return {lo};
  const double step = NiceStep(hi - lo, target);
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

PanelMapping PanelMappingFor(const PlotPanel& panel, double left, double top, double width,
                             double height) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double x_min = kInf, x_max = -kInf, y_min = kInf, y_max = -kInf;
  for (const PlotSeries& s : panel.series) {
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x_min = std::min(x_min, s.x[i]);
      x_max = std::max(x_max, s.x[i]);
      y_min = std::min(y_min, s.y[i]);
      y_max = std::max(y_max, s.y[i]);
    }
  }
  if (!(x_max >= x_min)) x_min = 0, x_max = 1;
  if (!(y_max >= y_min)) y_min = 0, y_max = 1;
  if (x_max == x_min) x_min -= 0.5, x_max += 0.5;
  if (y_max == y_min) y_min -= 1, y_max += 1;
  const double step = NiceStep(y_max - y_min, 4);
  PanelMapping m;
  m.x_min = x_min;
  m.x_max = x_max;
  m.y_min = std::floor(y_min / step + 1e-9) * step;
  m.y_max = std::ceil(y_max / step - 1e-9) * step;
  m.left = left;
  m.top = top;
  m.width = width;
  m.height = height;
  return m;
}

std::string RenderSvgFigure(const std::vector<PlotPanel>& panels,
                            const PlotFigureOptions& options) {
  const int columns = std::max(1, options.columns);
  const int rows = std::max(1, static_cast<int>((panels.size() + columns - 1) / columns));
  const double width = columns * options.panel_width;
  const double height = kHeaderHeight + rows * options.panel_height;
  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << Coord(width) << "\" height=\""
      << Coord(height) << "\" viewBox=\"0 0 " << Coord(width) << " " << Coord(height)
      << "\" font-family=\"sans-serif\">\n";
  svg << "<rect x=\"0\" y=\"0\" width=\"" << Coord(width) << "\" height=\"" << Coord(height)
      << "\" fill=\"white\"/>\n";
  svg << "<text x=\"10\" y=\"20\" font-size=\"15\" font-weight=\"bold\">"
      << XmlEscape(options.title) << "</text>\n";
  svg << "<text x=\"10\" y=\"38\" font-size=\"11\" fill=\"#444\">" << XmlEscape(options.note)
      << "</text>\n";
  for (size_t p = 0; p < panels.size(); ++p) {
    const PlotPanel& panel = panels[p];
    const double x0 = (p % columns) * options.panel_width;
    const double y0 = kHeaderHeight + (p / columns) * options.panel_height;
    const PanelMapping m = PanelMappingFor(panel, x0 + kMarginLeft, y0 + kMarginTop,
                                           options.panel_width - kMarginLeft - kMarginRight,
                                           options.panel_height - kMarginTop - kMarginBottom);
    svg << "<g class=\"panel\" data-title=\"" << XmlEscape(panel.title) << "\">\n";
    svg << "<text x=\"" << Coord(x0 + kMarginLeft) << "\" y=\"" << Coord(y0 + 16)
        << "\" font-size=\"12\">" << XmlEscape(panel.title) << "</text>\n";
    // Grid and tick labels.
    const double y_step = NiceStep(m.y_max - m.y_min, 4);
    for (double t : NiceTicks(m.y_min, m.y_max, 4)) {
      svg << "<line x1=\"" << Coord(m.left) << "\" y1=\"" << Coord(m.Y(t)) << "\" x2=\""
          << Coord(m.left + m.width) << "\" y2=\"" << Coord(m.Y(t))
          << "\" stroke=\"#ddd\" stroke-width=\"1\"/>\n";
      svg << "<text x=\"" << Coord(m.left - 4) << "\" y=\"" << Coord(m.Y(t) + 3.5)
          << "\" font-size=\"10\" text-anchor=\"end\">" << TickLabel(t, y_step) << "</text>\n";
    }
    const double x_step = NiceStep(m.x_max - m.x_min, 5);
    for (double t : NiceTicks(m.x_min, m.x_max, 5)) {
      svg << "<text x=\"" << Coord(m.X(t)) << "\" y=\"" << Coord(m.top + m.height + 13)
          << "\" font-size=\"10\" text-anchor=\"middle\">" << TickLabel(t, x_step) << "</text>\n";
    }
    svg << "<rect x=\"" << Coord(m.left) << "\" y=\"" << Coord(m.top) << "\" width=\""
        << Coord(m.width) << "\" height=\"" << Coord(m.height)
        << "\" fill=\"none\" stroke=\"#888\" stroke-width=\"1\"/>\n";
    svg << "<text x=\"" << Coord(m.left + m.width / 2) << "\" y=\"" << Coord(m.top + m.height + 27)
        << "\" font-size=\"10\" text-anchor=\"middle\">" << XmlEscape(panel.x_label) << "</text>\n";
    svg << "<text x=\"" << Coord(x0 + 12) << "\" y=\"" << Coord(m.top + m.height / 2)
        << "\" font-size=\"10\" text-anchor=\"middle\" transform=\"rotate(-90 " << Coord(x0 + 12)
        << " " << Coord(m.top + m.height / 2) << ")\">" << XmlEscape(panel.y_label) << "</text>\n";
    // Series: one polyline per finite run.
    for (const PlotSeries& s : panel.series) {
      std::vector<std::string> runs(1);
      for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
          if (!runs.back().empty()) runs.emplace_back();
          continue;
        }
        if (!runs.back().empty()) runs.back() += ' ';
        runs.back() += Coord(m.X(s.x[i])) + "," + Coord(m.Y(s.y[i]));
      }
      for (const std::string& points : runs) {
        if (points.empty()) continue;
        svg << "<polyline data-series=\"" << XmlEscape(s.label) << "\" fill=\"none\" stroke=\""
            << XmlEscape(s.color) << "\" stroke-width=\"" << Coord(s.stroke_width) << "\""
            << (s.dashed ? " stroke-dasharray=\"5,3\"" : "") << " points=\"" << points << "\"/>\n";
      }
    }
    svg << "</g>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace sfsat
