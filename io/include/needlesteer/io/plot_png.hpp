#pragma once
// Line plots rendered offscreen to PNG with OpenCV (no display needed): reports of the closed loop and of
// the sensitivity sweep. A Figure is one or more panels stacked top to bottom, each with axes, ticks with
// numeric labels, axis titles, a title and a legend to the right of its plot area.
//
// The axis mapping (what plotFrame() returns, and what tests check pixels against):
// - a panel is the figure's width × (height / panels), the k-th from the top starting at row k·height/panels;
// - its plot area spans columns [kPlotMarginLeft, width − 1 − right] with right = kPlotMarginRightLegend when
//   any series has a label (kPlotMarginRight otherwise), and rows [top + kPlotMarginTop,
//   top + panelHeight − 1 − kPlotMarginBottom];
// - each axis runs over niceAxis() of the finite data (or the panel's fixed range), first widened by `pad`
//   times its span on each side: its ends map to the
//   plot area's edges linearly, x to the right and y upwards:
//     px = left + (x − xmin) / (xmax − xmin) · (right − left),  py = bottom − (y − ymin) / (ymax − ymin) · (bottom − top).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"

namespace needlesteer::io {

inline constexpr int kPlotMarginLeft = 80;
inline constexpr int kPlotMarginRight = 20;
inline constexpr int kPlotMarginRightLegend = 230;
inline constexpr int kPlotMarginTop = 36;
inline constexpr int kPlotMarginBottom = 56;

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

struct AxisRange {
  double min = 0.0, max = 1.0, step = 0.2;
};

struct PlotPanel {
  std::string title;
  std::string xLabel, yLabel;  // with units, e.g. "depth [mm]"
  std::vector<PlotSeries> series;
  std::optional<std::array<double, 2>> xRange, yRange;  // data ranges to use instead of the series'
  double pad = 0.0;  // fraction of each range added on both sides (room for lines on the data's edge)
};

struct Figure {
  int width = 960;
  int height = 600;
  std::vector<PlotPanel> panels;
};

// Tick spacing: 1, 2 or 5 × 10ⁿ, the one nearest (hi − lo) / (maxTicks − 1) (Heckbert's "nice numbers").
double niceStep(double lo, double hi, int maxTicks = 6);
// The multiples of niceStep() inside [lo, hi] (0 … 83 → 0, 20, 40, 60, 80).
std::vector<double> niceTicks(double lo, double hi, int maxTicks = 6);
// [lo, hi] widened to multiples of niceStep() (0 … 83 → 0 … 100 by 20); an empty or one-point range is
// first widened around its value.
AxisRange niceAxis(double lo, double hi, int maxTicks = 6);

struct PlotFrame {
  int left = 0, top = 0, right = 0, bottom = 0;  // pixels of the plot area, inclusive
  AxisRange x, y;
  double px(double xv) const { return left + (xv - x.min) / (x.max - x.min) * (right - left); }
  double py(double yv) const { return bottom - (yv - y.min) / (y.max - y.min) * (bottom - top); }
};

// The mapping of panel `panel` (see above); an error when the figure is too small or the panel is missing.
engine::Result<PlotFrame> plotFrame(const Figure& figure, std::size_t panel);

// Renders and writes the figure (8-bit RGB PNG). An error naming the path when it cannot be written, or
// naming the series when its x and y differ in length; a panel without finite data says "no data".
engine::Status writePlotPng(const Figure& figure, const std::string& path);

// A PNG (or any image OpenCV reads) as 8-bit RGB, row-major, 3 bytes per pixel.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
  Rgb at(int x, int y) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
    return {pixels[i], pixels[i + 1], pixels[i + 2]};
  }
};
engine::Result<RgbImage> readImageRgb(const std::string& path);

}  // namespace needlesteer::io
