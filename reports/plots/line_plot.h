// Line plots as hand-written SVG (no plotting library needed; any browser or
// Inkscape opens them). One figure is a grid of small panels; a panel has a title,
// axes with round-number ticks, and one polyline per series (a series with
// non-finite values is split into several polylines at the gaps).
//
// Coordinates: a panel maps data (x, y) to SVG user units (origin top-left, y down)
// through PanelMapping: the data ranges fill the panel's plot box, y increasing up.
#pragma once

#include <string>
#include <vector>

namespace sfsat {

struct PlotSeries {
  std::string label;  // for the legend and the polyline's data-label
  std::vector<double> x;
  std::vector<double> y;  // same length as x
  std::string color = "#1f77b4";
  bool dashed = false;
  double stroke_width = 1.5;
};

struct PlotPanel {
  std::string title;
  std::string x_label;
  std::string y_label;  // with its unit: "deg", "mm"
  std::vector<PlotSeries> series;
};

struct PlotFigureOptions {
  int columns = 3;           // panels per row
  double panel_width = 320;  // SVG user units (px at 100 %)
  double panel_height = 200;
  std::string title;  // above the grid
  std::string note;   // a line under the title (conventions, legend)
};

// The data-to-SVG mapping of one panel's plot box.
struct PanelMapping {
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;  // data range
  double left = 0, top = 0, width = 1, height = 1;    // plot box, user units
  double X(double x) const { return left + (x - x_min) / (x_max - x_min) * width; }
  double Y(double y) const { return top + (y_max - y) / (y_max - y_min) * height; }
};

// Data range of a panel: the finite values' extent, widened to round tick values
// (and by a unit around a flat series, so the mapping never divides by zero).
PanelMapping PanelMappingFor(const PlotPanel& panel, double left, double top, double width,
                             double height);

// Round tick positions covering [lo, hi] (about `target` of them: steps 1, 2, 5 x 10^k).
std::vector<double> NiceTicks(double lo, double hi, int target);

// The whole figure as an SVG document.
std::string RenderSvgFigure(const std::vector<PlotPanel>& panels, const PlotFigureOptions& options);

// Text escaped for SVG/XML character data and attribute values.
std::string XmlEscape(const std::string& text);

}  // namespace sfsat
