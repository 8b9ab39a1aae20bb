#include "needlesteer/io/plot_png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace needlesteer::io {

namespace {

using engine::makeError;

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickFont = 0.45;
constexpr double kLabelFont = 0.5;
constexpr double kTitleFont = 0.55;
constexpr int kShift = 4;  // sub-pixel bits of cv::line's fixed-point coordinates
constexpr double kSub = 1 << kShift;

cv::Scalar bgr(Rgb c) { return {double(c.b), double(c.g), double(c.r)}; }

// The widened range of niceAxis() when all values are equal (or the range is empty).
void widen(double& lo, double& hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) {
    lo = 0.0;
    hi = 1.0;
  }
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    const double d = std::abs(lo) > 0.0 ? 0.1 * std::abs(lo) : 1.0;
    lo -= d;
    hi += d;
  }
}

std::string tickText(double v, double step) {
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  if (std::abs(v) < 1e-9 * step) v = 0.0;  // no "-0"
  char s[64];
  std::snprintf(s, sizeof s, "%.*f", decimals, v);
  return s;
}

// The finite data range of a panel's series along x (axis 0) or y (axis 1).
std::optional<std::array<double, 2>> dataRange(const PlotPanel& p, int axis) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : p.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double v = axis == 0 ? s.x[i] : s.y[i];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (lo > hi) return std::nullopt;
  return std::array<double, 2>{lo, hi};
}

bool hasLegend(const Figure& f) {
  for (const auto& p : f.panels)
    for (const auto& s : p.series)
      if (!s.label.empty()) return true;
  return false;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, cv::Scalar(0, 0, 0), thickness, cv::LINE_AA);
}

cv::Size textSize(const std::string& s, double scale, int thickness = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &base);
}

// Vertical text (read bottom to top) centred on `centre`.
void verticalText(cv::Mat& img, const std::string& s, cv::Point centre, double scale) {
  const cv::Size sz = textSize(s, scale);
  cv::Mat strip(sz.height + 8, sz.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  text(strip, s, {2, sz.height + 2}, scale);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int x0 = centre.x - rotated.cols / 2, y0 = centre.y - rotated.rows / 2;
  const cv::Rect dst = cv::Rect(x0, y0, rotated.cols, rotated.rows) & cv::Rect(0, 0, img.cols, img.rows);
  if (dst.area() == 0) return;
  rotated(cv::Rect(dst.x - x0, dst.y - y0, dst.width, dst.height)).copyTo(img(dst));
}

cv::Point fixedPoint(double x, double y) {
  return {static_cast<int>(std::lround(x * kSub)), static_cast<int>(std::lround(y * kSub))};
}

// One series on the plot area `area` (a view of the figure, so drawing clips to it); (ox, oy) is the area's
// top-left pixel in figure coordinates.
// Markers are drawn on the whole figure when their centre is inside the plot area, so that points on
// the axes' ends are whole.
void drawSeries(cv::Mat& img, cv::Mat& area, const PlotFrame& fr, const PlotSeries& s) {
  const cv::Scalar c = bgr(s.color);
  const double ox = fr.left, oy = fr.top;
  const std::size_t n = std::min(s.x.size(), s.y.size());
  const bool lines = s.style == SeriesStyle::line || s.style == SeriesStyle::dashed || s.style == SeriesStyle::linePoints;
  const bool dots = s.style == SeriesStyle::points || s.style == SeriesStyle::linePoints;
  const bool rings = s.style == SeriesStyle::rings;
  const auto inside = [&](double x, double y) { return x >= -0.5 && y >= -0.5 && x <= area.cols - 0.5 && y <= area.rows - 0.5; };
  const double dash = 10.0, gap = 6.0;
  double dashPhase = 0.0;  // distance along the dashed line, in pixels
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      dashPhase = 0.0;
      continue;
    }
    const double x1 = fr.px(s.x[i]) - ox, y1 = fr.py(s.y[i]) - oy;
    if (dots && inside(x1, y1))
      cv::circle(img, fixedPoint(x1 + ox, y1 + oy), static_cast<int>(3.5 * kSub), c, cv::FILLED, cv::LINE_AA, kShift);
    if (rings && inside(x1, y1))
      cv::circle(img, fixedPoint(x1 + ox, y1 + oy), static_cast<int>(7 * kSub), c, s.thickness, cv::LINE_AA, kShift);
    if (!lines || i == 0 || !std::isfinite(s.x[i - 1]) || !std::isfinite(s.y[i - 1])) continue;
    const double x0 = fr.px(s.x[i - 1]) - ox, y0 = fr.py(s.y[i - 1]) - oy;
    if (s.style != SeriesStyle::dashed) {
      cv::line(area, fixedPoint(x0, y0), fixedPoint(x1, y1), c, s.thickness, cv::LINE_AA, kShift);
      continue;
    }
    const double len = std::hypot(x1 - x0, y1 - y0);
    double t = 0.0;
    while (t < len) {
      const double period = std::fmod(dashPhase, dash + gap);
      const double remaining = period < dash ? dash - period : dash + gap - period;
      const double t1 = std::min(len, t + remaining);
      if (period < dash) {
        const double a = t / len, b = t1 / len;
        cv::line(area, fixedPoint(x0 + a * (x1 - x0), y0 + a * (y1 - y0)),
                 fixedPoint(x0 + b * (x1 - x0), y0 + b * (y1 - y0)), c, s.thickness, cv::LINE_AA, kShift);
      }
      dashPhase += t1 - t;
      t = t1;
    }
  }
}

