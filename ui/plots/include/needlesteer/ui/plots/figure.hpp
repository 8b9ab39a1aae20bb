#pragma once
// What a line plot shows, as plain data: panels stacked top to bottom, each with a title, axis titles and
// series. It says nothing of layout: figure_png.hpp renders it with QtCharts, the plotting library of the
// GUI, so the command line's PNG reports and the application's charts come from the same code.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace needlesteer::ui::plots {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

enum class SeriesStyle { line, dashed, points, linePoints, rings };  // rings: hollow circles, to mark points

struct PlotSeries {
  std::string label;  // empty: not in the legend
  std::vector<double> x, y;  // same length; non-finite points are gaps
  Rgb color;
  SeriesStyle style = SeriesStyle::line;
  int thickness = 2;  // pixels
};

struct PlotPanel {
  std::string title;
  std::string xLabel, yLabel;  // with units, e.g. "depth [mm]"
  std::vector<PlotSeries> series;
  std::optional<std::array<double, 2>> xRange, yRange;  // data ranges to use instead of the series'
  // Fractions of the x and y ranges added on both sides (room for lines and rings on the data's edge).
  double xPad = 0.0, yPad = 0.0;
};

struct Figure {
  int width = 960;
  int height = 600;
  std::vector<PlotPanel> panels;
};

}  // namespace needlesteer::ui::plots
