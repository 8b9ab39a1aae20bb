#pragma once
// A Figure (figure.hpp) rendered offscreen with QtCharts into an image or a PNG file. Each panel is one
// QChart in its share of the height (panel k of n from row k·height/n); its axes run over the finite data
// (or the panel's fixed range), widened by `xPad`, `yPad` times the span on each side, rounded by QtCharts to nice
// numbers. Needs no display: without a QApplication (the command line) one is made on the offscreen
// platform, on the calling thread, which must be the process's main thread.
#include <QImage>
#include <QRectF>
#include <string>
#include <vector>

#include "needlesteer/engine/result.hpp"
#include "needlesteer/ui/plots/figure.hpp"

namespace needlesteer::ui::plots {

// Where a panel's data landed in the image, as QtCharts laid it out: its plot area in image pixels and the
// axes' ranges after rounding, so that a data point can be found in the picture.
struct PanelPlacement {
  QRectF plotArea;
  double xMin = 0.0, xMax = 1.0, yMin = 0.0, yMax = 1.0;
  QPointF pixel(double x, double y) const {
    return {plotArea.left() + (x - xMin) / (xMax - xMin) * plotArea.width(),
            plotArea.bottom() - (y - yMin) / (yMax - yMin) * plotArea.height()};
  }
};

struct RenderedFigure {
  QImage image;  // RGB32, width × height of the figure
  std::vector<PanelPlacement> panels;
};

// An error naming the series when its x and y differ in length, or when the figure has no panel or is
// smaller than 240 × 160 pixels a panel. A panel without finite data is drawn with the words "no data".
engine::Result<RenderedFigure> renderFigure(const Figure& figure);

// renderFigure() written as an 8-bit PNG; an error naming the path when it cannot be written.
engine::Status writeFigurePng(const Figure& figure, const std::string& path);

}  // namespace needlesteer::ui::plots