void drawLegendEntry(cv::Mat& img, const PlotSeries& s, int x, int y, int maxWidth) {
  const cv::Scalar c = bgr(s.color);
  if (s.style == SeriesStyle::dashed) {
    cv::line(img, {x, y}, {x + 10, y}, c, s.thickness, cv::LINE_AA);
    cv::line(img, {x + 18, y}, {x + 28, y}, c, s.thickness, cv::LINE_AA);
  } else if (s.style == SeriesStyle::line || s.style == SeriesStyle::linePoints) {
    cv::line(img, {x, y}, {x + 28, y}, c, s.thickness, cv::LINE_AA);
  }
  if (s.style == SeriesStyle::points || s.style == SeriesStyle::linePoints) cv::circle(img, {x + 14, y}, 4, c, cv::FILLED, cv::LINE_AA);
  if (s.style == SeriesStyle::rings) cv::circle(img, {x + 14, y}, 7, c, s.thickness, cv::LINE_AA);
  double scale = kTickFont;
  while (scale > 0.3 && textSize(s.label, scale).width > maxWidth - 36) scale -= 0.02;
  text(img, s.label, {x + 36, y + 5}, scale);
}

}  // namespace

double niceStep(double lo, double hi, int maxTicks) {
  widen(lo, hi);
  const double raw = (hi - lo) / std::max(1, maxTicks - 1);
  const double e = std::floor(std::log10(raw));
  const double p = std::pow(10.0, e);
  const double f = raw / p;
  const double nice = f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0;
  return nice * p;
}

std::vector<double> niceTicks(double lo, double hi, int maxTicks) {
  widen(lo, hi);
  const double step = niceStep(lo, hi, maxTicks);
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) {
    const double t = k * step;
    ticks.push_back(std::abs(t) < 1e-9 * step ? 0.0 : t);
  }
  return ticks;
}

AxisRange niceAxis(double lo, double hi, int maxTicks) {
  widen(lo, hi);
  AxisRange a;
  a.step = niceStep(lo, hi, maxTicks);
  a.min = std::floor(lo / a.step + 1e-9) * a.step;
  a.max = std::ceil(hi / a.step - 1e-9) * a.step;
  return a;
}

engine::Result<PlotFrame> plotFrame(const Figure& f, std::size_t panel) {
  if (panel >= f.panels.size()) return makeError("plot: no panel " + std::to_string(panel));
  const int n = static_cast<int>(f.panels.size());
  const int top = static_cast<int>(panel) * f.height / n;
  const int panelHeight = (static_cast<int>(panel) + 1) * f.height / n - top;
  PlotFrame fr;
  fr.left = kPlotMarginLeft;
  fr.right = f.width - 1 - (hasLegend(f) ? kPlotMarginRightLegend : kPlotMarginRight);
  fr.top = top + kPlotMarginTop;
  fr.bottom = top + panelHeight - 1 - kPlotMarginBottom;
  if (fr.right - fr.left < 60 || fr.bottom - fr.top < 40) {
    return makeError("plot: a " + std::to_string(f.width) + " × " + std::to_string(f.height) +
                     " figure is too small for " + std::to_string(n) + " panel(s)");
  }
  const PlotPanel& p = f.panels[panel];
  const auto xr = p.xRange ? p.xRange : dataRange(p, 0);
  const auto yr = p.yRange ? p.yRange : dataRange(p, 1);
  const auto axis = [&](const std::optional<std::array<double, 2>>& r) {
    if (!r) return niceAxis(0.0, 1.0);
    const double d = std::max(0.0, p.pad) * ((*r)[1] - (*r)[0]);
    return niceAxis((*r)[0] - d, (*r)[1] + d);
  };
  fr.x = axis(xr);
  fr.y = axis(yr);
  return fr;
}

engine::Status writePlotPng(const Figure& f, const std::string& path) {
  if (f.panels.empty()) return makeError("plot '" + path + "': the figure has no panel");
  for (const auto& p : f.panels)
    for (const auto& s : p.series)
      if (s.x.size() != s.y.size()) {
        return makeError("plot '" + path + "': series '" + s.label + "' has " + std::to_string(s.x.size()) +
                         " x values but " + std::to_string(s.y.size()) + " y values");
      }
  cv::Mat img(f.height > 0 ? f.height : 1, f.width > 0 ? f.width : 1, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t k = 0; k < f.panels.size(); ++k) {
    auto frame = plotFrame(f, k);
    if (!frame) return makeError("plot '" + path + "': " + frame.error());
    const PlotFrame& fr = *frame;
    const PlotPanel& p = f.panels[k];
    const cv::Scalar grid(228, 228, 228), black(0, 0, 0);
    const auto xt = niceTicks(fr.x.min, fr.x.max), yt = niceTicks(fr.y.min, fr.y.max);
    for (double t : xt) {
      const int x = static_cast<int>(std::lround(fr.px(t)));
      cv::line(img, {x, fr.top}, {x, fr.bottom}, grid, 1);
      cv::line(img, {x, fr.bottom}, {x, fr.bottom + 5}, black, 1);
      const std::string s = tickText(t, niceStep(fr.x.min, fr.x.max));
      const cv::Size sz = textSize(s, kTickFont);
      text(img, s, {x - sz.width / 2, fr.bottom + 9 + sz.height}, kTickFont);
    }
    int widestY = 0;
    for (double t : yt) {
      const int y = static_cast<int>(std::lround(fr.py(t)));
      cv::line(img, {fr.left, y}, {fr.right, y}, grid, 1);
      cv::line(img, {fr.left - 5, y}, {fr.left, y}, black, 1);
      const std::string s = tickText(t, niceStep(fr.y.min, fr.y.max));
      const cv::Size sz = textSize(s, kTickFont);
      widestY = std::max(widestY, sz.width);
      text(img, s, {fr.left - 8 - sz.width, y + sz.height / 2}, kTickFont);
    }
    cv::Mat area = img(cv::Rect(fr.left, fr.top, fr.right - fr.left + 1, fr.bottom - fr.top + 1));
    bool any = false;
    for (const auto& s : p.series) {
      drawSeries(img, area, fr, s);
      for (std::size_t i = 0; i < s.x.size(); ++i) any = any || (std::isfinite(s.x[i]) && std::isfinite(s.y[i]));
    }
    if (!any) {
      const cv::Size sz = textSize("no data", kLabelFont);
      text(img, "no data", {(fr.left + fr.right - sz.width) / 2, (fr.top + fr.bottom + sz.height) / 2}, kLabelFont);
    }
    cv::rectangle(img, {fr.left, fr.top}, {fr.right, fr.bottom}, black, 1);
    const cv::Size xl = textSize(p.xLabel, kLabelFont);
    text(img, p.xLabel, {(fr.left + fr.right - xl.width) / 2, fr.bottom + 46}, kLabelFont);
    verticalText(img, p.yLabel, {std::max(12, fr.left - 24 - widestY), (fr.top + fr.bottom) / 2}, kLabelFont);
    const cv::Size tl = textSize(p.title, kTitleFont);
    text(img, p.title, {(fr.left + fr.right - tl.width) / 2, fr.top - 12}, kTitleFont);
    int ly = fr.top + 12;
    for (const auto& s : p.series) {
      if (s.label.empty()) continue;
      drawLegendEntry(img, s, fr.right + 14, ly, kPlotMarginRightLegend - 18);
      ly += 22;
    }
  }
  try {
    if (!cv::imwrite(path, img)) return makeError("cannot write the plot '" + path + "'");
  } catch (const cv::Exception& e) {
    return makeError("cannot write the plot '" + path + "': " + e.what());
  }
  return {};
}

engine::Result<RgbImage> readImageRgb(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return makeError("cannot read the image '" + path + "': no such file");
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    return makeError("cannot read the image '" + path + "': " + e.what());
  }
  if (m.empty()) return makeError("cannot read the image '" + path + "'");
  cv::Mat rgb;
  cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);
  RgbImage out;
  out.width = rgb.cols;
  out.height = rgb.rows;
  out.pixels.resize(static_cast<std::size_t>(rgb.cols) * static_cast<std::size_t>(rgb.rows) * 3);
  for (int y = 0; y < rgb.rows; ++y) {
    std::copy(rgb.ptr<std::uint8_t>(y), rgb.ptr<std::uint8_t>(y) + 3 * rgb.cols,
              out.pixels.begin() + static_cast<std::ptrdiff_t>(3 * static_cast<std::size_t>(y) * rgb.cols));
  }
  return out;
}

}  // namespace needlesteer::io
